// Closest-point queries on a triangle surface: TriangleSurface (our tree,
// libopt/src/closest_point_tree.h) against CGAL's AABB tree, the peer it replaced, in the same
// run. The surface is the icosphere of 81,920 triangles of tests/surface_cases.h, or the model
// named by HEXSHEET_CLOSEST_MODEL (an OFF, OBJ, STL or PLY file; bunny00.off from the real
// models has 75,408 triangles). Queries: 10,000 points off the surface by up to 2 % of its
// bounding-box diagonal (far) or 0.1 % (near: the optimiser's sliding vertices after a trial
// step), answered from scratch (no hint) and from a hint, the triangle found for the same point
// before it moved by a twentieth of that offset (each trial step moves a sliding vertex a little
// from where its last projection was). items_per_second is
// queries per second; max_difference is the largest difference in distance between the two
// trees over all the points (they must agree to round-off).
#include <benchmark/benchmark.h>

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Simple_cartesian.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <vector>

#include "hexsheet/opt/triangle_surface.h"
#include "surface_cases.h"

namespace {

using namespace hexsheet;

using Kernel = CGAL::Simple_cartesian<double>;
using CgalTriangles = std::vector<Kernel::Triangle_3>;
using CgalTree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, CGAL::AABB_triangle_primitive<Kernel, CgalTriangles::const_iterator>>>;

struct Case {
    TriangleSurface surface;
    CgalTriangles triangles;
    CgalTree tree;
    struct Queries {
        std::vector<Vec3> points;
        std::vector<std::int32_t> hints;
        std::vector<CgalTriangles::const_iterator> cgal_hints;
    };
    Queries far, near;

    explicit Case(TriangleSurface s) : surface(std::move(s)) {
        const auto points = surface.points();
        for (const auto& t : surface.triangles()) {
            const Vec3 &a = points[static_cast<std::size_t>(t[0])], &b = points[static_cast<std::size_t>(t[1])], &c = points[static_cast<std::size_t>(t[2])];
            triangles.emplace_back(Kernel::Point_3(a.x, a.y, a.z), Kernel::Point_3(b.x, b.y, b.z), Kernel::Point_3(c.x, c.y, c.z));
        }
        tree.insert(triangles.cbegin(), triangles.cend());
        tree.build();
        tree.accelerate_distance_queries();
        far = make_queries(0.02, 7);
        near = make_queries(0.001, 8);
    }
    Queries make_queries(double offset, std::uint64_t seed) const {
        const auto points = surface.points();
        const double d = offset * surface.bounding_box_diagonal() / std::sqrt(3.0);
        std::mt19937_64 rng(seed);
        std::uniform_int_distribution<std::size_t> pick(0, surface.triangles().size() - 1);
        std::uniform_real_distribution<double> unit(-1.0, 1.0), weight(0.0, 1.0);
        Queries out;
        while (out.points.size() < 10000) {
            const auto& t = surface.triangles()[pick(rng)];
            double u = weight(rng), v = weight(rng);
            if (u + v > 1.0) u = 1.0 - u, v = 1.0 - v;
            const Vec3& a = points[static_cast<std::size_t>(t[0])];
            const Vec3 on = a + u * (points[static_cast<std::size_t>(t[1])] - a) + v * (points[static_cast<std::size_t>(t[2])] - a);
            const Vec3 off{unit(rng), unit(rng), unit(rng)};
            const Vec3 step{unit(rng), unit(rng), unit(rng)};
            out.points.push_back(on + d * off);
            const Vec3 before = out.points.back() + (0.05 * d) * step;
            out.hints.push_back(surface.closest(before).triangle);
            out.cgal_hints.push_back(tree.closest_point_and_primitive(Kernel::Point_3(before.x, before.y, before.z)).second);
        }
        return out;
    }
    double max_difference() const {
        double worst = 0.0;
        for (const Queries* set : {&far, &near})
        for (const Vec3& q : set->points) {
            const Kernel::Point_3 c = tree.closest_point(Kernel::Point_3(q.x, q.y, q.z));
            const double cgal = length(Vec3{c.x(), c.y(), c.z()} - q);
            worst = std::max(worst, std::abs(surface.closest(q).distance - cgal));
        }
        return worst;
    }
};

const Case& the_case() {
    static const Case c = [] {
        if (const char* path = std::getenv("HEXSHEET_CLOSEST_MODEL")) {
            auto s = TriangleSurface::read(path);
            if (!s) {
                std::fprintf(stderr, "closest_point_bench: %s\n", s.error().message.c_str());
                std::exit(2);
            }
            return Case(std::move(*s));
        }
        cases::TriangleArrays sphere = cases::icosphere(6, 1.0);
        return Case(TriangleSurface::from_triangles(std::move(sphere.points), std::move(sphere.triangles)).value());
    }();
    return c;
}

void counters(benchmark::State& state) {
    state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
    state.counters["triangles"] = static_cast<double>(the_case().surface.triangles().size());
}

/// Args: 1 for queries from a hint; 1 for the near queries.
void BM_Closest_hexsheet(benchmark::State& state) {
    const Case& c = the_case();
    const bool hinted = state.range(0) != 0;
    const Case::Queries& qs = state.range(1) != 0 ? c.near : c.far;
    std::size_t i = 0;
    for (auto _ : state) {
        benchmark::DoNotOptimize(hinted ? c.surface.closest(qs.points[i], qs.hints[i]) : c.surface.closest(qs.points[i]));
        if (++i == qs.points.size()) i = 0;
    }
    counters(state);
    state.counters["max_difference"] = c.max_difference();
}
BENCHMARK(BM_Closest_hexsheet)->ArgsProduct({{0, 1}, {0, 1}})->ArgNames({"hint", "near"})->Unit(benchmark::kNanosecond);

void BM_Closest_CGAL(benchmark::State& state) {
    const Case& c = the_case();
    const bool hinted = state.range(0) != 0;
    const Case::Queries& qs = state.range(1) != 0 ? c.near : c.far;
    std::size_t i = 0;
    for (auto _ : state) {
        const Kernel::Point_3 q(qs.points[i].x, qs.points[i].y, qs.points[i].z);
        if (hinted) {
            const auto start = qs.cgal_hints[i];
            benchmark::DoNotOptimize(c.tree.closest_point_and_primitive(q, {Kernel::Construct_projected_point_3()(*start, q), start}));
        } else {
            benchmark::DoNotOptimize(c.tree.closest_point_and_primitive(q));
        }
        if (++i == qs.points.size()) i = 0;
    }
    counters(state);
}
BENCHMARK(BM_Closest_CGAL)->ArgsProduct({{0, 1}, {0, 1}})->ArgNames({"hint", "near"})->Unit(benchmark::kNanosecond);

void BM_Build_hexsheet(benchmark::State& state) {
    const Case& c = the_case();
    const auto points = c.surface.points();
    const auto triangles = c.surface.triangles();
    for (auto _ : state) {
        auto s = TriangleSurface::from_triangles({points.begin(), points.end()}, {triangles.begin(), triangles.end()});
        benchmark::DoNotOptimize(s->area());
    }
    counters(state);
}
BENCHMARK(BM_Build_hexsheet)->Unit(benchmark::kMillisecond);

void BM_Build_CGAL(benchmark::State& state) {
    const Case& c = the_case();
    for (auto _ : state) {
        CgalTree tree(c.triangles.cbegin(), c.triangles.cend());
        tree.accelerate_distance_queries();
        benchmark::DoNotOptimize(tree.size());
    }
    counters(state);
}
BENCHMARK(BM_Build_CGAL)->Unit(benchmark::kMillisecond);

}  // namespace
