// Benchmarks of the dual structures and the topology edits: all sheets and chords of a mesh,
// one sheet found from one edge, extracting a 10,000-hex sheet, pillowing 500,000 hexes.
// Local operations are timed on a 120k-hex and a 1M-hex mesh with the same sheet size, to show
// that they cost the size of the sheet, not of the mesh.
#include <benchmark/benchmark.h>

#include <map>

#include "hexsheet/hex/chords.h"
#include "hexsheet/hex/grid.h"
#include "hexsheet/hex/sheets.h"
#include "hexsheet/sheet/extract_sheet.h"
#include "hexsheet/sheet/pillow.h"

namespace {

using namespace hexsheet;

/// 100 x 100 x nz grids, built once per size.
const HexMesh& grid(int nz) {
    static std::map<int, HexMesh> cache;
    auto it = cache.find(nz);
    if (it == cache.end()) it = cache.emplace(nz, make_grid(100, 100, nz)).first;
    return it->second;
}

/// An edge along z in the middle of the grid: its sheet is the layer of 100 x 100 hexes at
/// height nz/2.
Edge middle_z_edge(const HexMesh& mesh, int nz) {
    const int k = nz / 2, i = 50, j = 50;
    auto v = [&](int a, int b, int c) { return Vertex(a + 101 * (b + 101 * c)); };
    return mesh.find_edge(v(i, j, k), v(i, j, k + 1));
}

void BM_ComputeSheets(benchmark::State& state) {
    const HexMesh& mesh = grid(static_cast<int>(state.range(0)));
    for (auto _ : state) benchmark::DoNotOptimize(compute_sheets(mesh).sheets.size());
    state.counters["hexes"] = static_cast<double>(mesh.cell_count());
}
BENCHMARK(BM_ComputeSheets)->Arg(12)->Arg(100)->Unit(benchmark::kMillisecond);

void BM_ComputeChords(benchmark::State& state) {
    const HexMesh& mesh = grid(static_cast<int>(state.range(0)));
    for (auto _ : state) benchmark::DoNotOptimize(compute_chords(mesh).chords.size());
    state.counters["hexes"] = static_cast<double>(mesh.cell_count());
}
BENCHMARK(BM_ComputeChords)->Arg(12)->Arg(100)->Unit(benchmark::kMillisecond);

void BM_SheetOfEdge(benchmark::State& state) {
    const int nz = static_cast<int>(state.range(0));
    const HexMesh& mesh = grid(nz);
    Edge e = middle_z_edge(mesh, nz);
    std::size_t hexes = 0;
    for (auto _ : state) {
        Sheet s = sheet_of_edge(mesh, e);
        hexes = s.hexes.size();
        benchmark::DoNotOptimize(hexes);
    }
    state.counters["mesh_hexes"] = static_cast<double>(mesh.cell_count());
    state.counters["sheet_hexes"] = static_cast<double>(hexes);
}
BENCHMARK(BM_SheetOfEdge)->Arg(12)->Arg(100)->Unit(benchmark::kMillisecond);

void BM_ExtractSheet(benchmark::State& state) {
    const int nz = static_cast<int>(state.range(0));
    const bool compact = state.range(1) != 0;
    std::size_t removed = 0;
    for (auto _ : state) {
        state.PauseTiming();
        HexMesh mesh = grid(nz);
        // A copy has no spare capacity: without reserve() the first added hex would reallocate
        // every array (a cost of the mesh size, not of the edit). See docs/benchmarks.md.
        if (state.range(2)) mesh.reserve(mesh.vertex_slots() + 100'000, mesh.cell_slots() + 100'000);
        Edge e = middle_z_edge(mesh, nz);
        state.ResumeTiming();
        auto r = extract_sheet(mesh, e);
        if (compact) mesh.collect_garbage();
        state.PauseTiming();
        if (!r) state.SkipWithError(r.error().message.c_str());
        else removed = r.value().removed_hexes;
        {
            HexMesh dying = std::move(mesh);  // destruction is not timed
        }
        state.ResumeTiming();
    }
    state.counters["mesh_hexes"] = static_cast<double>(grid(nz).cell_count());
    state.counters["removed_hexes"] = static_cast<double>(removed);
}
BENCHMARK(BM_ExtractSheet)->Args({12, 0, 1})->Args({100, 0, 1})->Args({100, 1, 1})->Args({100, 0, 0})->Unit(benchmark::kMillisecond)->Iterations(3);

void BM_Pillow(benchmark::State& state) {
    const int nz = static_cast<int>(state.range(0));
    std::size_t created = 0, set_size = 0;
    for (auto _ : state) {
        state.PauseTiming();
        HexMesh mesh = grid(nz);
        std::vector<Cell> set;
        for (Cell c : mesh.cells())
            if (c.idx() < 100 * 100 * (nz / 2)) set.push_back(c);  // the lower half
        set_size = set.size();
        if (state.range(1)) mesh.reserve(mesh.vertex_slots() + 600'000, mesh.cell_slots() + 600'000);
        state.ResumeTiming();
        auto r = pillow(mesh, set);
        state.PauseTiming();
        if (!r) state.SkipWithError(r.error().message.c_str());
        else created = r.value().new_hexes.size();
        {
            HexMesh dying = std::move(mesh);
        }
        state.ResumeTiming();
    }
    state.counters["set_hexes"] = static_cast<double>(set_size);
    state.counters["new_hexes"] = static_cast<double>(created);
}
BENCHMARK(BM_Pillow)->Args({12, 1})->Args({100, 1})->Args({100, 0})->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace
