// Quality benchmarks on a perturbed grid (every coordinate moved by up to 0.2 of the spacing, fixed
// seed): all 23 hex metrics per cell (hex_metrics), the scaled Jacobian alone, and the whole-mesh
// calls cell_metrics and summarize_quality. Sizes 20^3 and 100^3. See docs/benchmarks.md.
#include <benchmark/benchmark.h>

#include <hexsheet/hex/quality_hex.h>
#include <hexsheet/hex/quality_summary.h>

#include <algorithm>
#include <map>

#include "bench_common.h"

namespace hexsheet::bench {
namespace {

const HexMesh& perturbed_mesh(int n) {
    static std::map<int, HexMesh> cache;
    auto it = cache.find(n);
    if (it == cache.end()) it = cache.emplace(n, build_mesh(cached_grid(n, true), false)).first;
    return it->second;
}

void per_cell_counter(benchmark::State& state, std::size_t cells) {
    state.counters["ns_per_cell"] = benchmark::Counter(static_cast<double>(cells),
                                                       benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

// The per-cell loop a caller writes: gather the 8 points, compute every metric.
void BM_hexsheet_hex_metrics(benchmark::State& state) {
    const HexMesh& mesh = perturbed_mesh(static_cast<int>(state.range(0)));
    const double average = mean_cell_volume(mesh);
    std::size_t inverted = 0;
    for (auto _ : state) {
        double sum = 0;
        inverted = 0;
        for (Cell c : mesh.cells()) {
            const HexMetrics m = hex_metrics(mesh.cell_points(c), average);
            sum += m.scaled_jacobian;
            inverted += m.jacobian <= 0 ? 1 : 0;
        }
        benchmark::DoNotOptimize(sum);
    }
    per_cell_counter(state, mesh.cell_count());
    state.counters["inverted"] = static_cast<double>(inverted);
}

void BM_hexsheet_scaled_jacobian(benchmark::State& state) {
    const HexMesh& mesh = perturbed_mesh(static_cast<int>(state.range(0)));
    double lowest = 0;
    for (auto _ : state) {
        double min_sj = 1e300;
        for (Cell c : mesh.cells()) min_sj = std::min(min_sj, hex_scaled_jacobian(mesh.cell_points(c)));
        benchmark::DoNotOptimize(min_sj);
        lowest = min_sj;
    }
    per_cell_counter(state, mesh.cell_count());
    state.counters["min_scaled_jacobian"] = lowest;
}

// The library's whole-mesh call: mean volume pass, then a vector of HexMetrics (184 bytes a cell).
void BM_hexsheet_cell_metrics(benchmark::State& state) {
    const HexMesh& mesh = perturbed_mesh(static_cast<int>(state.range(0)));
    for (auto _ : state) {
        std::vector<HexMetrics> metrics = cell_metrics(mesh);
        benchmark::DoNotOptimize(metrics.data());
    }
    per_cell_counter(state, mesh.cell_count());
}

void BM_hexsheet_summarize_precomputed(benchmark::State& state) {
    const HexMesh& mesh = perturbed_mesh(static_cast<int>(state.range(0)));
    const double average = mean_cell_volume(mesh);
    const std::vector<HexMetrics> metrics = cell_metrics(mesh);
    for (auto _ : state) {
        QualitySummary s = summarize_quality(metrics, average);
        benchmark::DoNotOptimize(s.inverted);
    }
    per_cell_counter(state, mesh.cell_count());
}

void BM_hexsheet_summarize_quality(benchmark::State& state) {
    const HexMesh& mesh = perturbed_mesh(static_cast<int>(state.range(0)));
    std::size_t inverted = 0;
    for (auto _ : state) {
        QualitySummary s = summarize_quality(mesh);
        benchmark::DoNotOptimize(s.inverted);
        inverted = s.inverted;
    }
    per_cell_counter(state, mesh.cell_count());
    state.counters["inverted"] = static_cast<double>(inverted);
}

}  // namespace

BENCHMARK(BM_hexsheet_hex_metrics)->Arg(20)->Arg(100)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_hexsheet_scaled_jacobian)->Arg(20)->Arg(100)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_hexsheet_cell_metrics)->Arg(20)->Arg(100)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_hexsheet_summarize_precomputed)->Arg(20)->Arg(100)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_hexsheet_summarize_quality)->Arg(20)->Arg(100)->Unit(benchmark::kMillisecond);

}  // namespace hexsheet::bench
