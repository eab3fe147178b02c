// The peer: the same work in VTK 9.1 (Debian libvtk9-dev), from the same vertex / hex lists.
//
// - build: vtkPoints::InsertNextPoint for every point, vtkUnstructuredGrid::InsertNextCell for
//   every hex (connectivity pre-allocated with AllocateExact, as VTK's examples do), then
//   BuildLinks(), the vertex → cell lists, VTK's closest equivalent of hexsheet's reverse
//   adjacency. VTK stores no faces or edges, so it does less work than add_cell.
// - cell pass: GetCellPoints plus GetCellNeighbors over the six faces of every cell
//   (vtkHexahedron::GetFaceArray gives the face corners), the equivalent of cell_vertices +
//   cell_neighbors; point pass: GetPointCells for every point.
// - memory: RSS growth in a forked child, and vtkUnstructuredGrid::GetActualMemorySize() before
//   and after BuildLinks().
// - vtkMeshQuality with the hex measure set to ScaledJacobian (VTK's copy of Verdict).
//
// VTK's SMP backend (TBB in Debian) is set to Sequential so that every figure is single-threaded,
// like ours.
// This program is linked with kernel_bench.cpp and quality_bench.cpp, so one run times both.
#include <benchmark/benchmark.h>

#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkHexahedron.h>
#include <vtkIdList.h>
#include <vtkMeshQuality.h>
#include <vtkPoints.h>
#include <vtkSmartPointer.h>
#include <vtkUnstructuredGrid.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <stdexcept>

#include "bench_common.h"

namespace hexsheet::bench {
namespace {

// vtkSMPTools.h of VTK 9.1 does not compile as C++20 (a template-id constructor), so the backend
// is chosen through the environment variable VTK reads when its SMP layer first starts. The
// "threads" counters (tasks of this process) show whether it took effect: 1 means no workers.
void single_thread() {
    static const bool set = [] { return setenv("VTK_SMP_BACKEND_IN_USE", "Sequential", 0) == 0; }();
    if (!set) throw std::runtime_error("vtk_peer_bench: cannot set VTK_SMP_BACKEND_IN_USE");
}

double thread_count() {
    double n = 0;
    for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator("/proc/self/task")) ++n;
    return n;
}

vtkSmartPointer<vtkUnstructuredGrid> build_vtk(const GridLists& g, bool links) {
    auto points = vtkSmartPointer<vtkPoints>::New();
    points->SetDataTypeToDouble();
    for (const Vec3& p : g.points) points->InsertNextPoint(p.x, p.y, p.z);
    auto grid = vtkSmartPointer<vtkUnstructuredGrid>::New();
    grid->SetPoints(points);
    grid->AllocateExact(static_cast<vtkIdType>(g.hexes.size()), static_cast<vtkIdType>(8 * g.hexes.size()));
    vtkIdType ids[8];
    for (const auto& h : g.hexes) {
        for (int i = 0; i < 8; ++i) ids[i] = h[static_cast<std::size_t>(i)];
        grid->InsertNextCell(VTK_HEXAHEDRON, 8, ids);
    }
    if (links) grid->BuildLinks();
    return grid;
}

vtkUnstructuredGrid* cached_vtk(int n, bool perturbed) {
    static std::map<std::pair<int, bool>, vtkSmartPointer<vtkUnstructuredGrid>> cache;
    auto it = cache.find({n, perturbed});
    if (it == cache.end()) it = cache.emplace(std::pair{n, perturbed}, build_vtk(cached_grid(n, perturbed), true)).first;
    return it->second;
}

void build_benchmark(benchmark::State& state, bool links) {
    single_thread();
    const GridLists& g = cached_grid(static_cast<int>(state.range(0)), false);
    double seconds = 0;
    for (auto _ : state) {
        const auto start = std::chrono::steady_clock::now();
        vtkSmartPointer<vtkUnstructuredGrid> grid = build_vtk(g, links);
        const auto stop = std::chrono::steady_clock::now();
        benchmark::DoNotOptimize(grid->GetNumberOfCells());
        const double t = std::chrono::duration<double>(stop - start).count();
        state.SetIterationTime(t);
        seconds += t;
    }
    state.counters["ns_per_hex"] = seconds * 1e9 / (static_cast<double>(state.iterations()) * static_cast<double>(g.hexes.size()));
    state.counters["threads"] = thread_count();
}

void BM_vtk_build(benchmark::State& state) { build_benchmark(state, false); }
void BM_vtk_build_links(benchmark::State& state) { build_benchmark(state, true); }

void per_item_counter(benchmark::State& state, const char* name, double items) {
    state.counters[name] = benchmark::Counter(items, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

void BM_vtk_cell_pass(benchmark::State& state) {
    single_thread();
    vtkUnstructuredGrid* grid = cached_vtk(static_cast<int>(state.range(0)), false);
    auto neighbors = vtkSmartPointer<vtkIdList>::New();
    const vtkIdType cells = grid->GetNumberOfCells();
    for (auto _ : state) {
        std::int64_t sum = 0;
        for (vtkIdType c = 0; c < cells; ++c) {
            vtkIdType npts = 0;
            const vtkIdType* pts = nullptr;
            grid->GetCellPoints(c, npts, pts);
            for (vtkIdType i = 0; i < npts; ++i) sum += pts[i];
            for (vtkIdType f = 0; f < 6; ++f) {
                const vtkIdType* local = vtkHexahedron::GetFaceArray(f);
                const vtkIdType face[4] = {pts[local[0]], pts[local[1]], pts[local[2]], pts[local[3]]};
                grid->GetCellNeighbors(c, 4, face, neighbors);
                sum += neighbors->GetNumberOfIds() ? neighbors->GetId(0) : -1;
            }
        }
        benchmark::DoNotOptimize(sum);
    }
    per_item_counter(state, "ns_per_cell", static_cast<double>(cells));
}

void BM_vtk_point_cells_pass(benchmark::State& state) {
    single_thread();
    vtkUnstructuredGrid* grid = cached_vtk(static_cast<int>(state.range(0)), false);
    const vtkIdType points = grid->GetNumberOfPoints();
    for (auto _ : state) {
        std::int64_t sum = 0;
        for (vtkIdType p = 0; p < points; ++p) {
            vtkIdType ncells = 0;
            vtkIdType* cells = nullptr;
            grid->GetPointCells(p, ncells, cells);
            for (vtkIdType i = 0; i < ncells; ++i) sum += cells[i];
        }
        benchmark::DoNotOptimize(sum);
    }
    per_item_counter(state, "ns_per_vertex", static_cast<double>(points));
}

void BM_vtk_memory(benchmark::State& state) {
    single_thread();
    const GridLists& g = cached_grid(static_cast<int>(state.range(0)), false);
    MemoryGrowth growth;
    for (auto _ : state) {
        growth = measure_in_child([&](auto&& sample) {
            vtkSmartPointer<vtkUnstructuredGrid> grid = build_vtk(g, false);
            const double without_links = static_cast<double>(grid->GetActualMemorySize());
            grid->BuildLinks();
            sample(static_cast<double>(grid->GetActualMemorySize()) - without_links);
            return without_links;
        });
    }
    const double hexes = static_cast<double>(g.hexes.size());
    state.counters["rss_B_per_hex"] = growth.resident / hexes;
    state.counters["peak_rss_B_per_hex"] = growth.peak / hexes;
    state.counters["malloc_B_per_hex"] = growth.malloc_live / hexes;
    // GetActualMemorySize() is documented in KiB; VTK 9.1's static cell links report theirs in
    // what is evidently bytes (their growth ≈ 9 vtkIdType per hex), so the two are shown apart.
    state.counters["vtk_actual_KiB_x1024_per_hex_without_links"] = growth.extra * 1024.0 / hexes;
    state.counters["vtk_actual_links_units_per_hex"] = growth.extra2 / hexes;
}

void BM_vtk_mesh_quality_scaled_jacobian(benchmark::State& state) {
    single_thread();
    vtkUnstructuredGrid* grid = cached_vtk(static_cast<int>(state.range(0)), true);
    double lowest = 0;
    double seconds = 0;
    for (auto _ : state) {
        auto quality = vtkSmartPointer<vtkMeshQuality>::New();
        quality->SetInputData(grid);
        quality->SetHexQualityMeasureToScaledJacobian();
        const auto start = std::chrono::steady_clock::now();
        quality->Update();
        const auto stop = std::chrono::steady_clock::now();
        const double t = std::chrono::duration<double>(stop - start).count();
        state.SetIterationTime(t);
        seconds += t;
        vtkDataArray* values = quality->GetOutput()->GetCellData()->GetArray("Quality");
        if (!values) throw std::runtime_error("vtk_peer_bench: vtkMeshQuality produced no Quality array");
        lowest = values->GetRange(0)[0];
    }
    state.counters["min_scaled_jacobian"] = lowest;
    state.counters["threads"] = thread_count();
    state.counters["ns_per_cell"] = seconds * 1e9 / (static_cast<double>(state.iterations()) * static_cast<double>(grid->GetNumberOfCells()));
}

}  // namespace

BENCHMARK(BM_vtk_build)->Arg(20)->Arg(100)->UseManualTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_vtk_build_links)->Arg(20)->Arg(100)->UseManualTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_vtk_cell_pass)->Arg(20)->Arg(50)->Arg(100)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_vtk_point_cells_pass)->Arg(20)->Arg(100)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_vtk_memory)->Arg(20)->Arg(100)->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_vtk_mesh_quality_scaled_jacobian)->Arg(20)->Arg(100)->UseManualTime()->Unit(benchmark::kMillisecond);

}  // namespace hexsheet::bench
