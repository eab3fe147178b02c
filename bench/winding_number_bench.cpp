// Benchmarks of the fast winding number (libsheet/src/winding_number.cpp) on an icosphere of
// 81,920 triangles: building the tree; one query at a time at accuracy 1, 2 and 3 for points
// spread over the sphere's box (like the cell centres of a background grid) and for points within
// 0.02 of the surface (the worst case: the tree is opened down to the leaves there); exact() for
// comparison; and a 64^3 grid of cell centres through the parallel batch call on all cores.
// items_per_second is queries per second; max_error is max |at - exact| over 200 of the points.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "hexsheet/sheet/winding_number.h"
#include "surface_cases.h"

namespace {

using namespace hexsheet;

/// The unit icosphere of tests/surface_cases.h: 20 * 4^level triangles, outward oriented.
using Sphere = cases::TriangleArrays;

const Sphere& sphere() {
    static const Sphere s = cases::icosphere(6, 1.0);  // 81,920 triangles
    return s;
}

/// 10,000 points uniform in [-1.5, 1.5]^3 (about 15% inside), or within 0.02 of the sphere.
const std::vector<Vec3>& queries(bool near_surface) {
    static const auto make = [](bool near) {
        std::mt19937_64 rng(near ? 2 : 1);
        std::uniform_real_distribution<double> box(-1.5, 1.5), shell(0.98, 1.02);
        std::vector<Vec3> out;
        while (out.size() < 10000) {
            const Vec3 p{box(rng), box(rng), box(rng)};
            if (!near) {
                out.push_back(p);
                continue;
            }
            const double r = length(p);
            if (r > 1e-3) out.push_back(p * (shell(rng) / r));
        }
        return out;
    };
    static const std::vector<Vec3> spread = make(false), near = make(true);
    return near_surface ? near : spread;
}

void BM_WindingNumberBuild(benchmark::State& state) {
    const Sphere& s = sphere();
    for (auto _ : state) {
        WindingNumber w(s.points, s.triangles);
        benchmark::DoNotOptimize(w.node_count());
    }
    state.counters["triangles"] = static_cast<double>(s.triangles.size());
}
BENCHMARK(BM_WindingNumberBuild)->Unit(benchmark::kMillisecond);

/// Arg 0: accuracy; arg 1: 1 for points near the surface.
void BM_WindingNumberQuery(benchmark::State& state) {
    const Sphere& s = sphere();
    WindingNumberOptions options;
    options.accuracy = static_cast<double>(state.range(0));
    const WindingNumber w(s.points, s.triangles, options);
    const std::vector<Vec3>& ps = queries(state.range(1) != 0);
    std::size_t i = 0;
    for (auto _ : state) {
        benchmark::DoNotOptimize(w.at(ps[i]));
        if (++i == ps.size()) i = 0;
    }
    state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
    double max_error = 0.0;
    for (std::size_t j = 0; j < 200; ++j) max_error = std::max(max_error, std::abs(w.at(ps[j]) - w.exact(ps[j])));
    state.counters["max_error"] = max_error;
    state.counters["triangles"] = static_cast<double>(s.triangles.size());
}
BENCHMARK(BM_WindingNumberQuery)->ArgsProduct({{1, 2, 3}, {0, 1}})->ArgNames({"accuracy", "near"})->Unit(benchmark::kNanosecond);

void BM_WindingNumberExact(benchmark::State& state) {
    const Sphere& s = sphere();
    const WindingNumber w(s.points, s.triangles);
    const std::vector<Vec3>& ps = queries(false);
    std::size_t i = 0;
    for (auto _ : state) {
        benchmark::DoNotOptimize(w.exact(ps[i]));
        if (++i == ps.size()) i = 0;
    }
    state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
    state.counters["triangles"] = static_cast<double>(s.triangles.size());
}
BENCHMARK(BM_WindingNumberExact)->Unit(benchmark::kMicrosecond);

/// The cell centres of a 64^3 grid over [-1.5, 1.5]^3 through the batch call (all cores).
void BM_WindingNumberGridBatch(benchmark::State& state) {
    const Sphere& s = sphere();
    const WindingNumber w(s.points, s.triangles);
    const int n = 64;
    std::vector<Vec3> centres;
    centres.reserve(static_cast<std::size_t>(n) * n * n);
    for (int k = 0; k < n; ++k)
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i) centres.push_back(Vec3(i + 0.5, j + 0.5, k + 0.5) * (3.0 / n) - Vec3(1.5, 1.5, 1.5));
    std::vector<double> out(centres.size());
    for (auto _ : state) {
        w.at(centres, out);
        benchmark::DoNotOptimize(out.data());
    }
    state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * static_cast<std::int64_t>(centres.size())));
    state.counters["points"] = static_cast<double>(centres.size());
}
BENCHMARK(BM_WindingNumberGridBatch)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
