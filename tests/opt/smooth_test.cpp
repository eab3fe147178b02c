// The solver-free smoothers (libopt/src/smooth.cpp): Laplacian, smart Laplacian, centroidal area.
#include "hexsheet/opt/smooth.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "hexsheet/hex/quality_hex.h"
#include "opt/opt_cases.h"

namespace hexsheet {
namespace {

VertexConstraints fixed_boundary(const HexMesh& mesh) { return make_constraints(mesh, {}).value(); }

VertexConstraints sliding_boundary(const HexMesh& mesh) {
    ConstraintOptions options;
    options.boundary = BoundaryMode::surface;
    return make_constraints(mesh, options).value();
}

SmoothOptions with_method(SmoothMethod method, int max_iterations = 100, double tolerance = 1e-4) {
    SmoothOptions options;
    options.method = method;
    options.max_iterations = max_iterations;
    options.tolerance = tolerance;
    return options;
}

std::vector<double> scaled_jacobians(const HexMesh& mesh) {
    std::vector<double> out;
    for (Cell c : mesh.cells()) out.push_back(hex_scaled_jacobian(mesh.cell_points(c)));
    return out;
}

bool is_finite(const Vec3& p) { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z); }

// Coordinates of p that lie on a face of the unit box (0 or 1 up to round-off).
int box_face_coordinates(const Vec3& p) {
    int n = 0;
    for (int k = 0; k < 3; ++k)
        if (std::fabs(p[k]) < 1e-12 || std::fabs(p[k] - 1.0) < 1e-12) ++n;
    return n;
}

// Largest distance of a boundary vertex from its place on the regular grid (same numbering).
double largest_boundary_deviation(const HexMesh& mesh, const HexMesh& regular) {
    double largest = 0.0;
    for (Vertex v : mesh.vertices())
        if (mesh.is_boundary(v)) largest = std::max(largest, length(mesh.position(v) - regular.position(v)));
    return largest;
}

TEST(SmoothLaplacian, RestoresThePerturbedGridWithAFixedBox) {
    const int n = 6;
    HexMesh mesh = cases::perturbed_grid(n, 0.35);
    const HexMesh regular = cases::perturbed_grid(n, 0.0);
    ASSERT_LT(measure_hex_quality(mesh).min_scaled_jacobian, 0.9);

    const auto summary = smooth(mesh, fixed_boundary(mesh), with_method(SmoothMethod::laplacian, 2000, 1e-10)).value();
    EXPECT_EQ(summary.termination, "converged");
    EXPECT_GT(summary.iterations, 1);
    EXPECT_LT(summary.iterations, 2000);
    for (Vertex v : mesh.vertices()) EXPECT_NEAR(length(mesh.position(v) - regular.position(v)), 0.0, 1e-7) << v;
    EXPECT_GT(summary.after.min_scaled_jacobian, 1.0 - 1e-6);
    EXPECT_EQ(summary.after.inverted, 0u);
    // Exactly the interior vertices moved (all of them were jittered).
    std::size_t interior = 0;
    for (Vertex v : mesh.vertices()) interior += mesh.is_boundary(v) ? 0 : 1;
    EXPECT_EQ(summary.moved_vertices, interior);
}

TEST(SmoothLaplacian, StopsAtTheIterationLimit) {
    HexMesh mesh = cases::perturbed_grid(5, 0.3);
    const auto summary = smooth(mesh, fixed_boundary(mesh), with_method(SmoothMethod::laplacian, 3, 1e-12)).value();
    EXPECT_EQ(summary.iterations, 3);
    EXPECT_EQ(summary.termination, "iteration limit");
}

TEST(SmoothLaplacian, RelaxationShortensTheFirstMove) {
    HexMesh full = cases::perturbed_grid(4, 0.3);
    HexMesh half = full;
    const HexMesh input = full;
    SmoothOptions options = with_method(SmoothMethod::laplacian, 1);
    ASSERT_TRUE(smooth(full, fixed_boundary(full), options).ok());
    options.relaxation = 0.5;
    ASSERT_TRUE(smooth(half, fixed_boundary(half), options).ok());
    for (Vertex v : input.vertices()) {
        const Vec3 expected = input.position(v) + 0.5 * (full.position(v) - input.position(v));
        EXPECT_NEAR(length(half.position(v) - expected), 0.0, 1e-14) << v;
    }
}

TEST(SmoothAllMethods, FixedBoundaryVerticesNeverMove) {
    for (SmoothMethod method : {SmoothMethod::laplacian, SmoothMethod::smart_laplacian, SmoothMethod::centroidal_area}) {
        HexMesh mesh = cases::pillowed_ball(10, 0.3);
        const HexMesh input = mesh;
        const auto summary = smooth(mesh, fixed_boundary(mesh), with_method(method, 20)).value();
        for (Vertex v : mesh.vertices())
            if (mesh.is_boundary(v)) {
                EXPECT_TRUE(mesh.position(v) == input.position(v)) << v;
            }
        if (method == SmoothMethod::centroidal_area) {
            EXPECT_EQ(summary.termination, "nothing to do");  // only boundary vertices, all held
        } else {
            EXPECT_GT(summary.moved_vertices, 0u);
        }
    }
}

TEST(SmoothSmartLaplacian, NoHexGetsWorseOnThePillowedBall) {
    HexMesh mesh = cases::pillowed_ball(16, 0.1);
    const std::vector<double> before = scaled_jacobians(mesh);
    const auto summary = smooth(mesh, fixed_boundary(mesh), with_method(SmoothMethod::smart_laplacian, 50)).value();
    const std::vector<double> after = scaled_jacobians(mesh);
    ASSERT_EQ(before.size(), after.size());
    // Every accepted move keeps each of its hexes (up to 1e-12), so each hex only ever improves:
    // a hex has at most 8 moving corners per sweep.
    const double slack = 8.0 * 1e-12 * summary.iterations;
    for (std::size_t i = 0; i < before.size(); ++i) EXPECT_GE(after[i], before[i] - slack) << "cell " << i;
    EXPECT_GE(summary.after.min_scaled_jacobian, summary.before.min_scaled_jacobian);
    EXPECT_GT(summary.after.mean_scaled_jacobian, summary.before.mean_scaled_jacobian);
    EXPECT_GT(summary.moved_vertices, 0u);
}

TEST(SmoothSmartLaplacian, ImprovesAPerturbedGrid) {
    HexMesh mesh = cases::perturbed_grid(8, 0.3);
    const auto summary = smooth(mesh, fixed_boundary(mesh), with_method(SmoothMethod::smart_laplacian, 200, 1e-6)).value();
    EXPECT_EQ(summary.after.inverted, 0u);
    // The per-hex rule stalls where a move would help most hexes but cost one a little, so the
    // result is better than the input but not the regular grid the plain Laplacian reaches.
    EXPECT_GT(summary.after.min_scaled_jacobian, summary.before.min_scaled_jacobian + 0.1) << summary.brief_report();
    EXPECT_GT(summary.after.mean_scaled_jacobian, summary.before.mean_scaled_jacobian) << summary.brief_report();
}

// A perturbed grid whose boundary vertices inside the box faces are also jittered within their
// face (the box edges and corners stay), so that every boundary vertex is still on the box.
HexMesh grid_with_jittered_faces(int n, double amplitude) {
    HexMesh mesh = cases::perturbed_grid(n, amplitude);
    std::mt19937 rng(7);
    const double h = 1.0 / n;
    std::uniform_real_distribution<double> jitter(-amplitude * h, amplitude * h);
    for (Vertex v : mesh.vertices()) {
        Vec3 p = mesh.position(v);
        if (!mesh.is_boundary(v) || box_face_coordinates(p) != 1) continue;
        for (int k = 0; k < 3; ++k)
            if (!(std::fabs(p[k]) < 1e-12 || std::fabs(p[k] - 1.0) < 1e-12)) p[k] += jitter(rng);
        mesh.set_position(v, p);
    }
    return mesh;
}

TEST(SmoothCentroidalArea, EvensOutTheBoxFacesAndStaysOnThem) {
    const int n = 8;
    HexMesh mesh = grid_with_jittered_faces(n, 0.3);
    const HexMesh input = mesh;
    const HexMesh regular = cases::perturbed_grid(n, 0.0);
    const double deviation_before = largest_boundary_deviation(mesh, regular);
    ASSERT_GT(deviation_before, 0.1 / n);

    const VertexConstraints constraints = sliding_boundary(mesh);
    ASSERT_GT(constraints.count(VertexRole::surface), 0u);
    ASSERT_GT(constraints.count(VertexRole::curve), 0u);
    const auto summary = smooth(mesh, constraints, with_method(SmoothMethod::centroidal_area, 1000, 1e-9)).value();
    EXPECT_EQ(summary.termination, "converged");

    const double deviation_after = largest_boundary_deviation(mesh, regular);
    EXPECT_LT(deviation_after, 0.05 * deviation_before) << deviation_before << " -> " << deviation_after;
    for (Vertex v : mesh.vertices()) {
        const Vec3& p = mesh.position(v);
        if (!mesh.is_boundary(v)) {
            EXPECT_TRUE(p == input.position(v)) << "interior " << v << " moved";
            continue;
        }
        // On the box: as many coordinates at 0 or 1 as before, the others inside.
        EXPECT_EQ(box_face_coordinates(p), box_face_coordinates(input.position(v))) << v;
        for (int k = 0; k < 3; ++k) {
            EXPECT_GE(p[k], -1e-12) << v;
            EXPECT_LE(p[k], 1.0 + 1e-12) << v;
        }
    }
}

// On a closed surface the vertex graph of a hex mesh's boundary is bipartite, so undamped Jacobi
// sweeps (relaxation 1) can swap a checkerboard pattern back and forth for ever; damped sweeps
// converge. The vertices stay on the mesh's own (faceted) boundary.
TEST(SmoothCentroidalArea, DampedSweepsConvergeOnAClosedSurface) {
    HexMesh mesh = cases::ball_mapped_grid(8, 0.0);
    const VertexConstraints constraints = sliding_boundary(mesh);
    ASSERT_GT(constraints.count(VertexRole::surface), 0u);
    ASSERT_EQ(constraints.count(VertexRole::curve), 0u);  // the sphere has no sharp edges
    SmoothOptions options = with_method(SmoothMethod::centroidal_area, 2000);
    options.relaxation = 0.7;
    const auto summary = smooth(mesh, constraints, options).value();
    EXPECT_EQ(summary.termination, "converged") << summary.brief_report();
    EXPECT_GT(summary.moved_vertices, 0u);
    for (Vertex v : mesh.vertices()) {
        if (!mesh.is_boundary(v)) continue;
        EXPECT_LT(constraints.surface()->closest(mesh.position(v)).distance, 1e-12) << v;
    }
}

TEST(SmoothLaplacian, SlidingBoundaryStaysOnTheBox) {
    const int n = 6;
    HexMesh mesh = grid_with_jittered_faces(n, 0.3);
    const HexMesh input = mesh;
    const HexMesh regular = cases::perturbed_grid(n, 0.0);
    const auto summary = smooth(mesh, sliding_boundary(mesh), with_method(SmoothMethod::laplacian, 2000, 1e-9)).value();
    EXPECT_EQ(summary.termination, "converged");
    // The boundary Laplacian of a box face is the 2D grid Laplacian: its fixed point is the grid.
    EXPECT_LT(largest_boundary_deviation(mesh, regular), 1e-5);
    for (Vertex v : mesh.vertices())
        if (mesh.is_boundary(v)) {
            EXPECT_EQ(box_face_coordinates(mesh.position(v)), box_face_coordinates(input.position(v))) << v;
        }
    EXPECT_GT(summary.after.min_scaled_jacobian, 1.0 - 1e-4);
}

TEST(SmoothErrors, ConstraintsForAnotherMeshAreAnError) {
    HexMesh small = cases::perturbed_grid(3, 0.2);
    HexMesh large = cases::perturbed_grid(4, 0.2);
    const HexMesh input = large;
    for (SmoothMethod method : {SmoothMethod::laplacian, SmoothMethod::smart_laplacian, SmoothMethod::centroidal_area}) {
        const auto result = smooth(large, fixed_boundary(small), with_method(method));
        ASSERT_FALSE(result.ok());
        EXPECT_EQ(result.error().code, ErrorCode::invalid);
        EXPECT_NE(result.error().message.find("another mesh"), std::string::npos) << result.error().message;
    }
    for (Vertex v : large.vertices()) EXPECT_TRUE(large.position(v) == input.position(v));
}

TEST(SmoothErrors, EverythingFixedIsNothingToDo) {
    HexMesh mesh = cases::perturbed_grid(3, 0.3);
    ConstraintOptions options;
    options.fixed = to_vector(mesh.vertices());
    const VertexConstraints constraints = make_constraints(mesh, options).value();
    const HexMesh input = mesh;
    for (SmoothMethod method : {SmoothMethod::laplacian, SmoothMethod::smart_laplacian, SmoothMethod::centroidal_area}) {
        const auto summary = smooth(mesh, constraints, with_method(method)).value();
        EXPECT_EQ(summary.termination, "nothing to do");
        EXPECT_EQ(summary.iterations, 0);
        EXPECT_EQ(summary.moved_vertices, 0u);
        EXPECT_EQ(summary.after.min_scaled_jacobian, summary.before.min_scaled_jacobian);
    }
    for (Vertex v : mesh.vertices()) EXPECT_TRUE(mesh.position(v) == input.position(v));
    // One hex: every vertex is on the fixed boundary.
    HexMesh one = cases::perturbed_grid(1, 0.0);
    EXPECT_EQ(smooth(one, fixed_boundary(one), with_method(SmoothMethod::laplacian)).value().termination, "nothing to do");
}

TEST(SmoothNumerics, NonFiniteTargetsLeaveVerticesWhereTheyAre) {
    HexMesh mesh = cases::perturbed_grid(4, 0.2);
    // An interior vertex with a NaN coordinate: its neighbours' targets are NaN (they stay), it
    // has no finite place to relax from (it stays too), and no other vertex becomes NaN.
    Vertex broken;
    for (Vertex v : mesh.vertices())
        if (!mesh.is_boundary(v)) broken = v;
    mesh.set_position(broken, Vec3{std::numeric_limits<double>::quiet_NaN(), 0.5, 0.5});
    for (SmoothMethod method : {SmoothMethod::laplacian, SmoothMethod::smart_laplacian}) {
        HexMesh copy = mesh;
        ASSERT_TRUE(smooth(copy, fixed_boundary(copy), with_method(method, 5)).ok());
        for (Vertex v : copy.vertices()) {
            if (v == broken) continue;
            EXPECT_TRUE(is_finite(copy.position(v))) << v;
        }
        EXPECT_TRUE(std::isnan(copy.position(broken).x));
        EXPECT_GT(measure_hex_quality(copy).mean_scaled_jacobian, -1.0);  // the rest was smoothed
    }
    // A NaN relaxation factor makes every move NaN: nothing moves.
    HexMesh clean = cases::perturbed_grid(4, 0.2);
    const HexMesh input = clean;
    SmoothOptions options = with_method(SmoothMethod::laplacian, 3);
    options.relaxation = std::numeric_limits<double>::quiet_NaN();
    const auto summary = smooth(clean, sliding_boundary(clean), options).value();
    EXPECT_EQ(summary.moved_vertices, 0u);
    for (Vertex v : clean.vertices()) EXPECT_TRUE(clean.position(v) == input.position(v));
}

TEST(SmoothReport, BriefReportNamesTheNumbers) {
    HexMesh mesh = cases::perturbed_grid(4, 0.3);
    const auto summary = smooth(mesh, fixed_boundary(mesh), with_method(SmoothMethod::laplacian)).value();
    const std::string report = summary.brief_report();
    EXPECT_NE(report.find(std::to_string(summary.iterations) + " iterations"), std::string::npos) << report;
    EXPECT_NE(report.find(std::to_string(summary.moved_vertices) + " vertices moved"), std::string::npos) << report;
    EXPECT_NE(report.find("min scaled Jacobian"), std::string::npos) << report;
    EXPECT_NE(report.find("converged"), std::string::npos) << report;
}

}  // namespace
}  // namespace hexsheet
