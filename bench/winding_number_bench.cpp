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
#include <map>
#include <random>
#include <utility>
#include <vector>

#include "hexsheet/sheet/winding_number.h"

namespace {

using namespace hexsheet;

struct Sphere {
    std::vector<Vec3> points;
    std::vector<std::array<std::int32_t, 3>> triangles;
};

/// Unit icosphere with 20 * 4^level triangles, outward oriented.
Sphere icosphere(int level) {
    const double t = (1.0 + std::sqrt(5.0)) / 2.0;
    Sphere s;
    s.points = {{-1, t, 0},  {1, t, 0},  {-1, -t, 0}, {1, -t, 0}, {0, -1, t},  {0, 1, t},
                {0, -1, -t}, {0, 1, -t}, {t, 0, -1},  {t, 0, 1},  {-t, 0, -1}, {-t, 0, 1}};
    s.triangles = {{0, 11, 5}, {0, 5, 1}, {0, 1, 7}, {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                   {3, 9, 4},  {3, 4, 2}, {3, 2, 6}, {3, 6, 8},  {3, 8, 9},   {4, 9, 5}, {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
    for (Vec3& p : s.points) p /= length(p);
    for (int l = 0; l < level; ++l) {
        std::map<std::pair<std::int32_t, std::int32_t>, std::int32_t> midpoints;
        auto midpoint = [&](std::int32_t a, std::int32_t b) {
            const auto key = std::minmax(a, b);
            if (auto it = midpoints.find(key); it != midpoints.end()) return it->second;
            const Vec3 m = s.points[static_cast<std::size_t>(a)] + s.points[static_cast<std::size_t>(b)];
            s.points.push_back(m / length(m));
            return midpoints.emplace(key, static_cast<std::int32_t>(s.points.size() - 1)).first->second;
        };
        std::vector<std::array<std::int32_t, 3>> finer;
        for (const auto& [a, b, c] : s.triangles) {
            const std::int32_t ab = midpoint(a, b), bc = midpoint(b, c), ca = midpoint(c, a);
            finer.insert(finer.end(), {{a, ab, ca}, {b, bc, ab}, {c, ca, bc}, {ab, bc, ca}});
        }
        s.triangles = std::move(finer);
    }
    return s;
}

const Sphere& sphere() {
    static const Sphere s = icosphere(6);  // 81,920 triangles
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
