// OptimizeOptions::own_size: each hex judged in its own size, so the untangling's regularisation
// (an eps on determinants) treats a small hex like a large one. What it does to the pipeline on
// a refined background is measured in docs/benchmarks.md.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <vector>

#include "hex_objective.h"
#include "hexsheet/hex/mesh.h"
#include "hexsheet/hex/quality_hex.h"
#include "hexsheet/opt/optimize.h"
#include "hexsheet/opt/vertex_constraints.h"

namespace hexsheet {
namespace {

// A sheared cube of edge `edge` at `origin`: the same shape at every size.
void add_sheared_cube(HexMesh& mesh, Vec3 origin, double edge) {
    const std::array<Vec3, 8> unit = {Vec3{0, 0, 0}, Vec3{1, 0, 0}, Vec3{1, 1, 0}, Vec3{0, 1, 0},
                                      Vec3{0.3, 0.1, 1}, Vec3{1.3, 0.1, 1}, Vec3{1.3, 1.1, 1}, Vec3{0.3, 1.1, 1}};
    std::array<Vertex, 8> v;
    for (std::size_t k = 0; k < 8; ++k) v[k] = mesh.add_vertex(origin + unit[k] * edge);
    mesh.add_cell(v);
}

double mean_term(const HexMesh& mesh, bool own_size, double eps) {
    std::vector<Vertex> movable(mesh.vertices().begin(), mesh.vertices().end());
    opt_detail::HexObjective objective(mesh, std::vector<Cell>(mesh.cells().begin(), mesh.cells().end()), movable, {}, 1, own_size);
    const std::vector<double> x = objective.variables();
    return objective.evaluate(x.data(), nullptr, {opt_detail::TermKind::mean_ratio, eps, 0.0});
}

// With a large eps, a hex 27 times smaller than the mean has determinants far below eps: in the
// mesh's one unit its terms differ from a large hex's of the same shape; in its own size they
// are the same.
TEST(OwnSize, AHexOfTheSameShapeScoresTheSameAtAnySize) {
    HexMesh same, mixed;
    add_sheared_cube(same, {0, 0, 0}, 1.0);
    add_sheared_cube(same, {5, 0, 0}, 1.0);
    add_sheared_cube(mixed, {0, 0, 0}, 1.0);
    add_sheared_cube(mixed, {5, 0, 0}, 1.0 / 3.0);
    for (double eps : {1e-9, 0.05, 0.4}) {
        EXPECT_NEAR(mean_term(mixed, true, eps), mean_term(same, true, eps), 1e-12) << "eps " << eps;
        if (eps > 0.01) {
            EXPECT_GT(std::abs(mean_term(mixed, false, eps) - mean_term(same, false, eps)), 1e-3) << "eps " << eps;
        }
    }
    // The barrier (eps -> 0) is scale-free either way.
    EXPECT_NEAR(mean_term(mixed, false, 1e-9), mean_term(same, false, 1e-9), 1e-9);
}

TEST(OwnSize, GradientMatchesCentralDifferences) {
    HexMesh mesh;
    add_sheared_cube(mesh, {0, 0, 0}, 1.0);
    add_sheared_cube(mesh, {5, 0, 0}, 0.1);
    std::vector<Vertex> movable(mesh.vertices().begin(), mesh.vertices().end());
    opt_detail::HexObjective objective(mesh, std::vector<Cell>(mesh.cells().begin(), mesh.cells().end()), movable, {}, 1, true);
    const std::vector<double> x = objective.variables();
    const opt_detail::TermSettings terms{opt_detail::TermKind::mean_ratio, 0.2, 0.0};
    std::vector<double> g(x.size());
    objective.evaluate(x.data(), g.data(), terms);
    for (std::size_t k = 0; k < x.size(); k += 5) {
        std::vector<double> plus = x, minus = x;
        const double h = 1e-7;
        plus[k] += h;
        minus[k] -= h;
        const double numeric = (objective.evaluate(plus.data(), nullptr, terms) - objective.evaluate(minus.data(), nullptr, terms)) / (2 * h);
        EXPECT_NEAR(g[k], numeric, 1e-5 * (1.0 + std::abs(numeric))) << "variable " << k;
    }
}

// A hex crushed to a millionth of the others is judged at a hundredth of the mean edge
// (own_size_floor), not in its crushed size. With eps far above its determinants its terms go as
// |A|^2 / s^2 (A its Jacobian, s the size it is judged in), so its gradient is 1/0.01^2 = 1e4
// times the one in the mesh's unit; in its crushed size it would be about 1e12 times, too stiff
// for any line search.
TEST(OwnSize, ACrushedHexIsJudgedAtAHundredthOfTheMean) {
    HexMesh mesh;
    for (int i = 0; i < 3; ++i) add_sheared_cube(mesh, {3.0 * i, 0, 0}, 1.0);
    add_sheared_cube(mesh, {10, 0, 0}, 1e-6);
    std::vector<Vertex> movable(mesh.vertices().begin(), mesh.vertices().end());
    const std::vector<Cell> cells(mesh.cells().begin(), mesh.cells().end());
    const opt_detail::TermSettings terms{opt_detail::TermKind::mean_ratio, 0.05, 0.0};
    auto crushed_gradient = [&](bool own_size) {
        opt_detail::HexObjective objective(mesh, cells, movable, {}, 1, own_size);
        const std::vector<double> x = objective.variables();
        std::vector<double> g(x.size());
        objective.evaluate(x.data(), g.data(), terms);
        double sum = 0.0;
        for (std::size_t k = x.size() - 24; k < x.size(); ++k) sum += g[k] * g[k];  // its 8 vertices, added last
        return std::sqrt(sum);
    };
    const double plain = crushed_gradient(false), own = crushed_gradient(true);
    ASSERT_GT(plain, 0.0);
    EXPECT_NEAR(own / plain / (1.0 / (opt_detail::own_size_floor * opt_detail::own_size_floor)), 1.0, 1e-3);
}

// Untangling a small inverted hex beside large ones, one of them inverted too: each has a free
// corner pushed through the hex. The large hexes set the length scale and the first eps; in its
// own size the small hex must still be untangled, and keep its size. (One free corner cannot
// collapse a hex, so this passes without own_size as well: it checks that judging hexes in
// their own size leaves the untangling working; the pipeline's graded meshes are where it
// matters, docs/benchmarks.md.)
TEST(OwnSize, UntanglesASmallHexBesideLargeOnes) {
    HexMesh mesh;
    for (int i = 0; i < 6; ++i) add_sheared_cube(mesh, {3.0 * i, 0, 0}, 1.0);
    // One large hex inverted too (its free corner pushed through): the untangling starts with
    // an eps set by its determinants.
    const Vertex big_corner = mesh.cell_vertices(Cell(0))[6];
    mesh.set_position(big_corner, Vec3{0.5, 0.4, 0.3});
    ASSERT_LE(hex_scaled_jacobian(mesh.cell_points(Cell(0))), 0.0);
    std::array<Vertex, 8> v;
    const double h = 0.02;
    const std::array<Vec3, 8> unit = {Vec3{0, 0, 0}, Vec3{1, 0, 0}, Vec3{1, 1, 0}, Vec3{0, 1, 0},
                                      Vec3{0, 0, 1}, Vec3{1, 0, 1}, Vec3{1, 1, 1}, Vec3{0, 1, 1}};
    const Vec3 origin{30, 0, 0};
    for (std::size_t k = 0; k < 8; ++k) v[k] = mesh.add_vertex(origin + unit[k] * h);
    const Cell small = mesh.add_cell(v);
    mesh.set_position(v[6], origin + Vec3{0.2, 0.2, 0.2} * h);  // through the hex: inverted corners
    ASSERT_LE(hex_scaled_jacobian(mesh.cell_points(small)), 0.0);
    std::vector<Vertex> fixed;
    for (Vertex u : mesh.vertices())
        if (u != v[6] && u != big_corner) fixed.push_back(u);
    ConstraintOptions co;
    co.boundary = BoundaryMode::free;
    co.fixed = fixed;
    auto constraints = make_constraints(mesh, co);
    ASSERT_TRUE(constraints) << constraints.error().message;
    OptimizeOptions options;
    options.threads = 1;
    options.own_size = true;
    auto r = untangle(mesh, *constraints, options);
    ASSERT_TRUE(r) << r.error().message;
    EXPECT_GT(hex_scaled_jacobian(mesh.cell_points(Cell(0))), 0.0);
    EXPECT_GT(hex_scaled_jacobian(mesh.cell_points(small)), 0.0);
    EXPECT_LT(length(mesh.position(v[6]) - origin), 3.0 * h);
}

}  // namespace
}  // namespace hexsheet
