// The closest-point tree behind TriangleSurface (libopt/src/closest_point_tree.h): the closest
// point of one triangle against points sampled on it, and the tree's answers against a search
// of every primitive, with and without hints, on a soup of triangles and segments.
#include "closest_point_tree.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

namespace hexsheet::opt_detail {
namespace {

Vec3 random_point(std::mt19937_64& rng, double scale) {
    std::uniform_real_distribution<double> u(-scale, scale);
    return {u(rng), u(rng), u(rng)};
}

TEST(ClosestOnTriangle, IsOnTheTriangleAndNoSampledPointOfItIsCloser) {
    std::mt19937_64 rng(11);
    for (int trial = 0; trial < 300; ++trial) {
        const Vec3 a = random_point(rng, 1.0), b = random_point(rng, 1.0), c = random_point(rng, 1.0);
        if (length(cross(b - a, c - a)) < 1e-3) continue;
        const Vec3 p = random_point(rng, 2.0);
        const Vec3 q = closest_on_triangle(p, a, b, c);
        // q = a + v (b - a) + w (c - a) with v, w >= 0, v + w <= 1 (least squares, then checked).
        const Vec3 e1 = b - a, e2 = c - a, r = q - a;
        const double g11 = dot(e1, e1), g12 = dot(e1, e2), g22 = dot(e2, e2), det = g11 * g22 - g12 * g12;
        const double v = (g22 * dot(r, e1) - g12 * dot(r, e2)) / det, w = (g11 * dot(r, e2) - g12 * dot(r, e1)) / det;
        EXPECT_GE(v, -1e-9);
        EXPECT_GE(w, -1e-9);
        EXPECT_LE(v + w, 1.0 + 1e-9);
        EXPECT_LT(length(a + v * e1 + w * e2 - q), 1e-9) << "q is off the triangle's plane";
        const double d = length(p - q);
        const int n = 60;
        for (int i = 0; i <= n; ++i)
            for (int j = 0; i + j <= n; ++j) {
                const Vec3 s = a + (static_cast<double>(i) / n) * e1 + (static_cast<double>(j) / n) * e2;
                ASSERT_GE(length(p - s), d - 1e-12) << "trial " << trial;
            }
    }
}

// Slivers (twice the area down to 2e-12 of the longest edge squared: TriangleSurface treats down
// to 1e-12 as a triangle): the answer lies on the triangle, i.e. within its width of its edges,
// and is no farther than the edges' closest point and no nearer than that less the width (to
// 1e-9 of the longest edge).
TEST(ClosestOnTriangle, OnASliverStaysOnTheTriangle) {
    std::mt19937_64 rng(12);
    for (const double ratio : {1e-6, 1e-8, 1e-10, 1e-11, 2e-12}) {
        for (int trial = 0; trial < 2000; ++trial) {
            const Vec3 a = random_point(rng, 1.0), b = random_point(rng, 1.0);
            const Vec3 ab = b - a;
            // c near the segment: along it, then off it by ratio times its length.
            std::uniform_real_distribution<double> along(-0.2, 1.2);
            Vec3 side = cross(ab, random_point(rng, 1.0));
            if (length(side) < 1e-6) continue;
            side = side * (ratio * length(ab) / length(side));
            const Vec3 c = a + along(rng) * ab + side;
            const double longest = std::max({length(b - a), length(c - b), length(a - c)});
            const double width = length(cross(b - a, c - a)) / longest;
            // Half the points anywhere, half just over the sliver's face (where the face's
            // barycentrics are computed).
            std::uniform_real_distribution<double> unit(0.0, 1.0);
            double u = unit(rng), v = unit(rng);
            if (u + v > 1.0) u = 1.0 - u, v = 1.0 - v;
            const Vec3 normal = cross(b - a, c - a);
            const Vec3 p = trial % 2 == 0 ? random_point(rng, 2.0)
                                          : a + u * (b - a) + v * (c - a) + normal * (unit(rng) * 1e-3 * longest / length(normal));
            const Vec3 q = closest_on_triangle(p, a, b, c);
            double to_edges = std::numeric_limits<double>::infinity(), q_to_edges = to_edges;
            for (const auto& [u, v] : {std::pair{a, b}, std::pair{b, c}, std::pair{c, a}}) {
                to_edges = std::min(to_edges, length(closest_on_segment(p, u, v) - p));
                q_to_edges = std::min(q_to_edges, length(closest_on_segment(q, u, v) - q));
            }
            const double tolerance = width + 1e-9 * longest;
            ASSERT_TRUE(std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.z)) << "ratio " << ratio << ", trial " << trial;
            ASSERT_LE(q_to_edges, tolerance) << "the answer is off the sliver: ratio " << ratio << ", trial " << trial;
            ASSERT_LE(length(p - q), to_edges + 1e-9 * longest) << "ratio " << ratio << ", trial " << trial;
            ASSERT_GE(length(p - q), to_edges - tolerance) << "ratio " << ratio << ", trial " << trial;
        }
    }
}

TEST(ClosestOnSegment, ClampsToTheEndsAndHandlesAPoint) {
    const Vec3 a{0, 0, 0}, b{2, 0, 0};
    EXPECT_EQ(closest_on_segment({1, 1, 0}, a, b), (Vec3{1, 0, 0}));
    EXPECT_EQ(closest_on_segment({-1, 1, 0}, a, b), a);
    EXPECT_EQ(closest_on_segment({5, -1, 3}, a, b), b);
    EXPECT_EQ(closest_on_segment({5, -1, 3}, a, a), a);
}

struct Soup {
    std::vector<ClosestPointTree::Primitive> primitives;
};

/// Small random triangles and, every tenth, a segment, ids 3 apart (not dense).
Soup soup(std::size_t count, std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    Soup s;
    for (std::size_t i = 0; i < count; ++i) {
        const Vec3 centre = random_point(rng, 1.0);
        ClosestPointTree::Primitive q{centre + random_point(rng, 0.05), centre + random_point(rng, 0.05), centre + random_point(rng, 0.05),
                                      static_cast<std::int32_t>(3 * i), i % 10 == 9};
        s.primitives.push_back(q);
    }
    return s;
}

double brute_force(const Soup& s, const Vec3& p) {
    double best = std::numeric_limits<double>::infinity();
    for (const auto& q : s.primitives) {
        const Vec3 c = q.segment ? closest_on_segment(p, q.a, q.b) : closest_on_triangle(p, q.a, q.b, q.c);
        best = std::min(best, squared_length(c - p));
    }
    return best;
}

TEST(ClosestPointTree, AgreesWithASearchOfEveryPrimitiveWithAndWithoutHints) {
    const Soup s = soup(3000, 5);
    const ClosestPointTree tree(s.primitives);
    ASSERT_EQ(tree.size(), s.primitives.size());
    std::mt19937_64 rng(6);
    std::uniform_int_distribution<std::size_t> pick(0, s.primitives.size() - 1);
    for (int i = 0; i < 2000; ++i) {
        // Far and near points: the near ones sit on a primitive's corner, moved a little.
        const Vec3 p = i % 2 == 0 ? random_point(rng, 1.5) : s.primitives[pick(rng)].a + random_point(rng, 1e-3);
        const double expected = brute_force(s, p);
        const ClosestPointTree::Hit plain = tree.closest(p);
        ASSERT_EQ(plain.squared_distance, expected) << "query " << i;
        EXPECT_EQ(squared_length(plain.point - p), plain.squared_distance);
        ASSERT_EQ(plain.id % 3, 0);
        // Any hint, a right or a wrong one, or an id the tree does not hold.
        for (const std::int32_t hint : {plain.id, s.primitives[pick(rng)].id, std::int32_t{1}, std::int32_t{-1}, std::int32_t{1 << 30}})
            ASSERT_EQ(tree.closest(p, hint).squared_distance, expected) << "query " << i << ", hint " << hint;
    }
}

TEST(ClosestPointTree, ATriangleWinsOverSegmentsAsCloseWhateverTheHint) {
    // The segment is the triangle's edge (a, b); a point beyond that edge is as close to both.
    const Vec3 a{0, 0, 0}, b{1, 0, 0}, c{0, 1, 0};
    std::vector<ClosestPointTree::Primitive> ps;
    for (int copy = 0; copy < 20; ++copy) ps.push_back({a, b, b, 100 + copy, true});
    ps.push_back({a, b, c, 7, false});
    const ClosestPointTree tree(ps);
    for (const std::int32_t hint : {-1, 100, 7, 119}) {
        const auto hit = tree.closest({0.5, -1.0, 0.0}, hint);
        EXPECT_EQ(hit.id, 7) << "hint " << hint;
        EXPECT_DOUBLE_EQ(hit.squared_distance, 1.0);
    }
}

TEST(ClosestPointTree, EmptyTreeHasNoAnswerAndOneSegmentIsFound) {
    const ClosestPointTree empty;
    EXPECT_TRUE(empty.empty());
    EXPECT_EQ(empty.closest({1, 2, 3}).id, -1);
    EXPECT_EQ(empty.closest({1, 2, 3}, 0).squared_distance, std::numeric_limits<double>::infinity());
    const ClosestPointTree one({{{0, 0, 0}, {0, 0, 2}, {0, 0, 2}, 4, true}});
    const auto hit = one.closest({3, 4, 1}, 4);
    EXPECT_EQ(hit.id, 4);
    EXPECT_EQ(hit.point, (Vec3{0, 0, 1}));
    EXPECT_DOUBLE_EQ(hit.squared_distance, 25.0);
}

TEST(ClosestPointTree, ManyCoincidentPrimitivesAreBuiltAndSearched) {
    // Equal centres: the median split still halves them (by index), and the query does not open
    // every box as close as the best (a smoke test: the time is not measured).
    std::vector<ClosestPointTree::Primitive> ps;
    for (int i = 0; i < 100000; ++i) ps.push_back({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, i, false});
    const ClosestPointTree tree(std::move(ps));
    const auto hit = tree.closest({0.25, 0.25, 2.0});
    EXPECT_DOUBLE_EQ(hit.squared_distance, 4.0);
    EXPECT_GE(hit.id, 0);
}

TEST(ClosestPointTree, AQueryWithANanCoordinateGetsAPrimitiveAndANanDistance) {
    const ClosestPointTree tree({{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, 3, false}, {{5, 0, 0}, {6, 0, 0}, {5, 1, 0}, 8, false}});
    const auto hit = tree.closest({std::nan(""), 0.0, 0.0}, 8);
    EXPECT_GE(hit.id, 0);
    EXPECT_TRUE(std::isnan(hit.squared_distance));
}

}  // namespace
}  // namespace hexsheet::opt_detail
