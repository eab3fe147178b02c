// The tether: springs from sliding surface vertices to their anchors, as extra terms of the
// objective (libopt/src/hex_objective.h). What they do to the pipeline is measured in
// docs/benchmarks.md (bunny00: Hausdorff 5.5 % -> 2.1 %).
#include <gtest/gtest.h>

#include <cmath>

#include "hex_objective.h"
#include "hexsheet/hex/grid.h"
#include "hexsheet/opt/optimize.h"
#include "hexsheet/opt/vertex_constraints.h"

namespace hexsheet {
namespace {

TEST(Tether, SpringsAddWeightTimesSquaredDistanceInEdgeLengths) {
    // A 2x2x2 grid of unit cubes: every mean-ratio term is 1, so the mean is 1.
    const HexMesh mesh = make_grid(2, 2, 2, {0, 0, 0}, {2, 2, 2});
    std::vector<Vertex> movable(mesh.vertices().begin(), mesh.vertices().end());
    opt_detail::HexObjective objective(mesh, std::vector<Cell>(mesh.cells().begin(), mesh.cells().end()), movable, {}, 1);
    ASSERT_DOUBLE_EQ(objective.length_scale(), 1.0);
    const std::vector<double> x = objective.variables();
    opt_detail::TermSettings terms;
    EXPECT_NEAR(objective.evaluate(x.data(), nullptr, terms), 1.0, 1e-12);
    // Two anchors: one 0.5 away along x, one (0.3, 0.4, 0) away (distance 0.5); the rest none.
    std::vector<Vec3> anchors(movable.size(), Vec3{std::nan(""), 0, 0});
    anchors[0] = mesh.position(movable[0]) + Vec3{0.5, 0, 0};
    anchors[5] = mesh.position(movable[5]) + Vec3{0.3, 0.4, 0};
    objective.set_anchors(anchors, 2.0);
    // 8 hexes x 9 terms = 72 terms; each spring adds 2 x 0.25 to the sum.
    EXPECT_NEAR(objective.evaluate(x.data(), nullptr, terms), 1.0 + (2.0 * 0.25 + 2.0 * 0.25) / 72.0, 1e-12);
    // The gradient of the springs, by central differences of the whole objective.
    std::vector<double> g(x.size());
    objective.evaluate(x.data(), g.data(), terms);
    for (std::size_t k : {std::size_t{0}, std::size_t{1}, std::size_t{15}, std::size_t{16}}) {
        std::vector<double> plus = x, minus = x;
        plus[k] += 1e-6;
        minus[k] -= 1e-6;
        const double numeric = (objective.evaluate(plus.data(), nullptr, terms) - objective.evaluate(minus.data(), nullptr, terms)) / 2e-6;
        EXPECT_NEAR(g[k], numeric, 1e-6) << "variable " << k;
    }
    objective.set_anchors(anchors, 0.0);
    EXPECT_NEAR(objective.evaluate(x.data(), nullptr, terms), 1.0, 1e-12);
}

TEST(Tether, RefusesAMeshOfAnotherSizeAndNegativeWeights) {
    const HexMesh mesh = make_grid(2, 2, 2);
    auto c = make_constraints(mesh, ConstraintOptions{});
    ASSERT_TRUE(static_cast<bool>(c));
    EXPECT_THROW(c->tether_surface_vertices(mesh, -1.0), std::invalid_argument);
    EXPECT_THROW(c->tether_surface_vertices(make_grid(3, 3, 3), 1.0), std::invalid_argument);
    c->tether_surface_vertices(mesh, 2.0);
    EXPECT_EQ(c->tether_weight(), 2.0);
    EXPECT_EQ(c->anchor(Vertex(13)).x, mesh.position(Vertex(13)).x);
}

}  // namespace
}  // namespace hexsheet
