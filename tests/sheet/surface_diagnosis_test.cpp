// Tests for libsheet/src/surface_diagnosis.cpp: small surfaces built here with hand-computed
// expectations, declared_faces on small files of each format (and on garbage and every truncation
// of them), and the CGAL sample models when the libcgal-dev data tarball is installed.
#include "hexsheet/sheet/surface_diagnosis.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "hexsheet/opt/triangle_surface.h"
#include "surface_cases.h"

namespace hexsheet {
namespace {

using Triangles = std::vector<std::array<std::int32_t, 3>>;

struct Soup {
    std::vector<Vec3> points;
    Triangles triangles;

    SurfaceDiagnosis diagnose(const SurfaceDiagnosisOptions& options = {}) const { return diagnose_surface(points, triangles, options); }
    // Appends another soup, renumbering its vertices after ours.
    void add(const Soup& other) {
        const auto offset = static_cast<std::int32_t>(points.size());
        points.insert(points.end(), other.points.begin(), other.points.end());
        for (auto t : other.triangles) triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
    }
};

// Axis-aligned cube [lo, lo + size]^3, 8 vertices, 12 triangles facing out.
// Vertex i has coordinates lo + size * (i & 1, (i >> 1) & 1, (i >> 2) & 1).
Soup cube(Vec3 lo = {0, 0, 0}, double size = 1) {
    Soup s;
    for (int i = 0; i < 8; ++i) s.points.push_back(lo + size * Vec3((i & 1), ((i >> 1) & 1), ((i >> 2) & 1)));
    // Each face as a quad counter-clockwise seen from outside, split along its 0-2 diagonal.
    const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
    for (const auto& q : quads) {
        s.triangles.push_back({q[0], q[1], q[2]});
        s.triangles.push_back({q[0], q[2], q[3]});
    }
    return s;
}

Soup soup_of(cases::TriangleArrays t) { return {std::move(t.points), std::move(t.triangles)}; }

// The icosahedron on the unit sphere (12 vertices, 20 triangles facing out), subdivided
// `levels` times with new vertices pushed onto the sphere (tests/surface_cases.h).
Soup icosphere(int levels) { return soup_of(cases::icosphere(levels, 1.0)); }

// A torus (radii 2 and 0.5) as an n x m grid of quads, each split in two, facing out (tests/surface_cases.h).
Soup torus(int n, int m) { return soup_of(cases::torus(2.0, 0.5, n, m)); }

bool contains(const std::vector<std::string>& findings, const std::string& text) {
    return std::any_of(findings.begin(), findings.end(), [&](const std::string& f) { return f.find(text) != std::string::npos; });
}
std::string joined(const std::vector<std::string>& findings) {
    std::string all;
    for (const auto& f : findings) all += "  " + f + "\n";
    return all;
}

// --- sound surfaces ---

TEST(SurfaceDiagnosis, CubeIsClosedManifoldGenusZeroWithUnitVolume) {
    const Soup s = cube();
    const SurfaceDiagnosis d = s.diagnose();
    EXPECT_EQ(d.vertices, 8u);
    EXPECT_EQ(d.triangles, 12u);
    EXPECT_EQ(d.degenerate_triangles, 0u);
    EXPECT_EQ(d.duplicate_triangles, 0u);
    EXPECT_EQ(d.boundary_edges, 0u);
    EXPECT_EQ(d.holes, 0u);
    EXPECT_EQ(d.non_manifold_edges, 0u);
    EXPECT_EQ(d.non_manifold_vertices, 0u);
    EXPECT_EQ(d.inconsistent_edges, 0u);
    EXPECT_EQ(d.components, 1u);
    ASSERT_TRUE(d.genus.has_value());
    EXPECT_EQ(*d.genus, 0);
    EXPECT_TRUE(d.self_intersections_tested);
    EXPECT_EQ(d.self_intersecting_pairs, 0u);
    EXPECT_NEAR(d.signed_volume, 1.0, 1e-14);
    EXPECT_NEAR(d.area, 6.0, 1e-14);
    EXPECT_EQ(d.box_min, Vec3(0, 0, 0));
    EXPECT_EQ(d.box_max, Vec3(1, 1, 1));
    EXPECT_TRUE(d.closed());
    EXPECT_TRUE(d.manifold());
    EXPECT_FALSE(d.inside_out());
    EXPECT_TRUE(d.meshable());
    const auto findings = d.findings();
    ASSERT_EQ(findings.size(), 2u) << joined(findings);
    EXPECT_EQ(findings.front(), "8 vertices, 12 triangles in 1 component; area 6, bounding box (0, 0, 0) to (1, 1, 1)");
    EXPECT_EQ(findings.back(), "ready to mesh: closed, manifold, consistently oriented, genus 0, no self-intersections");
}

TEST(SurfaceDiagnosis, VolumeDoesNotDependOnWhereTheCubeIs) {
    // 2 x 2 x 2 far from the origin: 8 exactly (the apex is the box centre).
    const SurfaceDiagnosis d = cube({1e6, -3e6, 2e6}, 2).diagnose();
    EXPECT_NEAR(d.signed_volume, 8.0, 1e-9);
    EXPECT_NEAR(d.area, 24.0, 1e-9);
}

TEST(SurfaceDiagnosis, IcosahedronAndIcosphereAreGenusZero) {
    // Icosahedron with circumradius 1: edge a = 4 / sqrt(10 + 2 sqrt 5), volume 5/12 (3 + sqrt 5) a^3.
    const double a = 4 / std::sqrt(10 + 2 * std::sqrt(5.0));
    const SurfaceDiagnosis ico = icosphere(0).diagnose();
    EXPECT_TRUE(ico.closed() && ico.manifold());
    EXPECT_EQ(ico.genus, 0);
    EXPECT_NEAR(ico.signed_volume, 5.0 / 12 * (3 + std::sqrt(5.0)) * a * a * a, 1e-12);
    EXPECT_NEAR(ico.area, 5 * std::sqrt(3.0) * a * a, 1e-12);

    const Soup sphere = icosphere(3);  // 642 vertices, 1280 triangles
    const SurfaceDiagnosis d = sphere.diagnose();
    EXPECT_EQ(d.vertices, 642u);
    EXPECT_EQ(d.triangles, 1280u);
    EXPECT_TRUE(d.closed() && d.manifold());
    EXPECT_EQ(d.inconsistent_edges, 0u);
    EXPECT_EQ(d.components, 1u);
    EXPECT_EQ(d.genus, 0);
    EXPECT_EQ(d.self_intersecting_pairs, 0u);
    // Inscribed in the unit sphere, and finer than the icosahedron.
    EXPECT_LT(d.signed_volume, 4.0 / 3 * std::numbers::pi);
    EXPECT_GT(d.signed_volume, 0.98 * 4.0 / 3 * std::numbers::pi);
    EXPECT_TRUE(d.meshable());
}

TEST(SurfaceDiagnosis, TorusIsGenusOne) {
    const SurfaceDiagnosis d = torus(24, 12).diagnose();
    EXPECT_EQ(d.vertices, 288u);
    EXPECT_EQ(d.triangles, 576u);
    EXPECT_TRUE(d.closed() && d.manifold());
    EXPECT_EQ(d.components, 1u);
    EXPECT_EQ(d.genus, 1);
    EXPECT_EQ(d.self_intersecting_pairs, 0u);
    // The torus of volume 2 pi^2 R r^2 = pi^2, with its tube section a 12-gon (area factor
    // 12/(2 pi) sin(2 pi/12)) swept along a 24-gon (about 24/(2 pi) sin(2 pi/24)): 0.944 pi^2.
    const double polygon_factor = 12 / (2 * std::numbers::pi) * std::sin(2 * std::numbers::pi / 12) * 24 / (2 * std::numbers::pi) *
                                  std::sin(2 * std::numbers::pi / 24);
    EXPECT_NEAR(d.signed_volume, polygon_factor * std::numbers::pi * std::numbers::pi, 0.01);
    EXPECT_LT(d.signed_volume, std::numbers::pi * std::numbers::pi);
    EXPECT_TRUE(contains(d.findings(), "genus 1"));
}

TEST(SurfaceDiagnosis, TwoDisjointCubesAreTwoComponentsOfGenusZero) {
    Soup s = cube();
    s.add(cube({3, 0, 0}, 2));
    const SurfaceDiagnosis d = s.diagnose();
    EXPECT_EQ(d.components, 2u);
    EXPECT_EQ(d.genus, 0);
    EXPECT_TRUE(d.closed() && d.manifold());
    EXPECT_NEAR(d.signed_volume, 1.0 + 8.0, 1e-12);
    EXPECT_EQ(d.self_intersecting_pairs, 0u);
    EXPECT_TRUE(contains(d.findings(), "in 2 components"));
}

TEST(SurfaceDiagnosis, TorusAndSphereSumTheirGenus) {
    Soup s = torus(16, 8);
    Soup ball = icosphere(1);
    for (Vec3& p : ball.points) p += Vec3(10, 0, 0);
    s.add(ball);
    const SurfaceDiagnosis d = s.diagnose();
    EXPECT_EQ(d.components, 2u);
    EXPECT_EQ(d.genus, 1);
}

// --- broken surfaces ---

TEST(SurfaceDiagnosis, CubeWithoutAFaceIsOpenWithOneHole) {
    Soup s = cube();
    s.triangles.erase(s.triangles.begin(), s.triangles.begin() + 2);  // the z = 0 face
    const SurfaceDiagnosis d = s.diagnose();
    EXPECT_EQ(d.boundary_edges, 4u);
    EXPECT_EQ(d.holes, 1u);
    EXPECT_FALSE(d.closed());
    EXPECT_TRUE(d.manifold());
    EXPECT_FALSE(d.genus.has_value());
    EXPECT_FALSE(d.inside_out());
    EXPECT_FALSE(d.meshable());
    EXPECT_NEAR(d.area, 5.0, 1e-14);
    const auto findings = d.findings();
    EXPECT_TRUE(contains(findings, "open: 4 boundary edges in 1 hole (e.g. the edge between vertices 0 and 1)")) << joined(findings);
    EXPECT_EQ(findings.back(), "not ready to mesh: open");
}

TEST(SurfaceDiagnosis, CubeWithTwoOppositeFacesMissingHasTwoHoles) {
    Soup s = cube();
    s.triangles.erase(s.triangles.begin(), s.triangles.begin() + 4);  // z = 0 and z = 1
    const SurfaceDiagnosis d = s.diagnose();
    EXPECT_EQ(d.boundary_edges, 8u);
    EXPECT_EQ(d.holes, 2u);
    EXPECT_EQ(d.components, 1u);
}

TEST(SurfaceDiagnosis, CubeWithOneTriangleFlippedIsInconsistentButOrientable) {
    Soup s = cube();
    std::swap(s.triangles[5][1], s.triangles[5][2]);
    const SurfaceDiagnosis d = s.diagnose();
    EXPECT_EQ(d.inconsistent_edges, 3u);
    EXPECT_EQ(d.non_orientable_components, 0u);
    EXPECT_TRUE(d.closed() && d.manifold());
    EXPECT_EQ(d.genus, 0);  // orientable, so the genus is defined
    EXPECT_FALSE(d.inside_out());
    EXPECT_FALSE(d.meshable());
    const auto findings = d.findings();
    EXPECT_TRUE(
        contains(findings, "inconsistently oriented: on 3 edges both triangles run the same way (e.g. the edge between vertices 0 and 4)"))
        << joined(findings);
    EXPECT_TRUE(contains(findings, "reorienting triangles would make it consistent")) << joined(findings);
}

// A strip of n quads whose ends are glued with a half twist.
Soup moebius_strip(int n) {
    Soup s;
    for (int i = 0; i < n; ++i) {
        const double u = 2 * std::numbers::pi * i / n;
        for (double w : {-0.3, 0.3})
            s.points.push_back({(1 + w * std::cos(u / 2)) * std::cos(u), (1 + w * std::cos(u / 2)) * std::sin(u), w * std::sin(u / 2)});
    }
    for (int i = 0; i < n; ++i) {
        const std::int32_t a = 2 * i, b = 2 * i + 1;
        // The last quad meets the first with its sides swapped.
        const std::int32_t c = i + 1 < n ? 2 * (i + 1) : 1, e = i + 1 < n ? 2 * (i + 1) + 1 : 0;
        s.triangles.push_back({a, c, e});
        s.triangles.push_back({a, e, b});
    }
    return s;
}

TEST(SurfaceDiagnosis, MoebiusStripIsNotOrientable) {
    const int n = 8;
    const Soup s = moebius_strip(n);
    const SurfaceDiagnosis d = s.diagnose();
    EXPECT_EQ(d.components, 1u);
    EXPECT_EQ(d.non_orientable_components, 1u);
    EXPECT_GE(d.inconsistent_edges, 1u);
    EXPECT_EQ(d.boundary_edges, 2u * n);
    EXPECT_EQ(d.holes, 1u);  // a Moebius strip has one boundary curve
    EXPECT_TRUE(d.manifold());
    EXPECT_TRUE(contains(d.findings(), "one-sided")) << joined(d.findings());
}

TEST(OrientConsistently, ReversesTheTrianglesThatDisagreeWithTheirPart) {
    Soup s = cube();
    std::swap(s.triangles[5][1], s.triangles[5][2]);
    std::swap(s.triangles[8][1], s.triangles[8][2]);
    EXPECT_EQ(orient_consistently(s.points, s.triangles), 2u);
    EXPECT_EQ(s.triangles, cube().triangles);
    const SurfaceDiagnosis d = s.diagnose();
    EXPECT_EQ(d.inconsistent_edges, 0u);
    EXPECT_NEAR(d.signed_volume, 1.0, 1e-14);
    EXPECT_EQ(orient_consistently(s.points, s.triangles), 0u);  // consistent already
}

TEST(OrientConsistently, TheMajorityWinsPerComponentAndFacingIsLeftAlone) {
    // Two cubes: one with 8 of its 12 triangles reversed (it comes out inside out, as most of it
    // was), one consistent but inside out (a cavity's shell, say: left so).
    Soup a = cube();
    for (std::size_t t = 0; t < 8; ++t) std::swap(a.triangles[t][1], a.triangles[t][2]);
    Soup b = cube({3, 0, 0});
    flip_orientation(b.triangles);
    Soup both = a;
    both.add(b);
    EXPECT_EQ(orient_consistently(both.points, both.triangles), 4u);
    Soup expected = cube();
    flip_orientation(expected.triangles);
    expected.add(b);
    EXPECT_EQ(both.triangles, expected.triangles);
}

TEST(OrientConsistently, WeldsCoincidentVerticesAndLeavesAMoebiusStrip) {
    // An unwelded cube (each triangle its own corners) with one triangle reversed.
    const Soup c = cube();
    Soup s;
    for (const auto& t : c.triangles) {
        const auto base = static_cast<std::int32_t>(s.points.size());
        for (std::int32_t v : t) s.points.push_back(c.points[static_cast<std::size_t>(v)]);
        s.triangles.push_back({base, base + 1, base + 2});
    }
    std::swap(s.triangles[3][1], s.triangles[3][2]);
    EXPECT_EQ(orient_consistently(s.points, s.triangles), 1u);
    EXPECT_EQ(s.diagnose().inconsistent_edges, 0u);

    Soup m = moebius_strip(8);
    const auto before = m.triangles;
    EXPECT_EQ(orient_consistently(m.points, m.triangles), 0u);
    EXPECT_EQ(m.triangles, before);
}

TEST(SurfaceDiagnosis, InsideOutCubeHasNegativeVolume) {
    Soup s = cube();
    flip_orientation(s.triangles);
    const SurfaceDiagnosis d = s.diagnose();
    EXPECT_NEAR(d.signed_volume, -1.0, 1e-14);
    EXPECT_TRUE(d.inside_out());
    EXPECT_TRUE(d.meshable());  // the pipeline flips it
    EXPECT_EQ(d.inconsistent_edges, 0u);
    EXPECT_TRUE(contains(d.findings(), "inside out (signed volume -1): the pipeline flips it")) << joined(d.findings());
    flip_orientation(s.triangles);
    EXPECT_EQ(s.triangles, cube().triangles);
}

TEST(SurfaceDiagnosis, InterpenetratingCubesSelfIntersect) {
    Soup s = cube();
    s.add(cube({0.5, 0.25, 0.125}, 1));
    const SurfaceDiagnosis d = s.diagnose();
    EXPECT_TRUE(d.closed() && d.manifold());
    EXPECT_EQ(d.components, 2u);
    EXPECT_GT(d.self_intersecting_pairs, 0u);
    EXPECT_FALSE(d.self_intersections_capped);
    ASSERT_EQ(d.intersecting_pairs.size(), d.self_intersecting_pairs);
    // Every pair takes one triangle of each cube (each cube alone is sound).
    for (auto [a, b] : d.intersecting_pairs) {
        EXPECT_LT(a, 12);
        EXPECT_GE(b, 12);
    }
    EXPECT_TRUE(std::is_sorted(d.intersecting_pairs.begin(), d.intersecting_pairs.end()));
    EXPECT_FALSE(d.meshable());
    EXPECT_TRUE(contains(d.findings(), "self-intersecting: ")) << joined(d.findings());

    // Sequential and parallel searches find the same pairs.
    SurfaceDiagnosisOptions sequential, parallel;
    sequential.parallel_from_threads = std::numeric_limits<int>::max();
    parallel.parallel_from_threads = 0;
    Soup many = torus(48, 24);
    Soup ball = icosphere(3);
    for (Vec3& p : ball.points) p = 1.2 * p + Vec3(2, 0, 0);  // through the tube
    many.add(ball);
    const SurfaceDiagnosis in_sequence = many.diagnose(sequential), in_parallel = many.diagnose(parallel);
    EXPECT_GT(in_sequence.self_intersecting_pairs, 100u);
    EXPECT_EQ(in_sequence.self_intersecting_pairs, in_parallel.self_intersecting_pairs);
    EXPECT_EQ(in_sequence.intersecting_pairs, in_parallel.intersecting_pairs);

    SurfaceDiagnosisOptions capped;
    capped.max_self_intersecting_pairs = 2;
    const SurfaceDiagnosis c = s.diagnose(capped);
    EXPECT_TRUE(c.self_intersections_capped);
    EXPECT_EQ(c.self_intersecting_pairs, 2u);
    EXPECT_TRUE(contains(c.findings(), "at least 2 pairs")) << joined(c.findings());

    SurfaceDiagnosisOptions off;
    off.self_intersections = false;
    const SurfaceDiagnosis o = s.diagnose(off);
    EXPECT_FALSE(o.self_intersections_tested);
    EXPECT_EQ(o.self_intersecting_pairs, 0u);
    EXPECT_TRUE(contains(o.findings(), "self-intersections not tested"));
}

TEST(SurfaceDiagnosis, CubesTouchingAtAFace) {
    // Two cubes sharing the plane x = 1 but no vertices: coplanar triangles overlap there.
    Soup s = cube();
    s.add(cube({1, 0.5, 0}, 1));
    EXPECT_GT(s.diagnose().self_intersecting_pairs, 0u);
    // Glued face to face at the same four points (welded): the face is there twice, reversed.
    Soup glued = cube();
    glued.add(cube({1, 0, 0}, 1));
    const SurfaceDiagnosis g = glued.diagnose();
    EXPECT_EQ(g.coincident_vertices, 4u);
    EXPECT_EQ(g.duplicate_triangles, 2u);
    EXPECT_EQ(g.non_manifold_edges, 5u);  // the square's four sides and its diagonal
    EXPECT_EQ(g.self_intersecting_pairs, 0u);
    EXPECT_EQ(g.components, 1u);
    // Apart by a hair: nothing.
    Soup apart = cube();
    apart.add(cube({1 + 1e-12, 0, 0}, 1));
    EXPECT_EQ(apart.diagnose().self_intersecting_pairs, 0u);
}

TEST(SurfaceDiagnosis, SharedEdgeAndSharedVertexIntersectOnlyBeyondWhatTheyShare) {
    // Two triangles on edge 0-1.
    const std::vector<Vec3> points{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0.5, 0.5, 0}, {0, -1, 0}, {0.5, 0.5, 1}};
    auto pairs = [&](Triangles t) { return diagnose_surface(points, t).self_intersecting_pairs; };
    EXPECT_EQ(pairs({{0, 1, 2}, {1, 0, 4}}), 0u);  // coplanar, opposite sides: a flat pair
    EXPECT_EQ(pairs({{0, 1, 2}, {1, 0, 5}}), 0u);  // a fold
    EXPECT_EQ(pairs({{0, 1, 2}, {0, 1, 3}}), 1u);  // coplanar on the same side: overlap
    // Sharing vertex 0: one standing up through the other, and one lying beside it.
    const std::vector<Vec3> fan{{0, 0, 0}, {2, 0, 0}, {0, 2, 0}, {0.5, 0.5, -1}, {0.5, 0.5, 1}, {-1, 0, 0}, {-1, -1, 0}};
    EXPECT_EQ(diagnose_surface(fan, Triangles{{0, 1, 2}, {0, 3, 4}}).self_intersecting_pairs, 1u);
    EXPECT_EQ(diagnose_surface(fan, Triangles{{0, 1, 2}, {0, 5, 6}}).self_intersecting_pairs, 0u);
}

TEST(SurfaceDiagnosis, BowtieOfTwoTetrahedraIsANonManifoldVertex) {
    // Two tetrahedra meeting at vertex 0 only.
    Soup s;
    s.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {-1, 0, 0}, {0, -1, 0}, {0, 0, -1}};
    // Tetrahedron (0, 1, 2, 3) facing out, and its point reflection through the origin.
    // (A point reflection reverses orientation, so the images are listed reversed.)
    s.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}, {0, 4, 5}, {0, 6, 4}, {0, 5, 6}, {4, 6, 5}};
    const SurfaceDiagnosis d = s.diagnose();
    EXPECT_EQ(d.non_manifold_vertices, 1u);
    EXPECT_EQ(d.examples.non_manifold_vertex, 0);
    EXPECT_EQ(d.non_manifold_edges, 0u);
    EXPECT_EQ(d.components, 2u);  // edge-connected
    EXPECT_TRUE(d.closed());
    EXPECT_FALSE(d.manifold());
    EXPECT_FALSE(d.genus.has_value());
    EXPECT_EQ(d.self_intersecting_pairs, 0u);
    EXPECT_NEAR(d.signed_volume, 2.0 / 6, 1e-15);
    EXPECT_TRUE(contains(d.findings(), "non-manifold: 1 vertex joins fans of triangles that share no edge (e.g. vertex 0)"))
        << joined(d.findings());
}

TEST(SurfaceDiagnosis, ThreeTrianglesOnOneEdgeAreANonManifoldEdge) {
    Soup s;
    s.points = {{0, 0, 0}, {0, 0, 1}, {1, 0, 0}, {-1, 1, 0}, {-1, -1, 0}};
    s.triangles = {{0, 1, 2}, {0, 1, 3}, {1, 0, 4}};
    const SurfaceDiagnosis d = s.diagnose();
    EXPECT_EQ(d.non_manifold_edges, 1u);
    EXPECT_EQ(d.examples.non_manifold_edge, (std::array<std::int32_t, 2>{0, 1}));
    EXPECT_EQ(d.examples.non_manifold_edge_triangles, 3u);
    EXPECT_EQ(d.non_manifold_vertices, 0u);  // counted through the edge
    EXPECT_EQ(d.boundary_edges, 6u);
    EXPECT_EQ(d.holes, 1u);  // all six boundary edges meet at 0 and 1
    EXPECT_EQ(d.components, 1u);
    EXPECT_FALSE(d.manifold());
    EXPECT_EQ(d.self_intersecting_pairs, 0u);
    EXPECT_TRUE(contains(d.findings(),
                         "non-manifold: 1 edge has more than two triangles (e.g. the edge between vertices 0 and 1, with 3 "
                         "triangles)"))
        << joined(d.findings());
}

TEST(SurfaceDiagnosis, DegenerateTriangles) {
    Soup s = cube();
    s.triangles.push_back({0, 0, 1});  // repeated vertex: no edges, no part in the topology
    const SurfaceDiagnosis d = s.diagnose();
    EXPECT_EQ(d.degenerate_triangles, 1u);
    EXPECT_EQ(d.examples.degenerate_triangle, 12);
    EXPECT_TRUE(d.closed() && d.manifold());
    EXPECT_EQ(d.genus, 0);
    EXPECT_EQ(d.components, 1u);
    EXPECT_TRUE(d.meshable());
    EXPECT_TRUE(contains(d.findings(), "1 degenerate triangle with zero area (e.g. triangle 12)")) << joined(d.findings());

    // Three distinct collinear points: zero area too, but it has edges.
    Soup needle;
    needle.points = {{0, 0, 0}, {1, 1, 1}, {3, 3, 3}};
    needle.triangles = {{0, 1, 2}};
    const SurfaceDiagnosis n = needle.diagnose();
    EXPECT_EQ(n.degenerate_triangles, 1u);
    EXPECT_EQ(n.boundary_edges, 3u);
    EXPECT_EQ(n.area, 0.0);
    EXPECT_EQ(n.self_intersecting_pairs, 0u);
}

TEST(SurfaceDiagnosis, DuplicateTriangles) {
    Soup s = cube();
    s.triangles.push_back(s.triangles[3]);
    s.triangles.push_back({s.triangles[7][0], s.triangles[7][2], s.triangles[7][1]});  // reversed
    const SurfaceDiagnosis d = s.diagnose();
    EXPECT_EQ(d.duplicate_triangles, 2u);
    EXPECT_EQ(d.examples.duplicate_triangle, 12);
    EXPECT_EQ(d.non_manifold_edges, 6u);       // the edges of both duplicated triangles have three
    EXPECT_EQ(d.self_intersecting_pairs, 0u);  // duplicates are counted once, as duplicates
    EXPECT_FALSE(d.meshable());
    EXPECT_TRUE(contains(d.findings(), "2 duplicate triangles with the same three vertices as an earlier one (e.g. triangle 12)"))
        << joined(d.findings());
}

TEST(SurfaceDiagnosis, CoincidentVerticesAreWeldedUnlessAskedNotTo) {
    // The cube as an unwelded STL would give it: three points per triangle.
    const Soup welded = cube();
    Soup s;
    for (auto t : welded.triangles) {
        const auto base = static_cast<std::int32_t>(s.points.size());
        for (std::int32_t v : t) s.points.push_back(welded.points[static_cast<std::size_t>(v)]);
        s.triangles.push_back({base, base + 1, base + 2});
    }
    s.points.push_back({5, 5, 5});  // used by no triangle
    const SurfaceDiagnosis d = s.diagnose();
    EXPECT_EQ(d.vertices, 37u);
    EXPECT_EQ(d.coincident_vertices, 36u - 8u);
    EXPECT_EQ(d.unused_vertices, 1u);
    EXPECT_TRUE(d.closed() && d.manifold());
    EXPECT_EQ(d.genus, 0);
    EXPECT_EQ(d.self_intersecting_pairs, 0u);
    EXPECT_EQ(d.box_max, Vec3(1, 1, 1));  // the unused point is not in the box
    EXPECT_TRUE(d.meshable());
    EXPECT_TRUE(contains(d.findings(), "28 vertices lie exactly on another; the diagnosis treats each such group as one vertex"))
        << joined(d.findings());
    EXPECT_TRUE(contains(d.findings(), "1 vertex is used by no triangle"));

    SurfaceDiagnosisOptions by_index;
    by_index.weld_coincident_vertices = false;
    const SurfaceDiagnosis raw = s.diagnose(by_index);
    EXPECT_EQ(raw.components, 12u);
    EXPECT_EQ(raw.boundary_edges, 36u);
    // Neighbours touch along edges they do not share by index.
    EXPECT_GT(raw.self_intersecting_pairs, 0u);
    EXPECT_TRUE(contains(raw.findings(), "(not welded)"));
}

TEST(SurfaceDiagnosis, NoTrianglesAndBadInput) {
    const SurfaceDiagnosis empty = diagnose_surface(std::vector<Vec3>{{0, 0, 0}}, Triangles{});
    EXPECT_FALSE(empty.closed());
    EXPECT_EQ(empty.components, 0u);
    EXPECT_EQ(empty.findings(), std::vector<std::string>{"1 vertex and no triangles: nothing to mesh"});

    const std::vector<Vec3> points{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    EXPECT_THROW(diagnose_surface(points, Triangles{{0, 1, 3}}), std::invalid_argument);
    EXPECT_THROW(diagnose_surface(points, Triangles{{0, -1, 2}}), std::invalid_argument);
    const std::vector<Vec3> nan{{0, 0, 0}, {1, 0, 0}, {0, std::nan(""), 0}};
    EXPECT_THROW(diagnose_surface(nan, Triangles{{0, 1, 2}}), std::invalid_argument);
}

// --- files ---

class SurfaceDiagnosisFiles : public ::testing::Test {
   protected:
    void SetUp() override {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        dir_ = std::filesystem::temp_directory_path() /
               ("hexsheet_surface_diagnosis_" + std::string(info->name()) + "_" + std::to_string(std::random_device{}()));
        std::filesystem::create_directories(dir_);
    }
    void TearDown() override {
        std::error_code ignored;
        std::filesystem::remove_all(dir_, ignored);
    }
    std::string write(const std::string& name, const std::string& bytes) const {
        const std::string path = (dir_ / name).string();
        std::ofstream(path, std::ios::binary) << bytes;
        return path;
    }
    // Every proper prefix of a valid file is refused or, where the format cannot tell it was
    // cut (text after its last face), counts the same; none crashes. OBJ has no counts and no
    // end marker, so a cut OBJ file can only be expected to declare no more than the whole.
    void expect_truncations_safe(const std::string& name, const std::string& bytes, bool knows_its_end = true) const {
        const auto full = declared_faces(write(name, bytes));
        ASSERT_TRUE(full.has_value()) << name;
        // Every cut in the first 160 bytes (the headers), then every third (writing files is the cost).
        for (std::size_t n = 0; n < bytes.size(); n += n < 160 ? 1 : 3) {
            const auto cut = declared_faces(write("cut_" + name, bytes.substr(0, n)));
            if (cut && knows_its_end) {
                EXPECT_EQ(cut->faces, full->faces) << name << " cut at " << n;
                EXPECT_EQ(cut->triangles, full->triangles) << name << " cut at " << n;
            } else if (cut) {
                EXPECT_LE(cut->faces, full->faces) << name << " cut at " << n;
                EXPECT_LE(cut->triangles, full->triangles) << name << " cut at " << n;
            }
        }
    }
    std::filesystem::path dir_;
};

const std::string cube_off =
    "OFF\n"
    "# a cube of quads\n"
    "8 6 12\n"
    "0 0 0\n1 0 0\n0 1 0\n1 1 0\n0 0 1\n1 0 1\n0 1 1\n1 1 1\n"
    "4 0 2 3 1\n4 4 5 7 6\n4 0 1 5 4\n4 2 6 7 3\n4 0 4 6 2\n4 1 3 7 5\n";

std::string binary_stl(std::uint32_t count, const std::string& header_text = "binary stl") {
    std::string bytes(80, ' ');
    bytes.replace(0, header_text.size(), header_text);
    for (int i = 0; i < 4; ++i) bytes.push_back(static_cast<char>((count >> (8 * i)) & 0xff));
    bytes.append(50 * std::size_t{count}, '\0');
    return bytes;
}

template <class T>
void append_raw(std::string& bytes, T value, bool big_endian = false) {
    char raw[sizeof(T)];
    std::memcpy(raw, &value, sizeof(T));
    if (big_endian) std::reverse(raw, raw + sizeof(T));
    bytes.append(raw, sizeof(T));
}

// The cube's 12 triangles as binary PLY: float vertices, uchar count + int indices, then an
// edge element after the faces.
std::string binary_ply(bool big_endian) {
    const Soup s = cube();
    std::string bytes = std::string("ply\nformat ") + (big_endian ? "binary_big_endian" : "binary_little_endian") +
                        " 1.0\ncomment made by hand\nelement vertex 8\nproperty float x\nproperty float y\nproperty float z\n"
                        "element face 12\nproperty uchar red\nproperty list uchar int vertex_indices\nelement edge 1\n"
                        "property int vertex1\nproperty int vertex2\nend_header\n";
    for (const Vec3& p : s.points)
        for (int i = 0; i < 3; ++i) append_raw(bytes, static_cast<float>(p[i]), big_endian);
    for (auto t : s.triangles) {
        append_raw(bytes, std::uint8_t{200}, big_endian);
        append_raw(bytes, std::uint8_t{3}, big_endian);
        for (std::int32_t v : t) append_raw(bytes, v, big_endian);
    }
    append_raw(bytes, std::int32_t{0}, big_endian);
    append_raw(bytes, std::int32_t{1}, big_endian);
    return bytes;
}

TEST_F(SurfaceDiagnosisFiles, Off) {
    const auto d = declared_faces(write("cube.off", cube_off));
    ASSERT_TRUE(d.has_value());
    EXPECT_EQ(d->faces, 6u);
    EXPECT_EQ(d->triangles, 12u);
    EXPECT_EQ(declared_face_count(write("cube.OFF", cube_off)), 6u);
    // Counts on the keyword's line, CRLF, a colour after each face, a triangle and a pentagon.
    const std::string variant =
        "COFF 5 2 0\r\n0 0 0 1 1 1\r\n1 0 0 1 1 1\r\n1 1 0 1 1 1\r\n0 1 0 1 1 1\r\n0 2 0 1 1 1\r\n"
        "3 0 1 2 255 0 0\r\n5 0 1 2 3 4 0 255 0\r\n";
    const auto v = declared_faces(write("variant.off", variant));
    ASSERT_TRUE(v.has_value());
    EXPECT_EQ(v->faces, 2u);
    EXPECT_EQ(v->triangles, 1u + 3u);
    expect_truncations_safe("cube.off", cube_off);
    EXPECT_EQ(declared_face_count(write("binary.off", "OFF BINARY\n" + std::string(12, '\0'))), std::nullopt);
    // Declares far more than it holds: refused once the file ends, without trying to make room.
    EXPECT_EQ(declared_face_count(write("huge.off", "OFF\n1 18446744073709551615 0\n0 0 0\n3 0 0 0\n")), std::nullopt);
    EXPECT_EQ(declared_face_count(write("huge2.off", "OFF\n18446744073709551615 1 0\n0 0 0\n")), std::nullopt);
    EXPECT_EQ(declared_face_count(write("neg.off", "OFF\n-3 1 0\n")), std::nullopt);
    EXPECT_EQ(declared_face_count(write("short_face.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n4 0 1 2\n")), std::nullopt);
}

TEST_F(SurfaceDiagnosisFiles, Ply) {
    const std::string ascii =
        "ply\nformat ascii 1.0\nelement vertex 8\nproperty double x\nproperty double y\nproperty double z\n"
        "element face 6\nproperty list uchar int vertex_index\nend_header\n"
        "0 0 0\n1 0 0\n0 1 0\n1 1 0\n0 0 1\n1 0 1\n0 1 1\n1 1 1\n"
        "4 0 2 3 1\n4 4 5 7 6\n4 0 1 5 4\n4 2 6 7 3\n4 0 4 6 2\n4 1 3 7 5\n";
    const auto a = declared_faces(write("cube.ply", ascii));
    ASSERT_TRUE(a.has_value());
    EXPECT_EQ(a->faces, 6u);
    EXPECT_EQ(a->triangles, 12u);
    expect_truncations_safe("cube.ply", ascii);
    for (bool big : {false, true}) {
        const std::string binary = binary_ply(big);
        const auto b = declared_faces(write("binary.ply", binary));
        ASSERT_TRUE(b.has_value()) << (big ? "big" : "little") << " endian";
        EXPECT_EQ(b->faces, 12u);
        EXPECT_EQ(b->triangles, 12u);
        expect_truncations_safe(big ? "big.ply" : "little.ply", binary);
    }
    // A point cloud declares no faces.
    EXPECT_EQ(declared_face_count(write("points.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nend_header\n0\n")), 0u);
    // Huge counts, a list length that runs past the end, an element without properties.
    const std::string header =
        "ply\nformat binary_little_endian 1.0\nelement vertex 18446744073709551615\nproperty float x\n"
        "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
    EXPECT_EQ(declared_face_count(write("huge_vertices.ply", header + std::string(64, '\0'))), std::nullopt);
    const std::string faces_only =
        "ply\nformat binary_little_endian 1.0\nelement face 1000000000000000\n"
        "property list uint int vertex_indices\nend_header\n";
    EXPECT_EQ(declared_face_count(write("huge_faces.ply", faces_only + "\xff\xff\xff\x7f" + std::string(12, '\0'))), std::nullopt);
    const std::string empty_element =
        "ply\nformat ascii 1.0\nelement nothing 18446744073709551615\nelement face 1\n"
        "property list uchar int vertex_indices\nend_header\n3 0 1 2\n";
    EXPECT_EQ(declared_face_count(write("empty_element.ply", empty_element)), 1u);
    EXPECT_EQ(declared_face_count(write("no_format.ply", "ply\nelement face 1\nend_header\n")), std::nullopt);
    EXPECT_EQ(declared_face_count(write("no_end.ply", "ply\nformat ascii 1.0\nelement face 1\n")), std::nullopt);
    EXPECT_EQ(declared_face_count(write("endless_header.ply", "ply\n" + std::string(200000, '\n'))), std::nullopt);
}

TEST_F(SurfaceDiagnosisFiles, Stl) {
    EXPECT_EQ(declared_face_count(write("binary.stl", binary_stl(12))), 12u);
    // A binary file whose header begins with "solid": the size says binary.
    EXPECT_EQ(declared_face_count(write("solid_binary.stl", binary_stl(3, "solid but binary"))), 3u);
    EXPECT_EQ(declared_face_count(write("zero.stl", binary_stl(0))), 0u);
    std::string wrong = binary_stl(12);
    wrong.pop_back();
    EXPECT_EQ(declared_face_count(write("short.stl", wrong)), std::nullopt);
    EXPECT_EQ(declared_face_count(write("claims.stl", binary_stl(0).substr(0, 80) + "\xff\xff\xff\xff")), std::nullopt);

    const std::string facet =
        "  facet normal 0 0 1\n    outer loop\n      vertex 0 0 0\n      vertex 1 0 0\n      vertex 0 1 0\n"
        "    endloop\n  endfacet\n";
    const std::string ascii = "solid two\n" + facet + facet + "endsolid two\n";
    const auto d = declared_faces(write("ascii.STL", ascii));
    ASSERT_TRUE(d.has_value());
    EXPECT_EQ(d->faces, 2u);
    EXPECT_EQ(d->triangles, 2u);
    EXPECT_EQ(declared_face_count(write("two_solids.stl", ascii + "solid b\n" + facet + "endsolid b\n")), 3u);
    expect_truncations_safe("ascii.stl", ascii);
    EXPECT_EQ(declared_face_count(write("nested.stl", "solid a\nfacet normal 0 0 1\nfacet normal 0 0 1\n")), std::nullopt);
}

TEST_F(SurfaceDiagnosisFiles, Obj) {
    const std::string obj =
        "# cube\nmtllib cube.mtl\no cube\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nv 0 0 1\nv 1 0 1\nv 0 1 1\nv 1 1 1\n"
        "vt 0 0\nvn 0 0 1\nusemtl red\ns off\n"
        "f 1/1/1 3/1/1 4/1/1 2/1/1\nf 5//1 6//1 8//1 7//1\nf 1 2 6 5\nf 3 7 8 4\nf 1 5 \\\n 7 3\n"
        "f -7 -5 -1 -3 # negative indices\n"
        "f 1 2\n";  // a face of two corners: declared, gives no triangle
    const auto d = declared_faces(write("cube.obj", obj));
    ASSERT_TRUE(d.has_value());
    EXPECT_EQ(d->faces, 7u);
    EXPECT_EQ(d->triangles, 12u);
    expect_truncations_safe("cube.obj", obj, false);
    EXPECT_EQ(declared_face_count(write("comments.obj", "# only a comment\n\n")), std::nullopt);  // no statement at all
    EXPECT_EQ(declared_face_count(write("unknown.obj", "v 0 0 0\nvertex 1 2 3\n")), std::nullopt);
    EXPECT_EQ(declared_face_count(write("bad_index.obj", "v 0 0 0\nf 1 x 3\n")), std::nullopt);
}

TEST_F(SurfaceDiagnosisFiles, GarbageIsRefusedWithoutCrashing) {
    EXPECT_EQ(declared_face_count((dir_ / "missing.off").string()), std::nullopt);
    EXPECT_EQ(declared_face_count(dir_.string()), std::nullopt);  // a directory
    EXPECT_EQ(declared_face_count(write("cube.xyz", cube_off)), std::nullopt);
    EXPECT_EQ(declared_face_count(write("noextension", cube_off)), std::nullopt);
    std::mt19937 random(7);
    for (const char* extension : {".off", ".ply", ".stl", ".obj"}) {
        EXPECT_EQ(declared_face_count(write(std::string("empty") + extension, "")), std::nullopt) << extension;
        for (int trial = 0; trial < 50; ++trial) {
            std::string bytes(16 + random() % 3000, '\0');
            for (char& c : bytes) c = static_cast<char>(random() & 0xff);
            if (trial % 2) bytes[0] = '\0';  // surely not text
            // Random bytes could, in principle, be a valid binary STL; with these sizes they are not.
            EXPECT_EQ(declared_face_count(write(std::string("garbage") + extension, bytes)), std::nullopt) << extension << " " << trial;
        }
    }
    // One long line without a newline is refused at 1 MiB rather than read whole.
    EXPECT_EQ(declared_face_count(write("long.obj", "v" + std::string(3 << 20, ' '))), std::nullopt);
}

// What the pipeline sees. An ASCII OFF is read by TriangleSurface::read itself, with the file's
// connectivity. OpenMesh (the other formats) keeps a face it cannot add by giving it copies of its
// vertices; welding brings the real topology back, so the diagnosis is the same.
TEST_F(SurfaceDiagnosisFiles, DiagnosisOfWhatTheReadersRead) {
    // The cube of triangles with triangle 5 reversed, and a third triangle on edge 0-2.
    Soup s = cube();
    std::swap(s.triangles[5][1], s.triangles[5][2]);
    s.points.push_back({0.5, 0.5, -1});
    s.triangles.push_back({0, 2, 8});
    std::string off = "OFF\n" + std::to_string(s.points.size()) + " " + std::to_string(s.triangles.size()) + " 0\n";
    std::string obj;
    for (const Vec3& p : s.points) {
        const std::string xyz = std::to_string(p.x) + " " + std::to_string(p.y) + " " + std::to_string(p.z) + "\n";
        off += xyz;
        obj += "v " + xyz;
    }
    for (auto t : s.triangles) {
        off += "3 " + std::to_string(t[0]) + " " + std::to_string(t[1]) + " " + std::to_string(t[2]) + "\n";
        obj += "f " + std::to_string(t[0] + 1) + " " + std::to_string(t[1] + 1) + " " + std::to_string(t[2] + 1) + "\n";
    }
    const SurfaceDiagnosis expected = s.diagnose();
    for (const std::string& path : {write("broken.off", off), write("broken.obj", obj)}) {
        const bool openmesh = path.ends_with(".obj");
        auto surface = TriangleSurface::read(path);
        ASSERT_TRUE(surface) << surface.error().message;
        EXPECT_EQ(declared_face_count(path), s.triangles.size()) << path;
        EXPECT_EQ(surface->triangles().size(), s.triangles.size()) << path;  // OpenMesh 9 dropped nothing...
        if (openmesh)
            EXPECT_GT(surface->points().size(), s.points.size()) << path;  // ...it detached faces instead
        else
            EXPECT_EQ(surface->points().size(), s.points.size()) << path;
        const SurfaceDiagnosis d = diagnose_surface(surface->points(), surface->triangles());
        EXPECT_EQ(d.inconsistent_edges, expected.inconsistent_edges) << path;
        EXPECT_EQ(d.non_manifold_edges, expected.non_manifold_edges) << path;
        EXPECT_EQ(d.non_manifold_edges, 1u) << path;
        EXPECT_EQ(d.boundary_edges, expected.boundary_edges) << path;
        EXPECT_EQ(d.components, 1u) << path;
        EXPECT_EQ(d.self_intersecting_pairs, expected.self_intersecting_pairs) << path;
        EXPECT_EQ(d.coincident_vertices > 0u, openmesh) << path;
    }
}

// --- the CGAL sample models ---

TEST(SurfaceDiagnosisModels, CgalSampleMeshesAreSound) {
    const std::filesystem::path tarball = "/usr/share/doc/libcgal-dev/data.tar.gz";
    if (!std::filesystem::exists(tarball)) GTEST_SKIP() << tarball << " is absent (install libcgal-dev's data to run this test)";
    const auto dir = std::filesystem::temp_directory_path() / ("hexsheet_cgal_meshes_" + std::to_string(std::random_device{}()));
    std::filesystem::create_directories(dir);
    const std::vector<std::pair<std::string, int>> models{
        {"bunny00.off", 0}, {"femur.off", 2}, {"knot.off", 1}, {"elephant.off", 3}, {"fandisk.off", 0}};
    std::string members;
    for (const auto& [name, genus] : models) members += " data/meshes/" + name;
    const std::string command = "tar -xzf " + tarball.string() + " -C " + dir.string() + members;
    if (std::system(command.c_str()) != 0) {
        std::filesystem::remove_all(dir);
        GTEST_SKIP() << "could not extract the models: " << command;
    }
    for (const auto& [name, genus] : models) {
        SCOPED_TRACE(name);
        const std::string path = (dir / "data" / "meshes" / name).string();
        auto surface = TriangleSurface::read(path);
        ASSERT_TRUE(surface) << surface.error().message;
        const auto declared = declared_faces(path);
        ASSERT_TRUE(declared.has_value());
        EXPECT_EQ(declared->triangles, surface->triangles().size());
        const auto start = std::chrono::steady_clock::now();
        const SurfaceDiagnosis d = diagnose_surface(surface->points(), surface->triangles());
        const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        EXPECT_TRUE(d.closed());
        EXPECT_TRUE(d.manifold());
        EXPECT_EQ(d.inconsistent_edges, 0u);
        EXPECT_EQ(d.components, 1u);
        EXPECT_EQ(d.genus, genus);
        EXPECT_EQ(d.self_intersecting_pairs, 0u);
        EXPECT_GT(d.signed_volume, 0);
        EXPECT_TRUE(d.meshable()) << joined(d.findings());
        EXPECT_LT(seconds, 5.0) << d.triangles << " triangles";
    }
    std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace hexsheet
