// Kernel benchmarks: building an n^3 grid through add_vertex / add_cell, one pass over every
// cell's 8 vertices and 6 neighbours, one pass over every vertex's cells, and memory per hex.
// Sizes 20^3 (8,000 hexes) and 100^3 (1M hexes), to show the scaling. See docs/benchmarks.md.
#include <benchmark/benchmark.h>

#include <chrono>
#include <map>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "bench_common.h"

namespace hexsheet::bench {
namespace {

// Time only the build: the lists are made once, the mesh is destroyed outside the timed region.
void build_benchmark(benchmark::State& state, bool reserve) {
    const GridLists& g = cached_grid(static_cast<int>(state.range(0)), false);
    double seconds = 0;
    for (auto _ : state) {
        const auto start = std::chrono::steady_clock::now();
        HexMesh mesh = build_mesh(g, reserve);
        const auto stop = std::chrono::steady_clock::now();
        benchmark::DoNotOptimize(mesh.cell_count());
        const double t = std::chrono::duration<double>(stop - start).count();
        state.SetIterationTime(t);
        seconds += t;
    }
    // Counter rates would divide by CPU time, which includes the untimed destruction: divide here.
    state.counters["ns_per_hex"] = seconds * 1e9 / (static_cast<double>(state.iterations()) * static_cast<double>(g.hexes.size()));
}

void BM_hexsheet_build(benchmark::State& state) { build_benchmark(state, false); }
void BM_hexsheet_build_reserved(benchmark::State& state) { build_benchmark(state, true); }

const HexMesh& cached_mesh(int n) {
    static std::map<int, HexMesh> cache;
    auto it = cache.find(n);
    if (it == cache.end()) it = cache.emplace(n, build_mesh(cached_grid(n, false), false)).first;
    return it->second;
}

void per_cell_counter(benchmark::State& state, std::size_t items) {
    state.counters["ns_per_cell"] = benchmark::Counter(static_cast<double>(items),
                                                       benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

void BM_hexsheet_cell_pass(benchmark::State& state) {
    const HexMesh& mesh = cached_mesh(static_cast<int>(state.range(0)));
    for (auto _ : state) {
        std::int64_t sum = 0;
        for (Cell c : mesh.cells()) {
            for (Vertex v : mesh.cell_vertices(c)) sum += v.idx();
            for (Cell d : mesh.cell_neighbors(c)) sum += d.idx();
        }
        benchmark::DoNotOptimize(sum);
    }
    per_cell_counter(state, mesh.cell_count());
}

void BM_hexsheet_vertex_cells_pass(benchmark::State& state) {
    const HexMesh& mesh = cached_mesh(static_cast<int>(state.range(0)));
    for (auto _ : state) {
        std::int64_t sum = 0;
        for (Vertex v : mesh.vertices())
            for (Cell c : mesh.vertex_cells(v)) sum += c.idx();
        benchmark::DoNotOptimize(sum);
    }
    state.counters["ns_per_vertex"] = benchmark::Counter(static_cast<double>(mesh.vertex_count()),
                                                         benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

// Bytes held by the built-in property arrays, from the public property API: size × element size,
// and capacity × element size (what the vectors have reserved).
template <typename H, typename T>
void add_array(const HexMesh& mesh, const std::string& name, double& size_bytes, double& capacity_bytes, std::size_t& counted) {
    auto p = mesh.find_property<H, T>(name);
    if (!p) throw std::runtime_error("kernel_bench: built-in property '" + name + "' not found (kernel layout changed?)");
    size_bytes += static_cast<double>(p->raw().size() * sizeof(T));
    capacity_bytes += static_cast<double>(p->raw().capacity() * sizeof(T));
    ++counted;
}

struct ArrayBytes { double size = 0, capacity = 0; std::size_t counted = 0, total = 0; };

ArrayBytes property_bytes(const HexMesh& mesh) {
    ArrayBytes b;
    add_array<Vertex, Vec3>(mesh, "position", b.size, b.capacity, b.counted);
    add_array<Vertex, std::uint8_t>(mesh, "hexsheet:deleted", b.size, b.capacity, b.counted);
    add_array<Vertex, std::int32_t>(mesh, "hexsheet:first_cell_slot", b.size, b.capacity, b.counted);
    add_array<Vertex, std::int32_t>(mesh, "hexsheet:first_edge_slot", b.size, b.capacity, b.counted);
    add_array<Edge, std::array<Vertex, 2>>(mesh, "hexsheet:vertices", b.size, b.capacity, b.counted);
    add_array<Edge, std::array<std::int32_t, 2>>(mesh, "hexsheet:next_slot", b.size, b.capacity, b.counted);
    add_array<Edge, std::int32_t>(mesh, "hexsheet:first_face_slot", b.size, b.capacity, b.counted);
    add_array<Edge, std::uint8_t>(mesh, "hexsheet:deleted", b.size, b.capacity, b.counted);
    add_array<Face, std::array<HalfEdge, 4>>(mesh, "hexsheet:halfedges", b.size, b.capacity, b.counted);
    add_array<Face, std::array<std::int32_t, 4>>(mesh, "hexsheet:next_slot", b.size, b.capacity, b.counted);
    add_array<Face, std::array<Cell, 2>>(mesh, "hexsheet:cells", b.size, b.capacity, b.counted);
    add_array<Face, std::uint8_t>(mesh, "hexsheet:deleted", b.size, b.capacity, b.counted);
    add_array<Cell, std::array<Vertex, 8>>(mesh, "hexsheet:vertices", b.size, b.capacity, b.counted);
    add_array<Cell, std::array<HalfFace, 6>>(mesh, "hexsheet:halffaces", b.size, b.capacity, b.counted);
    add_array<Cell, std::array<std::int32_t, 8>>(mesh, "hexsheet:next_slot", b.size, b.capacity, b.counted);
    add_array<Cell, std::uint8_t>(mesh, "hexsheet:deleted", b.size, b.capacity, b.counted);
    b.total = mesh.vertex_properties().names(true).size() + mesh.edge_properties().names(true).size() +
              mesh.face_properties().names(true).size() + mesh.cell_properties().names(true).size();
    return b;
}

// Not timed: one forked child per repetition builds the mesh and reports its memory growth.
void memory_benchmark(benchmark::State& state, bool reserve) {
    const GridLists& g = cached_grid(static_cast<int>(state.range(0)), false);
    MemoryGrowth growth;
    for (auto _ : state) {
        growth = measure_in_child([&](auto&& sample) {
            HexMesh mesh = build_mesh(g, reserve);
            sample();
            return static_cast<double>(mesh.cell_count());
        });
    }
    // Exact array bytes do not depend on the process: compute them here.
    const HexMesh mesh = build_mesh(g, reserve);
    const ArrayBytes arrays = property_bytes(mesh);
    const double hexes = static_cast<double>(g.hexes.size());
    state.counters["rss_B_per_hex"] = growth.resident / hexes;
    state.counters["peak_rss_B_per_hex"] = growth.peak / hexes;
    state.counters["malloc_B_per_hex"] = growth.malloc_live / hexes;
    state.counters["arrays_size_B_per_hex"] = arrays.size / hexes;
    state.counters["arrays_capacity_B_per_hex"] = arrays.capacity / hexes;
    state.counters["arrays_unaccounted"] = static_cast<double>(arrays.total - arrays.counted);
    state.counters["vertices_per_hex"] = static_cast<double>(mesh.vertex_count()) / hexes;
    state.counters["edges_per_hex"] = static_cast<double>(mesh.edge_count()) / hexes;
    state.counters["faces_per_hex"] = static_cast<double>(mesh.face_count()) / hexes;
}

void BM_hexsheet_memory(benchmark::State& state) { memory_benchmark(state, false); }
void BM_hexsheet_memory_reserved(benchmark::State& state) { memory_benchmark(state, true); }

}  // namespace

BENCHMARK(BM_hexsheet_build)->Arg(20)->Arg(100)->UseManualTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_hexsheet_build_reserved)->Arg(20)->Arg(100)->UseManualTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_hexsheet_cell_pass)->Arg(20)->Arg(100)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_hexsheet_vertex_cells_pass)->Arg(20)->Arg(100)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_hexsheet_memory)->Arg(20)->Arg(100)->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_hexsheet_memory_reserved)->Arg(100)->Iterations(1)->Unit(benchmark::kMillisecond);

}  // namespace hexsheet::bench
