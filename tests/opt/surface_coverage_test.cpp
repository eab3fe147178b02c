// The coverage ties (VertexConstraints::cover_surface, libopt/src/surface_coverage.h): samples of
// the surface tied to the closest point of the mesh's surface quads, pulling once that point leaves
// the sample's tangent plane by more than the tolerance, or (where the mesh receded from the
// sample) the sample itself by more than the reach; and the tether's free radius. What they do
// to the pipeline is measured in docs/benchmarks.md.
#include "surface_coverage.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "hex_objective.h"
#include "hexsheet/hex/grid.h"
#include "hexsheet/opt/vertex_constraints.h"

namespace hexsheet {
namespace {

// The plate z = top over [0, 2]^2, two triangles wound counter-clockwise seen from above (normal
// +z), or clockwise (normal -z).
TriangleSurface plate(double top, bool upward = true) {
    std::vector<Vec3> p{{0, 0, top}, {2, 0, top}, {2, 2, top}, {0, 2, top}};
    std::vector<std::array<std::int32_t, 3>> t = upward ? std::vector<std::array<std::int32_t, 3>>{{0, 1, 2}, {0, 2, 3}}
                                                        : std::vector<std::array<std::int32_t, 3>>{{0, 2, 1}, {0, 3, 2}};
    auto s = TriangleSurface::from_triangles(std::move(p), std::move(t));
    EXPECT_TRUE(static_cast<bool>(s));
    return std::move(*s);
}

// The outward top quads of a grid (z = its top), and the grid's vertices on that face.
std::vector<std::array<Vertex, 4>> top_quads(const HexMesh& mesh, double top) {
    std::vector<std::array<Vertex, 4>> quads;
    for (Face f : mesh.faces()) {
        if (!mesh.is_boundary(f)) continue;
        const auto q = mesh.halfface_vertices(mesh.boundary_halfface(f));
        bool on_top = true;
        for (Vertex v : q) on_top = on_top && std::abs(mesh.position(v).z - top) < 1e-12;
        if (on_top) quads.push_back(q);
    }
    return quads;
}

double objective_at(const opt_detail::HexObjective& objective, const std::vector<double>& x) {
    return objective.evaluate(x.data(), nullptr, opt_detail::TermSettings{});
}

// The gradient at x against central differences of the objective, for the given variables.
void expect_gradient_matches(const opt_detail::HexObjective& objective, const std::vector<double>& x,
                             const std::vector<std::size_t>& variables) {
    std::vector<double> g(x.size());
    objective.evaluate(x.data(), g.data(), opt_detail::TermSettings{});
    for (std::size_t k : variables) {
        std::vector<double> plus = x, minus = x;
        plus[k] += 1e-6;
        minus[k] -= 1e-6;
        EXPECT_NEAR(g[k], (objective_at(objective, plus) - objective_at(objective, minus)) / 2e-6, 1e-6) << "variable " << k;
    }
}

// Constraints with every boundary vertex sliding on `surface`, covering the grid's top quads.
VertexConstraints covering_top(const HexMesh& mesh, const TriangleSurface& surface) {
    ConstraintOptions sliding;
    sliding.boundary = BoundaryMode::surface;
    sliding.surface = &surface;
    auto c = make_constraints(mesh, sliding);
    EXPECT_TRUE(static_cast<bool>(c));
    c->cover_surface(mesh, top_quads(mesh, 2.0), 3.0, 0.2);
    return std::move(*c);
}

TEST(Tether, FreeRadiusLetsAVertexMoveThatFarForNothing) {
    const HexMesh mesh = make_grid(2, 2, 2, {0, 0, 0}, {2, 2, 2});
    std::vector<Vertex> movable(mesh.vertices().begin(), mesh.vertices().end());
    opt_detail::HexObjective objective(mesh, std::vector<Cell>(mesh.cells().begin(), mesh.cells().end()), movable, {}, 1);
    const std::vector<double> x = objective.variables();
    std::vector<Vec3> anchors(movable.size(), Vec3{std::nan(""), 0, 0});
    anchors[0] = mesh.position(movable[0]) + Vec3{0.5, 0, 0};  // 0.5 away
    anchors[3] = mesh.position(movable[3]) + Vec3{0, 0.2, 0};  // within the radius
    objective.set_anchors(anchors, 2.0, 0.3);
    // Only the first spring pulls: 2 x (0.5 - 0.3)^2 over 72 terms.
    EXPECT_NEAR(objective_at(objective, x), 1.0 + 2.0 * 0.04 / 72.0, 1e-12);
    expect_gradient_matches(objective, x, {0, 1, 9, 10});
    auto c = make_constraints(mesh, ConstraintOptions{});
    ASSERT_TRUE(static_cast<bool>(c));
    EXPECT_THROW(c->tether_surface_vertices(mesh, 1.0, -0.1), std::invalid_argument);
    c->tether_surface_vertices(mesh, 1.0, 0.5);
    EXPECT_EQ(c->tether_free_radius(), 0.5);
}

// A roof: two faces of two triangles each meeting at the ridge x = 0, z = height, 4 long in y
// (height 1: a right angle, the normals bending by 90 degrees).
TriangleSurface roof(double height = 1.0) {
    std::vector<Vec3> p{{-1, 0, 0}, {0, 0, height}, {1, 0, 0}, {-1, 4, 0}, {0, 4, height}, {1, 4, 0}};
    std::vector<std::array<std::int32_t, 3>> t{{0, 1, 4}, {0, 4, 3}, {1, 2, 5}, {1, 5, 4}};
    auto s = TriangleSurface::from_triangles(std::move(p), std::move(t));
    EXPECT_TRUE(static_cast<bool>(s));
    return std::move(*s);
}

double total_area(const opt_detail::SurfaceSamples& s) {
    double area = 0.0;
    for (double a : s.areas) area += a;
    return area;
}

TEST(SurfaceSamples, WithoutASharpEdgeLongerThanTheSpacingTheyAreTheTriangleCentresAndVertices) {
    const TriangleSurface flat = plate(2.5);
    for (double spacing : {0.0, 0.1, 100.0}) {
        const auto s = opt_detail::surface_samples(flat, spacing);
        ASSERT_EQ(s.points.size(), 6u);
        EXPECT_NEAR(s.points[0].x, 4.0 / 3.0, 1e-12);  // the first triangle's centre, half its area
        EXPECT_NEAR(s.points[0].y, 2.0 / 3.0, 1e-12);
        EXPECT_NEAR(s.areas[0], 1.0, 1e-12);
        EXPECT_NEAR(s.areas[2], 2.0 / 6.0 * 2.0, 1e-12);  // vertex (0, 0, 2.5): a sixth of both triangles
        EXPECT_NEAR(s.areas[3], 2.0 / 6.0, 1e-12);        // vertex (2, 0, 2.5): one triangle
        EXPECT_NEAR(total_area(s), 4.0, 1e-12);
    }
    // The ridge, 4 long, unsampled: no spacing, a spacing longer than it, or a bend of 2 atan(0.3)
    // = 33 degrees, under the sharp edges' 35.
    EXPECT_EQ(opt_detail::surface_samples(roof(), 0.0).points.size(), 10u);
    EXPECT_EQ(opt_detail::surface_samples(roof(), 4.5).points.size(), 10u);
    EXPECT_EQ(opt_detail::surface_samples(roof(0.3), 0.25).points.size(), 10u);
    EXPECT_EQ(opt_detail::surface_samples(roof(0.33), 0.25).points.size(), 10u + 15u);  // 36.5 degrees
}

TEST(SurfaceSamples, ASharpEdgeIsSampledAtMostTheSpacingApartFacingOutAlongItsBisector) {
    const TriangleSurface surface = roof();
    const auto s = opt_detail::surface_samples(surface, 0.25);
    ASSERT_EQ(s.points.size(), s.normals.size());
    ASSERT_EQ(s.points.size(), s.areas.size());
    EXPECT_NEAR(total_area(s), surface.area(), 1e-12);  // the shares still add up
    const double triangle = surface.area() / 4.0;
    // The two triangles on the ridge keep half their area less a sixth; the other two half.
    EXPECT_NEAR(s.areas[0], triangle / 3.0, 1e-12);
    EXPECT_NEAR(s.areas[1], triangle / 2.0, 1e-12);
    EXPECT_NEAR(s.areas[2], triangle / 2.0, 1e-12);
    EXPECT_NEAR(s.areas[3], triangle / 3.0, 1e-12);
    std::vector<double> along;
    for (std::size_t i = 10; i < s.points.size(); ++i) {
        const Vec3& p = s.points[i];
        EXPECT_NEAR(p.x, 0.0, 1e-12);
        EXPECT_NEAR(p.z, 1.0, 1e-12);
        EXPECT_NEAR(s.normals[i].z, 1.0, 1e-12);  // the bisector of (-1, 0, 1) and (1, 0, 1)
        EXPECT_NEAR(s.areas[i], 2.0 * triangle / 6.0 / 15.0, 1e-12);
        along.push_back(p.y);
    }
    ASSERT_EQ(along.size(), 15u);  // 4 long in 16 parts of 0.25
    std::sort(along.begin(), along.end());
    double gap = std::max(along.front(), 4.0 - along.back());
    for (std::size_t i = 1; i < along.size(); ++i) gap = std::max(gap, along[i] - along[i - 1]);
    EXPECT_LE(gap, 0.25 + 1e-12);
}

TEST(SurfaceSamples, OnlyEdgesOfTwoTrianglesNotFoldedFlatAreSampled) {
    // A fin on the roof's ridge: three triangles on the ridge, none of its edges two-sided.
    std::vector<Vec3> p{{-1, 0, 0}, {0, 0, 1}, {1, 0, 0}, {-1, 4, 0}, {0, 4, 1}, {1, 4, 0}, {0, 2, 3}};
    std::vector<std::array<std::int32_t, 3>> t{{0, 1, 4}, {0, 4, 3}, {1, 2, 5}, {1, 5, 4}, {1, 4, 6}};
    auto fin = TriangleSurface::from_triangles(p, t);
    ASSERT_TRUE(static_cast<bool>(fin));
    const auto s = opt_detail::surface_samples(*fin, 0.25);
    EXPECT_EQ(s.points.size(), 5u + 7u);  // the centres and the vertices only
    EXPECT_NEAR(total_area(s), fin->area(), 1e-12);
    // A triangle and its reverse: every edge bends by 180 degrees, with no bisector to face along.
    // Nothing is sampled along them, the centres keep their halves, the vertices (their normals
    // cancelling) are left out.
    auto folded = TriangleSurface::from_triangles({{0, 0, 0}, {4, 0, 0}, {0, 4, 0}}, {{0, 1, 2}, {0, 2, 1}});
    ASSERT_TRUE(static_cast<bool>(folded));
    const auto f = opt_detail::surface_samples(*folded, 0.25);
    ASSERT_EQ(f.points.size(), 2u);
    EXPECT_NEAR(f.areas[0], 4.0, 1e-12);
    EXPECT_NEAR(f.areas[1], 4.0, 1e-12);
}

TEST(SurfaceCoverage, TiesPullOnlyBeyondTheToleranceFromTheTangentPlane) {
    // Unit cubes in [0, 2]^3 under the plate z = 2.5: every sample is 0.5 above the top quads.
    const HexMesh mesh = make_grid(2, 2, 2, {0, 0, 0}, {2, 2, 2});
    const TriangleSurface surface = plate(2.5);
    const VertexConstraints s = covering_top(mesh, surface);
    const auto ties = opt_detail::coverage_ties(mesh, s, 3.0, 1);
    // The plate's 4 vertices and 2 triangle centres.
    ASSERT_EQ(ties.size(), 6u);
    double area = 0.0;
    for (const auto& t : ties) {
        area += t.area;
        double sum = 0.0;
        for (double w : t.weights) sum += w;
        EXPECT_NEAR(sum, 1.0, 1e-12);
        EXPECT_NEAR(t.normal.z, 1.0, 1e-12);
    }
    EXPECT_NEAR(area, 4.0, 1e-12);  // the shares add up to the plate's area

    std::vector<Vertex> movable(mesh.vertices().begin(), mesh.vertices().end());
    opt_detail::HexObjective objective(mesh, std::vector<Cell>(mesh.cells().begin(), mesh.cells().end()), movable, {}, 1);
    const std::vector<double> x = objective.variables();
    objective.set_plane_ties(ties, 3.0, 0.2);
    EXPECT_EQ(objective.plane_tie_count(), 6u);
    // weight x area x (0.5 - 0.2)^2 over 72 terms (edge length 1: the plate's area in cells is 4).
    EXPECT_NEAR(objective_at(objective, x), 1.0 + 3.0 * 4.0 * 0.09 / 72.0, 1e-12);
    std::vector<std::size_t> all(x.size());
    for (std::size_t k = 0; k < all.size(); ++k) all[k] = k;
    expect_gradient_matches(objective, x, all);
    // Sliding along the plane costs nothing: the top moved sideways by 0.4, the ties unchanged.
    std::vector<double> slid = x;
    for (std::size_t i = 0; i < movable.size(); ++i)
        if (std::abs(mesh.position(movable[i]).z - 2.0) < 1e-12) slid[3 * i] += 0.4;
    const double before = objective_at(objective, x);
    objective.set_plane_ties({}, 3.0, 0.2);
    const double shapes_slid = objective_at(objective, slid), shapes = objective_at(objective, x);
    objective.set_plane_ties(ties, 3.0, 0.2);
    EXPECT_NEAR(objective_at(objective, slid) - shapes_slid, before - shapes, 1e-12);
    // Within the tolerance, nothing.
    objective.set_plane_ties(ties, 3.0, 0.6);
    EXPECT_NEAR(objective_at(objective, x), 1.0, 1e-12);
}

TEST(SurfaceCoverage, BeyondTheReachTiesPullPointToPoint) {
    // As above, the samples 0.5 above the top quads; the plane term off (tolerance 0.6), reach 1.
    const HexMesh mesh = make_grid(2, 2, 2, {0, 0, 0}, {2, 2, 2});
    const TriangleSurface surface = plate(2.5);
    const VertexConstraints s = covering_top(mesh, surface);
    const auto ties = opt_detail::coverage_ties(mesh, s, 3.0, 1);
    ASSERT_EQ(ties.size(), 6u);
    std::vector<Vertex> movable(mesh.vertices().begin(), mesh.vertices().end());
    opt_detail::HexObjective objective(mesh, std::vector<Cell>(mesh.cells().begin(), mesh.cells().end()), movable, {}, 1);
    const std::vector<double> x = objective.variables();
    objective.set_plane_ties(ties, 3.0, 0.6, 1.0);
    EXPECT_NEAR(objective_at(objective, x), 1.0, 1e-12);  // every tied point 0.5 from its sample
    // The top slid sideways by 1.2: each tied point is now sqrt(1.2^2 + 0.5^2) = 1.3 from its
    // sample, 0.3 beyond the reach: weight x area x 0.3^2 over 72 terms more than the shapes alone.
    std::vector<double> slid = x;
    for (std::size_t i = 0; i < movable.size(); ++i)
        if (std::abs(mesh.position(movable[i]).z - 2.0) < 1e-12) slid[3 * i] += 1.2;
    const double tied = objective_at(objective, slid);
    std::vector<std::size_t> all(x.size());
    for (std::size_t k = 0; k < all.size(); ++k) all[k] = k;
    expect_gradient_matches(objective, slid, all);
    objective.set_plane_ties(ties, 3.0, 0.6);  // no reach: sliding is free again
    EXPECT_NEAR(tied - objective_at(objective, slid), 3.0 * 4.0 * 0.09 / 72.0, 1e-12);
    objective.set_plane_ties(ties, 3.0, 0.2, 1.0);  // both terms pulling at once
    expect_gradient_matches(objective, slid, all);
    for (const auto& tie : ties) EXPECT_TRUE(tie.outside);
    // A sample inside the mesh (the plate at z = 1.5, under the top quads: a part the hexes closed
    // over) is tied, but never pulled point to point.
    const TriangleSurface under = plate(1.5);
    const auto inner = opt_detail::coverage_ties(mesh, covering_top(mesh, under), 3.0, 1);
    ASSERT_EQ(inner.size(), 6u);
    for (const auto& tie : inner) EXPECT_FALSE(tie.outside);
    objective.set_plane_ties(inner, 3.0, 0.6, 1.0);
    const double inner_tied = objective_at(objective, slid);
    objective.set_plane_ties(inner, 3.0, 0.6);
    EXPECT_NEAR(inner_tied, objective_at(objective, slid), 1e-12);
    VertexConstraints t = covering_top(mesh, surface);
    EXPECT_EQ(t.coverage_reach(), std::numeric_limits<double>::infinity());  // no reach unless asked
    t.cover_surface(mesh, top_quads(mesh, 2.0), 3.0, 0.6, 1.0);
    EXPECT_EQ(t.coverage_reach(), 1.0);
    EXPECT_THROW(t.cover_surface(mesh, top_quads(mesh, 2.0), 1.0, 0.2, 0.0), std::invalid_argument);
}

TEST(SurfaceCoverage, NoTieToQuadsFacingAwayOrOutOfReach) {
    const HexMesh mesh = make_grid(2, 2, 2, {0, 0, 0}, {2, 2, 2});
    const TriangleSurface downward = plate(2.5, false);
    EXPECT_TRUE(opt_detail::coverage_ties(mesh, covering_top(mesh, downward), 3.0, 1).empty());  // the other side of a thin part
    const TriangleSurface far = plate(6.0);
    VertexConstraints t = covering_top(mesh, far);
    EXPECT_TRUE(opt_detail::coverage_ties(mesh, t, 3.0, 1).empty());
    EXPECT_EQ(opt_detail::coverage_ties(mesh, t, 5.0, 1).size(), 6u);
    // Refusals.
    EXPECT_THROW(t.cover_surface(mesh, top_quads(mesh, 2.0), -1.0, 0.2), std::invalid_argument);
    EXPECT_THROW(t.cover_surface(mesh, top_quads(mesh, 2.0), 1.0, -0.2), std::invalid_argument);
    EXPECT_THROW(t.cover_surface(mesh, {{Vertex(0), Vertex(1), Vertex(2), Vertex(999)}}, 1.0, 0.2), std::invalid_argument);
    auto none = make_constraints(mesh, ConstraintOptions{});
    ASSERT_TRUE(static_cast<bool>(none));
    EXPECT_THROW(none->cover_surface(mesh, top_quads(mesh, 2.0), 1.0, 0.2), std::invalid_argument);
}

TEST(SurfaceCoverage, NoTieToAVertexLetOffTheSurfaceUnlessKeptCovering) {
    const HexMesh mesh = make_grid(2, 2, 2, {0, 0, 0}, {2, 2, 2});
    const TriangleSurface surface = plate(2.5);
    VertexConstraints c = covering_top(mesh, surface);
    ASSERT_EQ(opt_detail::coverage_ties(mesh, c, 3.0, 1).size(), 6u);
    // The top's centre vertex (1, 1, 2) freed: no tie may move it, and some samples lose theirs.
    Vertex centre;
    for (Vertex v : mesh.vertices())
        if (length(mesh.position(v) - Vec3{1, 1, 2}) < 1e-12) centre = v;
    ASSERT_TRUE(centre.is_valid());
    c.set_role(centre, VertexRole::free);
    const auto ties = opt_detail::coverage_ties(mesh, c, 3.0, 1);
    EXPECT_LT(ties.size(), 6u);
    for (const auto& t : ties)
        for (std::int32_t s : t.slots) EXPECT_NE(s, centre.idx());
    // Let off the surface for quality instead (kept covering): the six samples tied as before, the
    // centre among their slots, and the centre itself tied to its closest point of the plate with
    // a quarter of its four unit quads' areas.
    EXPECT_FALSE(c.keeps_covering(centre));
    c.keep_covering(centre);
    EXPECT_TRUE(c.keeps_covering(centre));
    const auto kept = opt_detail::coverage_ties(mesh, c, 3.0, 1);
    ASSERT_EQ(kept.size(), 7u);
    bool centre_in_a_sample_tie = false;
    for (std::size_t i = 0; i < 6; ++i)
        for (std::int32_t s : kept[i].slots) centre_in_a_sample_tie = centre_in_a_sample_tie || s == centre.idx();
    EXPECT_TRUE(centre_in_a_sample_tie);
    const auto& self = kept[6];
    for (std::int32_t s : self.slots) EXPECT_EQ(s, centre.idx());
    EXPECT_EQ(self.weights[0], 1.0);
    EXPECT_NEAR(length(self.point - Vec3{1, 1, 2.5}), 0.0, 1e-12);
    EXPECT_NEAR(self.normal.z, 1.0, 1e-12);
    EXPECT_NEAR(self.area, 1.0, 1e-12);
    EXPECT_FALSE(self.outside);
    // Its term and gradient: the centre 0.5 below its tie's plane, 0.3 beyond the tolerance.
    std::vector<Vertex> movable(mesh.vertices().begin(), mesh.vertices().end());
    opt_detail::HexObjective objective(mesh, std::vector<Cell>(mesh.cells().begin(), mesh.cells().end()), movable, {}, 1);
    const std::vector<double> x = objective.variables();
    objective.set_plane_ties({self}, 3.0, 0.2);
    EXPECT_NEAR(objective_at(objective, x), 1.0 + 3.0 * 1.0 * 0.09 / 72.0, 1e-12);
    std::vector<std::size_t> all(x.size());
    for (std::size_t k = 0; k < all.size(); ++k) all[k] = k;
    expect_gradient_matches(objective, x, all);
    // Back on the surface: the flag is cleared with the role, and the self tie goes.
    c.set_role(centre, VertexRole::surface);
    EXPECT_FALSE(c.keeps_covering(centre));
    EXPECT_EQ(opt_detail::coverage_ties(mesh, c, 3.0, 1).size(), 6u);
    EXPECT_THROW(c.keep_covering(Vertex(999)), std::invalid_argument);
}

}  // namespace
}  // namespace hexsheet
