// Tests of make_constraints and VertexConstraints (libopt/src/vertex_constraints.cpp): roles by
// boundary mode, feature curves, fixed lists and properties, projection, set_role.
#include <gtest/gtest.h>

#include <cmath>

#include "opt/opt_test_support.h"
#include "hexsheet/hex/grid.h"
#include "hexsheet/opt/vertex_constraints.h"

namespace hexsheet {
namespace {


// Vertex (i, j, k) of make_grid(n, n, n).
Vertex grid_vertex(int n, int i, int j, int k) { return Vertex(i + (n + 1) * (j + (n + 1) * k)); }

// A 3x3x3 grid of the unit cube has 4^3 = 64 vertices: 8 cube corners, 12 cube edges with 2
// vertices inside each (24), 6 cube faces with 2x2 vertices inside each (24), and 2^3 = 8
// interior vertices.
constexpr std::size_t corners = 8, edge_inner = 24, face_inner = 24, interior = 8;

ConstraintOptions surface_options(double feature_angle_degrees = 35.0) {
    ConstraintOptions o;
    o.boundary = BoundaryMode::surface;
    o.feature_angle_degrees = feature_angle_degrees;
    return o;
}

TEST(VertexConstraints, FixedBoundaryHoldsAllBoundaryVertices) {
    const HexMesh mesh = make_grid(3, 3, 3);
    auto c = make_constraints(mesh);
    ASSERT_TRUE(c.ok()) << c.error().message;
    EXPECT_EQ(c.value().count(VertexRole::fixed), corners + edge_inner + face_inner);
    EXPECT_EQ(c.value().count(VertexRole::free), interior);
    EXPECT_EQ(c.value().count(VertexRole::surface), 0u);
    EXPECT_EQ(c.value().count(VertexRole::curve), 0u);
    EXPECT_EQ(c.value().roles().size(), 64u);
    EXPECT_EQ(c.value().role(grid_vertex(3, 1, 2, 1)), VertexRole::free);
    EXPECT_EQ(c.value().role(grid_vertex(3, 1, 2, 0)), VertexRole::fixed);
    EXPECT_EQ(c.value().surface(), nullptr);
}

TEST(VertexConstraints, FreeBoundaryMovesEverything) {
    const HexMesh mesh = make_grid(3, 3, 3);
    ConstraintOptions o;
    o.boundary = BoundaryMode::free;
    auto c = make_constraints(mesh, o);
    ASSERT_TRUE(c.ok()) << c.error().message;
    EXPECT_EQ(c.value().count(VertexRole::free), 64u);
    EXPECT_EQ(c.value().count(VertexRole::fixed), 0u);
}

TEST(VertexConstraints, SurfaceWithFeaturesOnACube) {
    const HexMesh mesh = make_grid(3, 3, 3);
    auto c = make_constraints(mesh, surface_options());
    ASSERT_TRUE(c.ok()) << c.error().message;
    const VertexConstraints& vc = c.value();
    EXPECT_EQ(vc.count(VertexRole::fixed), corners);
    EXPECT_EQ(vc.count(VertexRole::curve), edge_inner);
    EXPECT_EQ(vc.count(VertexRole::surface), face_inner);
    EXPECT_EQ(vc.count(VertexRole::free), interior);
    EXPECT_EQ(vc.role(grid_vertex(3, 0, 0, 0)), VertexRole::fixed);
    EXPECT_EQ(vc.role(grid_vertex(3, 3, 3, 3)), VertexRole::fixed);
    EXPECT_EQ(vc.role(grid_vertex(3, 1, 0, 0)), VertexRole::curve);
    EXPECT_EQ(vc.role(grid_vertex(3, 3, 2, 0)), VertexRole::curve);
    EXPECT_EQ(vc.role(grid_vertex(3, 1, 2, 3)), VertexRole::surface);
    EXPECT_EQ(vc.role(grid_vertex(3, 2, 2, 2)), VertexRole::free);
    ASSERT_NE(vc.surface(), nullptr);
    EXPECT_NEAR(vc.surface()->area(), 6.0, 1e-12);  // the mesh's own boundary
}

TEST(VertexConstraints, FeatureAngleAboveTheBendDisablesFeatures) {
    const HexMesh mesh = make_grid(3, 3, 3);
    for (double angle : {0.0, 91.0}) {
        auto c = make_constraints(mesh, surface_options(angle));
        ASSERT_TRUE(c.ok()) << c.error().message;
        EXPECT_EQ(c.value().count(VertexRole::surface), corners + edge_inner + face_inner) << angle;
        EXPECT_EQ(c.value().count(VertexRole::fixed), 0u) << angle;
        EXPECT_EQ(c.value().count(VertexRole::curve), 0u) << angle;
    }
    // Just under the cube's 90 degrees the edges are features again.
    auto c = make_constraints(mesh, surface_options(89.0));
    ASSERT_TRUE(c.ok());
    EXPECT_EQ(c.value().count(VertexRole::curve), edge_inner);
}

TEST(VertexConstraints, ProjectByRole) {
    const HexMesh mesh = make_grid(3, 3, 3);
    auto c = make_constraints(mesh, surface_options());
    ASSERT_TRUE(c.ok()) << c.error().message;
    const VertexConstraints& vc = c.value();
    Vec3 direction{9, 9, 9};

    // Free: p itself, no direction.
    expect_vec_near(vc.project(grid_vertex(3, 1, 1, 1), {0.4, 0.5, 0.6}, &direction), {0.4, 0.5, 0.6});
    expect_vec_near(direction, {0, 0, 0});

    // Fixed: where it was when the constraints were made, whatever p is.
    direction = {9, 9, 9};
    expect_vec_near(vc.project(grid_vertex(3, 3, 0, 3), {5, 5, 5}, &direction), {1, 0, 1});
    expect_vec_near(direction, {0, 0, 0});

    // Surface (top face): the closest point of the boundary, with the outward normal.
    expect_vec_near(vc.project(grid_vertex(3, 1, 2, 3), {0.4, 0.5, 1.3}, &direction), {0.4, 0.5, 1.0});
    expect_vec_near(direction, {0, 0, 1});
    expect_vec_near(vc.project(grid_vertex(3, 1, 2, 3), {0.4, 0.5, 0.9}, &direction), {0.4, 0.5, 1.0});

    // Curve (the cube edge y = z = 0): onto the edge, tangent along x.
    expect_vec_near(vc.project(grid_vertex(3, 1, 0, 0), {0.5, 0.3, -0.2}, &direction), {0.5, 0.0, 0.0});
    EXPECT_NEAR(std::abs(direction.x), 1.0, 1e-12);
    EXPECT_NEAR(direction.y, 0.0, 1e-12);
    EXPECT_NEAR(direction.z, 0.0, 1e-12);
    // A curve ends at the corners: it does not turn onto the next cube edge.
    expect_vec_near(vc.project(grid_vertex(3, 1, 0, 0), {-0.5, 0.3, 0.0}), {0.0, 0.0, 0.0});
    expect_vec_near(vc.project(grid_vertex(3, 2, 0, 0), {1.5, 0.0, 0.4}), {1.0, 0.0, 0.0});

    EXPECT_THROW(vc.project(Vertex(64), {0, 0, 0}), std::invalid_argument);
}

TEST(VertexConstraints, CurveSegmentsReachThreeEdgesEachWay) {
    // 8 edges along the cube edge y = z = 0, at x = 0, 1/8, ..., 1; the vertex at x = 1/2 keeps
    // the curve from x = 1/8 to x = 7/8.
    const HexMesh mesh = make_grid(8, 2, 2);
    auto c = make_constraints(mesh, surface_options());
    ASSERT_TRUE(c.ok()) << c.error().message;
    const Vertex middle(4);
    ASSERT_EQ(c.value().role(middle), VertexRole::curve);
    expect_vec_near(c.value().project(middle, {0.3, -1.0, 0.0}), {0.3, 0.0, 0.0});
    expect_vec_near(c.value().project(middle, {0.0, 0.0, 0.0}), {0.125, 0.0, 0.0});
    expect_vec_near(c.value().project(middle, {1.0, 0.0, 0.0}), {0.875, 0.0, 0.0});
    // Next to a corner the curve stops at the corner.
    expect_vec_near(c.value().project(Vertex(1), {-1.0, 0.0, 0.0}), {0.0, 0.0, 0.0});
    expect_vec_near(c.value().project(Vertex(1), {1.0, 0.0, 0.0}), {0.5, 0.0, 0.0});
}

TEST(VertexConstraints, GivenSurfaceIsUsed) {
    const HexMesh mesh = make_grid(2, 2, 2);
    // A plane at z = 2 much larger than the mesh.
    auto plane = TriangleSurface::from_triangles({{-10, -10, 2}, {10, -10, 2}, {10, 10, 2}, {-10, 10, 2}}, {{{0, 1, 2}}, {{0, 2, 3}}});
    ASSERT_TRUE(plane.ok());
    ConstraintOptions o = surface_options(0.0);
    o.surface = &plane.value();
    auto c = make_constraints(mesh, o);
    ASSERT_TRUE(c.ok()) << c.error().message;
    EXPECT_EQ(c.value().surface(), &plane.value());
    Vec3 normal;
    expect_vec_near(c.value().project(Vertex(0), {0.1, 0.2, 0.3}, &normal), {0.1, 0.2, 2.0});
    expect_vec_near(normal, {0, 0, 1});
}

TEST(VertexConstraints, FixedListIsHeldOnTop) {
    const HexMesh mesh = make_grid(3, 3, 3);
    ConstraintOptions o = surface_options();
    o.fixed = {grid_vertex(3, 1, 1, 1), grid_vertex(3, 1, 0, 0), grid_vertex(3, 1, 1, 1)};  // interior, curve, duplicate
    auto c = make_constraints(mesh, o);
    ASSERT_TRUE(c.ok()) << c.error().message;
    EXPECT_EQ(c.value().role(grid_vertex(3, 1, 1, 1)), VertexRole::fixed);
    EXPECT_EQ(c.value().role(grid_vertex(3, 1, 0, 0)), VertexRole::fixed);
    EXPECT_EQ(c.value().count(VertexRole::fixed), corners + 2);
    EXPECT_EQ(c.value().count(VertexRole::free), interior - 1);
    EXPECT_EQ(c.value().count(VertexRole::curve), edge_inner - 1);
    expect_vec_near(c.value().project(grid_vertex(3, 1, 0, 0), {0.5, 0.5, 0.5}), {1.0 / 3.0, 0.0, 0.0});
}

TEST(VertexConstraints, BadFixedIndexIsAnError) {
    const HexMesh mesh = make_grid(3, 3, 3);
    ConstraintOptions o;
    o.fixed = {Vertex(5), Vertex(64)};
    auto c = make_constraints(mesh, o);
    ASSERT_FALSE(c.ok());
    EXPECT_EQ(c.error().code, ErrorCode::invalid);
    EXPECT_NE(c.error().message.find("fixed[1]"), std::string::npos) << c.error().message;
    EXPECT_NE(c.error().message.find("64"), std::string::npos) << c.error().message;

    o.fixed = {Vertex()};
    EXPECT_FALSE(make_constraints(mesh, o).ok());
}

TEST(VertexConstraints, DeletedFixedVertexIsAnError) {
    HexMesh mesh = make_grid(2, 2, 2);
    mesh.delete_cell(Cell(0));  // vertex 0 is in cell 0 only, so it goes too
    ASSERT_TRUE(mesh.is_deleted(Vertex(0)));
    ConstraintOptions o;
    o.fixed = {Vertex(0)};
    auto c = make_constraints(mesh, o);
    ASSERT_FALSE(c.ok());
    EXPECT_EQ(c.error().code, ErrorCode::invalid);
}

template <typename T>
void expect_fixed_property_honoured(const std::string& name, bool set_name) {
    HexMesh mesh = make_grid(3, 3, 3);
    auto p = mesh.add_property<Vertex, T>(name, T(0));
    p[grid_vertex(3, 1, 1, 1)] = T(1);
    p[grid_vertex(3, 2, 2, 2)] = T(7);
    ConstraintOptions o;
    if (set_name) o.fixed_property = name;
    auto c = make_constraints(mesh, o);
    ASSERT_TRUE(c.ok()) << c.error().message;
    EXPECT_EQ(c.value().role(grid_vertex(3, 1, 1, 1)), VertexRole::fixed);
    EXPECT_EQ(c.value().role(grid_vertex(3, 2, 2, 2)), VertexRole::fixed);
    EXPECT_EQ(c.value().role(grid_vertex(3, 1, 2, 1)), VertexRole::free);
    EXPECT_EQ(c.value().count(VertexRole::free), interior - 2);
}

TEST(VertexConstraints, FixedPropertyOfEachType) {
    expect_fixed_property_honoured<std::uint8_t>("fixed", false);
    expect_fixed_property_honoured<int>("fixed", false);
    expect_fixed_property_honoured<double>("fixed", false);
    expect_fixed_property_honoured<int>("pinned", true);
}

TEST(VertexConstraints, FixedPropertyDisabledOrOfAnotherType) {
    HexMesh mesh = make_grid(3, 3, 3);
    auto p = mesh.add_property<Vertex, int>("fixed", 0);
    p[grid_vertex(3, 1, 1, 1)] = 1;
    ConstraintOptions o;
    o.fixed_property = "";
    auto disabled = make_constraints(mesh, o);
    ASSERT_TRUE(disabled.ok());
    EXPECT_EQ(disabled.value().role(grid_vertex(3, 1, 1, 1)), VertexRole::free);

    o.fixed_property = "absent";
    auto absent = make_constraints(mesh, o);
    ASSERT_TRUE(absent.ok());
    EXPECT_EQ(absent.value().count(VertexRole::free), interior);

    mesh.add_property<Vertex, float>("weights", 1.0f);
    o.fixed_property = "weights";
    auto wrong_type = make_constraints(mesh, o);
    ASSERT_FALSE(wrong_type.ok());
    EXPECT_NE(wrong_type.error().message.find("weights"), std::string::npos) << wrong_type.error().message;
}

TEST(VertexConstraints, CountsSkipDeletedVertices) {
    HexMesh mesh = make_grid(2, 2, 2);
    mesh.delete_cell(Cell(0));
    ASSERT_EQ(mesh.vertex_count(), 26u);
    auto c = make_constraints(mesh);
    ASSERT_TRUE(c.ok()) << c.error().message;
    // The centre is on the faces that cell 0 exposed: every live vertex is now on the boundary.
    EXPECT_EQ(c.value().count(VertexRole::fixed), 26u);
    EXPECT_EQ(c.value().count(VertexRole::free), 0u);
    EXPECT_EQ(c.value().roles().size(), 27u);
}

TEST(VertexConstraints, SurfaceModeNeedsABoundaryOrASurface) {
    const HexMesh empty;
    auto c = make_constraints(empty, surface_options());
    ASSERT_FALSE(c.ok());
    EXPECT_EQ(c.error().code, ErrorCode::invalid);
    // With a surface given, an empty mesh is fine.
    auto plane = TriangleSurface::from_triangles({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {{{0, 1, 2}}});
    ConstraintOptions o = surface_options();
    o.surface = &plane.value();
    auto given = make_constraints(empty, o);
    ASSERT_TRUE(given.ok()) << given.error().message;
    EXPECT_EQ(given.value().roles().size(), 0u);
}

TEST(VertexConstraints, NonManifoldEdgeIsAFeature) {
    // Two unit cubes sharing only the edge x = y = 1: its four boundary faces make it a feature
    // even with a feature angle (100 degrees) that no cube edge reaches, so its two ends (on one
    // feature edge each) are fixed and everything else slides on the surface.
    HexMesh mesh;
    auto box = [&](double x0, double y0) {
        std::array<Vertex, 8> v;
        const std::array<Vec3, 8> corner = {Vec3{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
        for (std::size_t i = 0; i < 8; ++i) {
            const Vec3 p{x0 + corner[i].x, y0 + corner[i].y, corner[i].z};
            Vertex found;
            for (Vertex w : mesh.vertices())
                if (mesh.position(w) == p) found = w;
            v[i] = found.is_valid() ? found : mesh.add_vertex(p);
        }
        mesh.add_cell(v);
    };
    box(0, 0);
    box(1, 1);
    ASSERT_EQ(mesh.vertex_count(), 14u);
    auto c = make_constraints(mesh, surface_options(100.0));
    ASSERT_TRUE(c.ok()) << c.error().message;
    EXPECT_EQ(c.value().count(VertexRole::fixed), 2u);
    EXPECT_EQ(c.value().count(VertexRole::surface), 12u);
    EXPECT_EQ(c.value().count(VertexRole::curve), 0u);
    for (Vertex v : mesh.vertices()) {
        const Vec3& p = mesh.position(v);
        const bool on_shared_edge = p.x == 1.0 && p.y == 1.0;
        EXPECT_EQ(c.value().role(v), on_shared_edge ? VertexRole::fixed : VertexRole::surface) << v;
    }
}

TEST(VertexConstraints, SetRoleUpdatesCountsAndProjection) {
    const HexMesh mesh = make_grid(3, 3, 3);
    auto c = make_constraints(mesh, surface_options());
    ASSERT_TRUE(c.ok());
    VertexConstraints vc = c.value();
    const Vertex v = grid_vertex(3, 1, 1, 1);

    const std::array<std::array<Vec3, 2>, 2> segments = {{{Vec3{0, 0, 0}, Vec3{1, 0, 0}}, {Vec3{1, 0, 0}, Vec3{1, 1, 0}}}};
    vc.set_role(v, VertexRole::curve, segments);
    EXPECT_EQ(vc.role(v), VertexRole::curve);
    EXPECT_EQ(vc.count(VertexRole::curve), edge_inner + 1);
    EXPECT_EQ(vc.count(VertexRole::free), interior - 1);
    Vec3 tangent;
    expect_vec_near(vc.project(v, {1.5, 0.6, 0.2}, &tangent), {1.0, 0.6, 0.0});
    expect_vec_near(tangent, {0, 1, 0});

    vc.set_role(v, VertexRole::fixed);
    EXPECT_EQ(vc.count(VertexRole::curve), edge_inner);
    EXPECT_EQ(vc.count(VertexRole::fixed), corners + 1);
    expect_vec_near(vc.project(v, {0.9, 0.9, 0.9}), {1.0 / 3.0, 1.0 / 3.0, 1.0 / 3.0});

    vc.set_role(v, VertexRole::surface);
    expect_vec_near(vc.project(v, {0.5, 0.5, 0.1}), {0.5, 0.5, 0.0});
    EXPECT_EQ(vc.count(VertexRole::surface), face_inner + 1);

    // A former curve vertex made surface and back keeps working with the new segments.
    const Vertex w = grid_vertex(3, 1, 0, 0);
    const std::array<std::array<Vec3, 2>, 1> other = {{{Vec3{0, 0, 5}, Vec3{0, 0, 6}}}};
    vc.set_role(w, VertexRole::curve, other);
    expect_vec_near(vc.project(w, {0.0, 0.0, 0.0}), {0.0, 0.0, 5.0});
    EXPECT_EQ(vc.count(VertexRole::curve), edge_inner);

    EXPECT_THROW(vc.set_role(v, VertexRole::curve), std::invalid_argument);
    EXPECT_THROW(vc.set_role(Vertex(64), VertexRole::free), std::invalid_argument);
    // The copy in c is untouched.
    EXPECT_EQ(c.value().role(v), VertexRole::free);
}

TEST(VertexConstraints, SetRoleRefusesSurfaceWithoutSurfaceAndDeletedVertices) {
    HexMesh mesh = make_grid(2, 2, 2);
    mesh.delete_cell(Cell(0));
    auto c = make_constraints(mesh);
    ASSERT_TRUE(c.ok());
    VertexConstraints vc = c.value();
    EXPECT_THROW(vc.set_role(Vertex(1), VertexRole::surface), std::invalid_argument);
    EXPECT_THROW(vc.set_role(Vertex(0), VertexRole::free), std::invalid_argument);  // deleted
    vc.set_role(Vertex(1), VertexRole::free);
    EXPECT_EQ(vc.count(VertexRole::free), 1u);
    EXPECT_EQ(vc.count(VertexRole::fixed), 25u);
}

}  // namespace
}  // namespace hexsheet
