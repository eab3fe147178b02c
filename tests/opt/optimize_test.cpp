// The Ceres optimiser (libopt/src/optimize.cpp): untangling, shape optimisation, constraints,
// local mode, targets, never-worse guarantees and errors, on small seeded cases.
#include "hexsheet/opt/optimize.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "hexsheet/hex/grid.h"
#include "hexsheet/hex/io/formats.h"
#include "hexsheet/hex/io/mesh_conversion.h"
#include "hexsheet/hex/quality_hex.h"
#include "hexsheet/opt/smooth.h"
#include "hexsheet/opt/triangle_surface.h"
#include "opt/opt_cases.h"

namespace hexsheet {
namespace {

VertexConstraints fixed_boundary(const HexMesh& mesh) { return make_constraints(mesh, {}).value(); }

std::vector<Vec3> positions(const HexMesh& mesh) {
    std::vector<Vec3> out;
    for (Vertex v : mesh.vertices()) out.push_back(mesh.position(v));
    return out;
}

bool is_finite(const Vec3& p) { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z); }

bool all_finite(const HexMesh& mesh) {
    for (Vertex v : mesh.vertices())
        if (!is_finite(mesh.position(v))) return false;
    return true;
}

bool same_bits(const Vec3& a, const Vec3& b) { return a.x == b.x && a.y == b.y && a.z == b.z; }

// Independent measures, straight from libhex's Verdict-style quality functions.
double min_scaled_jacobian(const HexMesh& mesh) {
    double m = std::numeric_limits<double>::infinity();
    for (Cell c : mesh.cells()) m = std::min(m, hex_scaled_jacobian(mesh.cell_points(c)));
    return m;
}

double mean_scaled_jacobian(const HexMesh& mesh) {
    double s = 0.0;
    for (Cell c : mesh.cells()) s += hex_scaled_jacobian(mesh.cell_points(c));
    return s / static_cast<double>(mesh.cell_count());
}

double largest_move(const HexMesh& mesh, const std::vector<Vec3>& before) {
    double m = 0.0;
    std::size_t i = 0;
    for (Vertex v : mesh.vertices()) m = std::max(m, length(mesh.position(v) - before[i++]));
    return m;
}

void scale_mesh(HexMesh& mesh, double factor) {
    for (Vertex v : mesh.vertices()) mesh.set_position(v, mesh.position(v) * factor);
}

void expect_measures_equal(const HexQualityMeasures& reported, const HexQualityMeasures& measured, const char* which) {
    SCOPED_TRACE(which);
    EXPECT_EQ(reported.cells, measured.cells);
    EXPECT_EQ(reported.inverted, measured.inverted);
    EXPECT_NEAR(reported.min_scaled_jacobian, measured.min_scaled_jacobian, 1e-12);
    EXPECT_NEAR(reported.mean_scaled_jacobian, measured.mean_scaled_jacobian, 1e-12);
    EXPECT_NEAR(reported.max_condition, measured.max_condition, 1e-9 * std::max(1.0, measured.max_condition));
    EXPECT_NEAR(reported.mean_condition, measured.mean_condition, 1e-9 * std::max(1.0, measured.mean_condition));
}

// ---- untangling ----

class OptimizeUntangle : public ::testing::TestWithParam<bool> {};

TEST_P(OptimizeUntangle, PerturbedGridWithFixedBoundary) {
    HexMesh mesh = cases::perturbed_grid(8, 0.45);
    const std::size_t inverted_before = cases::inverted_hex_count(mesh);
    ASSERT_GT(inverted_before, 0u) << "the case must start tangled";
    const std::vector<Vec3> before = positions(mesh);
    const VertexConstraints constraints = fixed_boundary(mesh);
    OptimizeOptions options;
    options.smoothing_start = GetParam();
    auto r = untangle(mesh, constraints, options);
    ASSERT_TRUE(r) << r.error().message;
    EXPECT_EQ(cases::inverted_hex_count(mesh), 0u);
    EXPECT_TRUE(r->still_inverted.empty());
    EXPECT_EQ(r->before.inverted, inverted_before);
    EXPECT_EQ(r->after.inverted, 0u);
    EXPECT_TRUE(all_finite(mesh));
    std::size_t i = 0, boundary = 0;
    for (Vertex v : mesh.vertices()) {
        if (mesh.is_boundary(v)) {
            ++boundary;
            EXPECT_TRUE(same_bits(mesh.position(v), before[i])) << "boundary vertex " << v.idx() << " moved";
        }
        ++i;
    }
    EXPECT_EQ(r->fixed_vertices, boundary);
    EXPECT_EQ(r->free_vertices, mesh.vertex_count() - boundary);
}

INSTANTIATE_TEST_SUITE_P(SmoothingStart, OptimizeUntangle, ::testing::Bool(),
                         [](const ::testing::TestParamInfo<bool>& info) { return info.param ? "WithSmoothingStart" : "FromTheInput"; });

// ---- shape optimisation ----

TEST(OptimizeShape, PillowedBallBeatsTheInputAndLaplacianSmoothing) {
    const HexMesh input = cases::pillowed_ball(10, 0.3);
    const VertexConstraints constraints = fixed_boundary(input);

    HexMesh laplacian = input;
    SmoothOptions so;
    so.method = SmoothMethod::laplacian;
    ASSERT_TRUE(smooth(laplacian, constraints, so));
    const double laplacian_min = min_scaled_jacobian(laplacian);

    HexMesh mesh = input;
    auto r = optimize(mesh, constraints);
    ASSERT_TRUE(r) << r.error().message;
    EXPECT_EQ(cases::inverted_hex_count(mesh), 0u);
    EXPECT_TRUE(all_finite(mesh));
    const double min_before = min_scaled_jacobian(input), min_after = min_scaled_jacobian(mesh);
    EXPECT_GE(min_after, min_before);
    EXPECT_GE(min_after, laplacian_min);
    EXPECT_GT(mean_scaled_jacobian(mesh), mean_scaled_jacobian(input));
    expect_measures_equal(r->before, measure_hex_quality(input), "before");
    expect_measures_equal(r->after, measure_hex_quality(mesh), "after");
    EXPECT_NEAR(r->before.min_scaled_jacobian, min_before, 1e-12);
    EXPECT_NEAR(r->after.min_scaled_jacobian, min_after, 1e-12);
    EXPECT_EQ(r->optimized_cells, mesh.cell_count());
    EXPECT_TRUE(std::isfinite(r->objective_after));
}

class OptimizeScale : public ::testing::TestWithParam<double> {};

// What does hold at any scale: the scaled mesh is untangled just the same and keeps a valid,
// improved minimum.
TEST_P(OptimizeScale, ScaledMeshIsUntangledAndImproved) {
    HexMesh input = cases::pillowed_ball(8, 0.3);
    scale_mesh(input, GetParam());
    HexMesh mesh = input;
    auto r = optimize(mesh, fixed_boundary(mesh));
    ASSERT_TRUE(r) << r.error().message;
    EXPECT_EQ(cases::inverted_hex_count(mesh), 0u);
    EXPECT_GE(min_scaled_jacobian(mesh), min_scaled_jacobian(input));
    EXPECT_GT(mean_scaled_jacobian(mesh), mean_scaled_jacobian(input));
    EXPECT_TRUE(all_finite(mesh));
}

// Regression (found by this test): the solver variables were raw coordinates, so the L-BFGS
// first step and its absolute tolerances changed with the mesh's units (x1000 ended at min 0.559
// against 0.550, and at 0.071 without the smoothing start and polish). They are now in units of
// the mean edge length.
TEST_P(OptimizeScale, ScaledMeshGivesTheSameQuality) {
    const HexMesh input = cases::pillowed_ball(8, 0.3);
    OptimizeOptions options;
    options.threads = 1;  // one thread: the same summation order in every run
    HexMesh reference = input;
    auto r0 = optimize(reference, fixed_boundary(reference), options);
    ASSERT_TRUE(r0) << r0.error().message;

    HexMesh scaled = input;
    scale_mesh(scaled, GetParam());
    auto r1 = optimize(scaled, fixed_boundary(scaled), options);
    ASSERT_TRUE(r1) << r1.error().message;
    EXPECT_EQ(cases::inverted_hex_count(scaled), cases::inverted_hex_count(reference));
    EXPECT_NEAR(min_scaled_jacobian(scaled), min_scaled_jacobian(reference), 1e-6);
    EXPECT_NEAR(mean_scaled_jacobian(scaled), mean_scaled_jacobian(reference), 1e-6);
}

INSTANTIATE_TEST_SUITE_P(Factors, OptimizeScale, ::testing::Values(1000.0, 1e-3), [](const ::testing::TestParamInfo<double>& info) {
    return info.param > 1.0 ? "Times1000" : "TimesOneThousandth";
});

// ---- solvers and objectives ----

struct SolverCase {
    const char* name;
    SolverKind solver;
    TrustRegionLinearSolver linear_solver;
};

class OptimizeSolvers : public ::testing::TestWithParam<SolverCase> {};

TEST_P(OptimizeSolvers, UntangleASmallGrid) {
    HexMesh mesh = cases::perturbed_grid(6, 0.45);
    ASSERT_GT(cases::inverted_hex_count(mesh), 0u);
    OptimizeOptions options;
    options.solver = GetParam().solver;
    options.linear_solver = GetParam().linear_solver;
    options.smoothing_start = false;  // the solver, not the smoother, must untangle
    auto r = untangle(mesh, fixed_boundary(mesh), options);
    ASSERT_TRUE(r) << r.error().message;
    EXPECT_EQ(cases::inverted_hex_count(mesh), 0u);
    EXPECT_TRUE(r->still_inverted.empty());
    EXPECT_GT(r->untangle_rounds, 0);
    EXPECT_TRUE(all_finite(mesh));
}

TEST_P(OptimizeSolvers, OptimizeASmallBall) {
    const HexMesh input = cases::pillowed_ball(8, 0.3);
    HexMesh mesh = input;
    OptimizeOptions options;
    options.solver = GetParam().solver;
    options.linear_solver = GetParam().linear_solver;
    // Trust-region steps are far dearer than L-BFGS iterations: fewer keep this test short.
    options.max_iterations = 60;
    options.polish_iterations = 20;
    auto r = optimize(mesh, fixed_boundary(mesh), options);
    ASSERT_TRUE(r) << r.error().message;
    EXPECT_EQ(cases::inverted_hex_count(mesh), 0u);
    EXPECT_GE(min_scaled_jacobian(mesh), min_scaled_jacobian(input));
    EXPECT_GT(mean_scaled_jacobian(mesh), mean_scaled_jacobian(input));
}

INSTANTIATE_TEST_SUITE_P(
    Kinds, OptimizeSolvers,
    ::testing::Values(SolverCase{"lbfgs", SolverKind::lbfgs, TrustRegionLinearSolver::sparse_cholesky},
                      SolverCase{"trust_region_cholesky", SolverKind::trust_region, TrustRegionLinearSolver::sparse_cholesky},
                      SolverCase{"trust_region_cg", SolverKind::trust_region, TrustRegionLinearSolver::conjugate_gradients}),
    [](const ::testing::TestParamInfo<SolverCase>& info) { return std::string(info.param.name); });

class OptimizeObjectives : public ::testing::TestWithParam<ShapeObjective> {};

TEST_P(OptimizeObjectives, UntangleAndImprove) {
    const HexMesh input = cases::perturbed_grid(6, 0.45);
    ASSERT_GT(cases::inverted_hex_count(input), 0u);
    HexMesh mesh = input;
    OptimizeOptions options;
    options.objective = GetParam();
    options.smoothing_start = false;  // untangled by this objective's schedule, not the smoother
    auto r = optimize(mesh, fixed_boundary(mesh), options);
    ASSERT_TRUE(r) << r.error().message;
    EXPECT_EQ(cases::inverted_hex_count(mesh), 0u);
    EXPECT_GT(r->untangle_rounds, 0);
    // With the box fixed, the regular grid is the optimum of every shape objective.
    EXPECT_GT(min_scaled_jacobian(mesh), 0.99);
    EXPECT_GT(mean_scaled_jacobian(mesh), mean_scaled_jacobian(input));
    EXPECT_TRUE(all_finite(mesh));
}

INSTANTIATE_TEST_SUITE_P(Kinds, OptimizeObjectives,
                         ::testing::Values(ShapeObjective::mean_ratio, ShapeObjective::condition, ShapeObjective::scaled_jacobian),
                         [](const ::testing::TestParamInfo<ShapeObjective>& info) {
                             switch (info.param) {
                                 case ShapeObjective::mean_ratio:
                                     return std::string("mean_ratio");
                                 case ShapeObjective::condition:
                                     return std::string("condition");
                                 case ShapeObjective::scaled_jacobian:
                                     return std::string("scaled_jacobian");
                             }
                             return std::string("unknown");
                         });

TEST(OptimizeObjectives, EachObjectiveGivesItsOwnResult) {
    // The option reaches the solver: the three shape objectives have different minimisers. (Not
    // on a perturbed grid, whose fixed box makes the regular grid the optimum of all three.)
    const HexMesh input = cases::pillowed_ball(8, 0.3);
    std::vector<std::vector<Vec3>> results;
    for (ShapeObjective objective : {ShapeObjective::mean_ratio, ShapeObjective::condition, ShapeObjective::scaled_jacobian}) {
        HexMesh mesh = input;
        OptimizeOptions options;
        options.objective = objective;
        options.polish_iterations = 0;
        auto r = optimize(mesh, fixed_boundary(mesh), options);
        ASSERT_TRUE(r) << r.error().message;
        EXPECT_GT(r->iterations, 0);
        results.push_back(positions(mesh));
    }
    auto differ = [](const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
        double m = 0.0;
        for (std::size_t i = 0; i < a.size(); ++i) m = std::max(m, length(a[i] - b[i]));
        return m;
    };
    EXPECT_GT(differ(results[0], results[1]), 1e-4);
    EXPECT_GT(differ(results[0], results[2]), 1e-4);
    EXPECT_GT(differ(results[1], results[2]), 1e-4);
}

TEST(OptimizeObjectives, KnuppAndOwnSizeUntangle) {
    for (UntangleObjective objective : {UntangleObjective::knupp, UntangleObjective::own_size}) {
        HexMesh mesh = cases::perturbed_grid(6, 0.45);
        ASSERT_GT(cases::inverted_hex_count(mesh), 0u);
        OptimizeOptions options;
        options.untangle_objective = objective;
        options.smoothing_start = false;
        auto r = untangle(mesh, fixed_boundary(mesh), options);
        ASSERT_TRUE(r) << r.error().message;
        const char* name = objective == UntangleObjective::knupp ? "knupp" : "own size";
        EXPECT_EQ(cases::inverted_hex_count(mesh), 0u) << name;
        EXPECT_TRUE(r->still_inverted.empty()) << name;
        EXPECT_TRUE(all_finite(mesh)) << name;
    }
}

// The fixture: 145 hexes of 3torus.off meshed at 120k (cells of 0.0275) around one left inverted
// with edges of 0.0017 to 0.02 by the surface pipeline, and constraints holding every node but
// those of the hexes around it (its nodes' hexes) and, with `all_free`, every node free.
struct CrushedHex {
    HexMesh mesh;
    VertexConstraints constraints;
    std::vector<Vertex> held;
};

CrushedHex crushed_hex(bool all_free = false) {
    auto data = read_volume(std::string(HEXSHEET_TEST_DATA_DIR) + "/crushed_hex.vtk");
    EXPECT_TRUE(data) << data.error().message;
    auto imported = to_mesh(*data);
    EXPECT_TRUE(imported) << imported.error().message;
    HexMesh mesh = std::move(imported->mesh);
    const std::vector<Cell> inverted = inverted_cells(mesh);
    EXPECT_EQ(inverted.size(), 1u);
    std::set<std::int32_t> region;
    for (Vertex v : mesh.cell_vertices(inverted.at(0)))
        for (Cell c : mesh.vertex_cells(v)) region.insert(c.idx());
    ConstraintOptions hold;
    hold.boundary = BoundaryMode::free;
    hold.fixed_property.clear();
    std::set<std::int32_t> held;
    if (!all_free)
        for (Cell c : mesh.cells())
            if (!region.count(c.idx()))
                for (Vertex v : mesh.cell_vertices(c)) held.insert(v.idx());
    for (std::int32_t v : held) hold.fixed.push_back(Vertex(v));
    VertexConstraints constraints = make_constraints(mesh, hold).value();
    return {std::move(mesh), std::move(constraints), hold.fixed};
}

TEST(OptimizeObjectives, OwnSizeUntanglerPushesACrushedHexApart) {
    // With the determinants regularised in the mesh's length scale the untangler keeps its input
    // here, even with every node free (collapsing is downhill for an inverted corner: see
    // hex_terms_test); with each corner's regularised in its own size, the nodes of the hexes
    // around it are enough.
    OptimizeOptions options;
    options.smoothing_start = false;
    options.threads = 1;
    {
        CrushedHex free = crushed_hex(true);
        auto r = untangle(free.mesh, free.constraints, options);
        ASSERT_TRUE(r) << r.error().message;
        EXPECT_EQ(cases::inverted_hex_count(free.mesh), 1u) << "the fixture no longer shows the regularised untangler's failure";
    }
    CrushedHex c = crushed_hex();
    ASSERT_LT(c.held.size(), c.mesh.vertex_count());
    options.untangle_objective = UntangleObjective::own_size;
    const std::vector<Vec3> before = positions(c.mesh);
    auto r = untangle(c.mesh, c.constraints, options);
    ASSERT_TRUE(r) << r.error().message;
    EXPECT_EQ(cases::inverted_hex_count(c.mesh), 0u);
    for (Vertex v : c.held) EXPECT_EQ(c.mesh.position(v), before[static_cast<std::size_t>(v.idx())]);
}

TEST(OptimizeObjectives, OwnSizeUntanglingThenShapeKeepsTheCrushedHexValid) {
    // optimize(): the shape phase after the own-size untangling, with both solvers (the trust
    // region's residuals go through AutoDiff of the templated term).
    for (SolverKind solver : {SolverKind::lbfgs, SolverKind::trust_region}) {
        CrushedHex c = crushed_hex();
        OptimizeOptions options;
        options.threads = 1;
        options.solver = solver;
        options.untangle_objective = UntangleObjective::own_size;
        auto r = optimize(c.mesh, c.constraints, options);
        ASSERT_TRUE(r) << r.error().message;
        EXPECT_EQ(cases::inverted_hex_count(c.mesh), 0u) << (solver == SolverKind::lbfgs ? "lbfgs" : "trust region");
        EXPECT_GT(r->after.min_scaled_jacobian, 0.0);
        EXPECT_TRUE(all_finite(c.mesh));
    }
}

// ---- constraints ----

// Interior vertices of a perturbed grid: every third one is held.
std::vector<Vertex> every_third_interior(const HexMesh& mesh) {
    std::vector<Vertex> out;
    std::size_t k = 0;
    for (Vertex v : mesh.vertices())
        if (!mesh.is_boundary(v) && k++ % 3 == 0) out.push_back(v);
    return out;
}

void expect_only_free_vertices_moved(const HexMesh& mesh, const std::vector<Vec3>& before, const std::set<int>& held) {
    std::size_t i = 0, moved = 0;
    for (Vertex v : mesh.vertices()) {
        const bool fixed = mesh.is_boundary(v) || held.count(v.idx()) > 0;
        if (fixed) {
            EXPECT_TRUE(same_bits(mesh.position(v), before[i])) << "held vertex " << v.idx() << " moved";
        } else if (!same_bits(mesh.position(v), before[i])) {
            ++moved;
        }
        ++i;
    }
    EXPECT_GT(moved, 0u) << "the free vertices should have moved";
}

TEST(OptimizeFixed, ListedVerticesNeverMove) {
    HexMesh mesh = cases::perturbed_grid(6, 0.3);
    const std::vector<Vec3> before = positions(mesh);
    ConstraintOptions co;
    co.fixed = every_third_interior(mesh);
    ASSERT_FALSE(co.fixed.empty());
    const VertexConstraints constraints = make_constraints(mesh, co).value();
    auto r = optimize(mesh, constraints);
    ASSERT_TRUE(r) << r.error().message;
    std::set<int> held;
    for (Vertex v : co.fixed) held.insert(v.idx());
    expect_only_free_vertices_moved(mesh, before, held);
    std::size_t boundary = 0;
    for (Vertex v : mesh.vertices()) boundary += mesh.is_boundary(v) ? 1 : 0;
    EXPECT_EQ(r->fixed_vertices, boundary + held.size());
    EXPECT_EQ(cases::inverted_hex_count(mesh), 0u);
}

TEST(OptimizeFixed, VerticesWithTheFixedPropertyNeverMove) {
    HexMesh mesh = cases::perturbed_grid(6, 0.3);
    const std::vector<Vec3> before = positions(mesh);
    auto fixed = mesh.add_property<Vertex, int>("fixed", 0);
    std::set<int> held;
    for (Vertex v : every_third_interior(mesh)) {
        fixed[v] = 1;
        held.insert(v.idx());
    }
    const VertexConstraints constraints = make_constraints(mesh, {}).value();
    auto r = optimize(mesh, constraints);
    ASSERT_TRUE(r) << r.error().message;
    expect_only_free_vertices_moved(mesh, before, held);
    EXPECT_EQ(cases::inverted_hex_count(mesh), 0u);
}

TEST(OptimizeSliding, BoundaryStaysOnTheSurfaceAndDoesBetterThanFixed) {
    const HexMesh input = cases::pillowed_ball(10, 0.2);
    const cases::TriangleArrays sphere = cases::icosphere(4, cases::pillowed_ball_radius);
    auto surface = TriangleSurface::from_triangles(sphere.points, sphere.triangles);
    ASSERT_TRUE(surface) << surface.error().message;

    HexMesh fixed_mesh = input;
    auto fixed_run = optimize(fixed_mesh, fixed_boundary(fixed_mesh));
    ASSERT_TRUE(fixed_run) << fixed_run.error().message;

    HexMesh mesh = input;
    ConstraintOptions co;
    co.boundary = BoundaryMode::surface;
    co.surface = &*surface;
    co.feature_angle_degrees = 0.0;
    const VertexConstraints constraints = make_constraints(mesh, co).value();
    auto r = optimize(mesh, constraints);
    ASSERT_TRUE(r) << r.error().message;
    std::size_t boundary = 0;
    double farthest = 0.0;
    for (Vertex v : mesh.vertices()) {
        if (!mesh.is_boundary(v)) continue;
        ++boundary;
        farthest = std::max(farthest, surface->closest(mesh.position(v)).distance);
    }
    EXPECT_LT(farthest, 1e-9) << "a boundary vertex left the surface";
    EXPECT_EQ(r->surface_vertices, boundary);
    EXPECT_EQ(r->fixed_vertices, 0u);
    EXPECT_EQ(cases::inverted_hex_count(mesh), 0u);
    EXPECT_TRUE(all_finite(mesh));
    EXPECT_GT(min_scaled_jacobian(mesh), min_scaled_jacobian(fixed_mesh));
}

// ---- local mode ----

TEST(OptimizeLocal, OnlyTheBadRegionMoves) {
    const int n = 8;
    HexMesh mesh = make_grid(n, n, n);
    const double h = 1.0 / n;
    // One interior vertex pushed far along a diagonal: the hexes around it get poor.
    const Vertex pushed(4 + (n + 1) * (4 + (n + 1) * 4));
    mesh.set_position(pushed, mesh.position(pushed) + Vec3{0.45 * h, 0.45 * h, 0.3 * h});
    const double threshold = 0.3;
    std::set<int> bad;
    for (Cell c : mesh.cells())
        if (hex_jacobian(mesh.cell_points(c)) <= 0.0 || hex_scaled_jacobian(mesh.cell_points(c)) < threshold) bad.insert(c.idx());
    ASSERT_FALSE(bad.empty());
    ASSERT_LE(bad.size(), 8u);
    // The region: the bad hexes and one ring of hexes sharing a vertex with them (the widest
    // reading of "a ring"); only vertices of region hexes may move.
    std::set<int> may_move;
    for (int c : bad)
        for (Vertex v : mesh.cell_vertices(Cell(c)))
            for (Cell n1 : mesh.vertex_cells(v))
                for (Vertex w : mesh.cell_vertices(n1)) may_move.insert(w.idx());
    ASSERT_LT(may_move.size(), mesh.vertex_count() / 2);

    const std::vector<Vec3> before = positions(mesh);
    double bad_min_before = std::numeric_limits<double>::infinity();
    for (int c : bad) bad_min_before = std::min(bad_min_before, hex_scaled_jacobian(mesh.cell_points(Cell(c))));

    OptimizeOptions options;
    options.local_threshold = threshold;
    options.rings = 1;
    auto r = optimize(mesh, fixed_boundary(mesh), options);
    ASSERT_TRUE(r) << r.error().message;
    std::size_t i = 0, moved = 0;
    for (Vertex v : mesh.vertices()) {
        const bool same = same_bits(mesh.position(v), before[i++]);
        if (!may_move.count(v.idx())) {
            EXPECT_TRUE(same) << "vertex " << v.idx() << " is far from the bad hexes but moved";
        } else if (!same) {
            ++moved;
        }
    }
    EXPECT_GT(moved, 0u);
    EXPECT_LT(r->optimized_cells, mesh.cell_count());
    double bad_min_after = std::numeric_limits<double>::infinity();
    for (int c : bad) bad_min_after = std::min(bad_min_after, hex_scaled_jacobian(mesh.cell_points(Cell(c))));
    EXPECT_GT(bad_min_after, bad_min_before);
    EXPECT_GT(bad_min_after, threshold);
    EXPECT_EQ(cases::inverted_hex_count(mesh), 0u);
}

TEST(OptimizeLocal, OnlyAroundTheGivenHexes) {
    // Two interior vertices pushed; the given hexes are those around the first one only, no
    // threshold, no ring: only their vertices move, and the second distortion stays.
    const int n = 8;
    HexMesh mesh = make_grid(n, n, n);
    const double h = 1.0 / n;
    auto vertex_at = [n](int i, int j, int k) { return Vertex(i + (n + 1) * (j + (n + 1) * k)); };
    const Vertex first = vertex_at(2, 2, 2), second = vertex_at(6, 6, 6);
    mesh.set_position(first, mesh.position(first) + Vec3{0.4 * h, 0.3 * h, 0.2 * h});
    mesh.set_position(second, mesh.position(second) + Vec3{0.4 * h, 0.3 * h, 0.2 * h});
    OptimizeOptions options;
    options.local_cells.assign(mesh.vertex_cells(first).begin(), mesh.vertex_cells(first).end());
    ASSERT_EQ(options.local_cells.size(), 8u);
    options.local_cells.push_back(Cell(100000));  // not live: ignored
    options.rings = 0;
    std::set<int> may_move;
    for (Cell c : mesh.vertex_cells(first))
        for (Vertex w : mesh.cell_vertices(c)) may_move.insert(w.idx());
    const std::vector<Vec3> before = positions(mesh);
    auto r = optimize(mesh, fixed_boundary(mesh), options);
    ASSERT_TRUE(r) << r.error().message;
    std::size_t i = 0;
    for (Vertex v : mesh.vertices()) {
        if (!may_move.count(v.idx())) {
            EXPECT_TRUE(same_bits(mesh.position(v), before[i])) << "vertex " << v.idx() << " moved";
        }
        ++i;
    }
    EXPECT_FALSE(same_bits(mesh.position(first), before[static_cast<std::size_t>(first.idx())]));
    EXPECT_TRUE(same_bits(mesh.position(second), before[static_cast<std::size_t>(second.idx())]));
    EXPECT_EQ(r->optimized_cells, 64u);  // every hex touching one of the 27 vertices that move
}

// ---- never worse ----

TEST(OptimizeNeverWorse, RegularGridStaysPut) {
    HexMesh mesh = make_grid(4, 4, 4);
    const std::vector<Vec3> before = positions(mesh);
    auto r = optimize(mesh, fixed_boundary(mesh));
    ASSERT_TRUE(r) << r.error().message;
    EXPECT_NEAR(min_scaled_jacobian(mesh), 1.0, 1e-12);
    EXPECT_LE(largest_move(mesh, before), 1e-9);
    EXPECT_EQ(r->after.inverted, 0u);
}

TEST(OptimizeNeverWorse, RegularGridWithAFreeBoundaryStaysACube) {
    // Every vertex free: the objective is invariant under similarity, so the grid may not
    // drift far, and must stay perfect.
    HexMesh mesh = make_grid(3, 3, 3);
    ConstraintOptions co;
    co.boundary = BoundaryMode::free;
    auto r = optimize(mesh, make_constraints(mesh, co).value());
    ASSERT_TRUE(r) << r.error().message;
    EXPECT_NEAR(min_scaled_jacobian(mesh), 1.0, 1e-9);
}

HexMesh single_hex() {
    HexMesh mesh;
    const std::array<Vec3, 8> p{Vec3{0, 0, 0}, Vec3{1, 0, 0}, Vec3{1, 1, 0}, Vec3{0, 1, 0},
                                Vec3{0, 0, 1}, Vec3{1, 0, 1}, Vec3{1, 1, 1}, Vec3{0, 1, 1}};
    std::array<Vertex, 8> v;
    for (std::size_t k = 0; k < 8; ++k) v[k] = mesh.add_vertex(p[k]);
    mesh.add_cell(v);
    return mesh;
}

TEST(OptimizeNeverWorse, ImmovableInvertedHexIsNothingToDo) {
    HexMesh mesh = single_hex();
    mesh.set_position(Vertex(6), Vec3{0.3, 0.3, 0.3});  // corner 6 pushed through the centre
    ASSERT_LE(hex_jacobian(mesh.cell_points(Cell(0))), 0.0);
    const std::vector<Vec3> before = positions(mesh);
    ConstraintOptions co;
    co.boundary = BoundaryMode::free;
    for (Vertex v : mesh.vertices()) co.fixed.push_back(v);
    const VertexConstraints constraints = make_constraints(mesh, co).value();
    for (bool shape : {false, true}) {
        SCOPED_TRACE(shape ? "optimize" : "untangle");
        auto r = shape ? optimize(mesh, constraints) : untangle(mesh, constraints);
        ASSERT_TRUE(r) << r.error().message;
        EXPECT_EQ(r->termination, "nothing to do");
        ASSERT_EQ(r->still_inverted.size(), 1u);
        EXPECT_EQ(r->still_inverted[0], Cell(0));
        EXPECT_EQ(r->before.inverted, 1u);
        EXPECT_EQ(r->after.inverted, 1u);
        EXPECT_EQ(r->fixed_vertices, 8u);
        for (std::size_t k = 0; k < 8; ++k) EXPECT_TRUE(same_bits(mesh.position(Vertex(static_cast<int>(k))), before[k]));
    }
}

TEST(OptimizeNeverWorse, InvertedHexWithOneFreeCornerIsUntangled) {
    // The same hex with only the pushed corner free: moving it back out is possible.
    HexMesh mesh = single_hex();
    mesh.set_position(Vertex(6), Vec3{0.3, 0.3, 0.3});
    ConstraintOptions co;
    co.boundary = BoundaryMode::free;
    for (Vertex v : mesh.vertices())
        if (v != Vertex(6)) co.fixed.push_back(v);
    auto r = optimize(mesh, make_constraints(mesh, co).value());
    ASSERT_TRUE(r) << r.error().message;
    EXPECT_TRUE(r->still_inverted.empty());
    EXPECT_GT(hex_jacobian(mesh.cell_points(Cell(0))), 0.0);
    // The best place for the only free corner of a unit cube is the cube's own corner.
    EXPECT_LT(length(mesh.position(Vertex(6)) - Vec3{1, 1, 1}), 1e-3);
}

// ---- targets ----

TEST(OptimizeTargets, WrongSizeOrSingularTargetsThrow) {
    HexMesh mesh = cases::perturbed_grid(3, 0.3);
    const VertexConstraints constraints = fixed_boundary(mesh);
    const std::vector<Vec3> before = positions(mesh);
    OptimizeOptions options;
    options.targets.assign(mesh.cell_slots() - 1, {1, 0, 0, 0, 1, 0, 0, 0, 1});
    EXPECT_THROW((void)optimize(mesh, constraints, options), std::invalid_argument);
    options.targets.assign(mesh.cell_slots() + 1, {1, 0, 0, 0, 1, 0, 0, 0, 1});
    EXPECT_THROW((void)optimize(mesh, constraints, options), std::invalid_argument);
    options.targets.assign(mesh.cell_slots(), {1, 0, 0, 0, 1, 0, 0, 0, 1});
    options.targets[5] = {1, 0, 0, 0, 0, 0, 0, 0, 1};
    EXPECT_THROW((void)optimize(mesh, constraints, options), std::invalid_argument);
    options.targets[5] = {-1, 0, 0, 0, 1, 0, 0, 0, 1};  // left-handed: every corner would look inverted
    EXPECT_THROW((void)optimize(mesh, constraints, options), std::invalid_argument);
    // Checked up front, even when nothing would move.
    HexMesh held = cases::perturbed_grid(2, 0.0);
    OptimizeOptions wrong;
    wrong.targets.assign(held.cell_slots() + 3, {1, 0, 0, 0, 1, 0, 0, 0, 1});
    const VertexConstraints all_fixed = fixed_boundary(held);
    EXPECT_THROW((void)optimize(held, all_fixed, wrong), std::invalid_argument);
    EXPECT_EQ(largest_move(mesh, before), 0.0) << "a refused run leaves the mesh alone";
}

TEST(OptimizeTargets, IdentityTargetsGiveTheSameResultAsNone) {
    const HexMesh input = cases::perturbed_grid(5, 0.3);
    OptimizeOptions options;
    options.threads = 1;
    HexMesh plain = input;
    ASSERT_TRUE(optimize(plain, fixed_boundary(plain), options));
    HexMesh targeted = input;
    options.targets.assign(targeted.cell_slots(), {1, 0, 0, 0, 1, 0, 0, 0, 1});
    ASSERT_TRUE(optimize(targeted, fixed_boundary(targeted), options));
    EXPECT_LE(largest_move(targeted, positions(plain)), 1e-12);
}

// A free single hex whose target is the 2 x 1 x 1 box: the optimum is that box (up to a
// similarity, which the shape terms cannot see), so its x edges end twice as long as its y and
// z edges. Started from a sheared hex so the result is a real improvement of the scaled Jacobian.
//
// Regression (found by this test): the same W was applied to every corner in that corner's own
// column order, so W = diag(2, 1, 1) asked half the corners for long x edges and half for long y
// edges (the run ended at x/y = 1.069, x/z = 1.309). Each corner now uses P_t^T W^-1.
TEST(OptimizeTargets, StretchedTargetStretchesAFreeHex) {
    HexMesh mesh = single_hex();
    mesh.set_position(Vertex(6), Vec3{1.2, 1.1, 0.9});
    mesh.set_position(Vertex(4), Vec3{0.1, -0.1, 1.0});
    ConstraintOptions co;
    co.boundary = BoundaryMode::free;
    OptimizeOptions options;
    options.targets.assign(mesh.cell_slots(), {2, 0, 0, 0, 1, 0, 0, 0, 1});
    auto r = optimize(mesh, make_constraints(mesh, co).value(), options);
    ASSERT_TRUE(r) << r.error().message;
    auto edge = [&](int a, int b) { return length(mesh.position(Vertex(a)) - mesh.position(Vertex(b))); };
    const double x_edges = (edge(0, 1) + edge(3, 2) + edge(4, 5) + edge(7, 6)) / 4.0;
    const double y_edges = (edge(0, 3) + edge(1, 2) + edge(4, 7) + edge(5, 6)) / 4.0;
    const double z_edges = (edge(0, 4) + edge(1, 5) + edge(2, 6) + edge(3, 7)) / 4.0;
    EXPECT_NEAR(x_edges / y_edges, 2.0, 0.02);
    EXPECT_NEAR(x_edges / z_edges, 2.0, 0.02);
    EXPECT_NEAR(min_scaled_jacobian(mesh), 1.0, 1e-3);
}

// ---- errors ----

TEST(OptimizeErrors, ConstraintsForAnotherMesh) {
    HexMesh mesh = make_grid(3, 3, 3);
    const HexMesh other = make_grid(2, 2, 2);
    const VertexConstraints constraints = fixed_boundary(other);
    auto r = optimize(mesh, constraints);
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().code, ErrorCode::invalid);
    auto u = untangle(mesh, constraints);
    ASSERT_FALSE(u);
    EXPECT_EQ(u.error().code, ErrorCode::invalid);
}

TEST(OptimizeErrors, NonFiniteCoordinate) {
    HexMesh mesh = make_grid(3, 3, 3);
    const VertexConstraints constraints = fixed_boundary(mesh);
    const Vertex v(5);
    mesh.set_position(v, Vec3{std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0});
    const std::vector<Vec3> before = positions(mesh);
    auto r = optimize(mesh, constraints);
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().code, ErrorCode::invalid);
    EXPECT_NE(r.error().message.find("5"), std::string::npos) << r.error().message;
    std::size_t i = 0;
    for (Vertex w : mesh.vertices()) {
        if (w != v) {
            EXPECT_TRUE(same_bits(mesh.position(w), before[i]));
        }
        ++i;
    }
    mesh.set_position(v, Vec3{0.0, std::numeric_limits<double>::infinity(), 0.0});
    EXPECT_FALSE(untangle(mesh, constraints));
}

TEST(OptimizeErrors, EmptyMesh) {
    HexMesh mesh;
    const VertexConstraints constraints = make_constraints(mesh, {}).value();
    auto r = optimize(mesh, constraints);
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().code, ErrorCode::invalid);
    EXPECT_FALSE(untangle(mesh, constraints));
}

// ---- report ----

// The number after `label` in `text`, then the one after the following "->".
std::pair<double, double> before_after(const std::string& text, const std::string& label) {
    const std::size_t at = text.find(label);
    if (at == std::string::npos) return {std::nan(""), std::nan("")};
    std::istringstream in(text.substr(at + label.size()));
    double a = std::nan(""), b = std::nan("");
    std::string arrow;
    in >> a >> arrow >> b;
    if (arrow != "->") return {std::nan(""), std::nan("")};
    return {a, b};
}

TEST(OptimizeReport, BriefReportHasTheBeforeAndAfterNumbers) {
    HexMesh mesh = cases::perturbed_grid(5, 0.45);
    auto r = optimize(mesh, fixed_boundary(mesh));
    ASSERT_TRUE(r) << r.error().message;
    ASSERT_GT(r->before.inverted, 0u);
    const std::string report = r->brief_report();
    const auto [inv_before, inv_after] = before_after(report, "inverted ");
    EXPECT_EQ(inv_before, static_cast<double>(r->before.inverted)) << report;
    EXPECT_EQ(inv_after, static_cast<double>(r->after.inverted)) << report;
    const auto [min_before, min_after] = before_after(report, "min scaled Jacobian ");
    EXPECT_NEAR(min_before, r->before.min_scaled_jacobian, 1e-3 * std::fabs(r->before.min_scaled_jacobian)) << report;
    EXPECT_NEAR(min_after, r->after.min_scaled_jacobian, 1e-3 * std::fabs(r->after.min_scaled_jacobian)) << report;
    const auto [mean_before, mean_after] = before_after(report, "mean ");
    EXPECT_NEAR(mean_before, r->before.mean_scaled_jacobian, 1e-3 * std::fabs(r->before.mean_scaled_jacobian)) << report;
    EXPECT_NEAR(mean_after, r->after.mean_scaled_jacobian, 1e-3 * std::fabs(r->after.mean_scaled_jacobian)) << report;
    EXPECT_NE(report.find(r->termination), std::string::npos) << report;
}

}  // namespace
}  // namespace hexsheet
