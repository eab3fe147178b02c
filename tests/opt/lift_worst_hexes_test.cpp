// lift_worst_hexes, the optimiser's vertex-by-vertex last phase: it raises the minimum scaled
// Jacobian, never lowers it, and moves only the free vertices (the boundary stays bit for bit).
#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

#include "opt/opt_cases.h"
#include "hexsheet/hex/mesh.h"
#include "hexsheet/hex/quality_hex.h"
#include "hexsheet/opt/hex_quality_measures.h"
#include "hexsheet/opt/optimize.h"
#include "hexsheet/opt/vertex_constraints.h"

namespace hexsheet {
namespace {

std::vector<Vec3> positions(const HexMesh& mesh) {
    std::vector<Vec3> p;
    for (Vertex v : mesh.vertices()) p.push_back(mesh.position(v));
    return p;
}

double min_scaled_jacobian(const HexMesh& mesh) { return measure_hex_quality(mesh).min_scaled_jacobian; }

TEST(LiftWorstHexes, RaisesTheMinimumAndLeavesTheBoundary) {
    HexMesh mesh = cases::perturbed_grid(6, 0.3);
    ASSERT_EQ(cases::inverted_hex_count(mesh), 0u);
    const VertexConstraints constraints = make_constraints(mesh, {}).value();  // boundary fixed
    const std::vector<Vec3> before = positions(mesh);
    const double min_before = min_scaled_jacobian(mesh);
    ASSERT_LT(min_before, 0.5);

    const LiftSummary lifted = lift_worst_hexes(mesh, constraints, 0.9, 10);
    EXPECT_GT(lifted.moves, 0u);
    EXPECT_DOUBLE_EQ(lifted.min_before, min_before);
    EXPECT_DOUBLE_EQ(lifted.min_after, min_scaled_jacobian(mesh));
    // A jitter of 0.4 cells leaves room: the worst hex gains a lot, not round-off.
    EXPECT_GT(lifted.min_after, min_before + 0.1);
    const std::vector<Vec3> after = positions(mesh);
    std::size_t moved = 0;
    for (Vertex v : mesh.vertices()) {
        const auto i = static_cast<std::size_t>(v.idx());
        if (mesh.is_boundary(v)) {
            EXPECT_EQ(after[i], before[i]) << "boundary vertex " << v.idx();
        } else if (!(after[i] == before[i])) {
            ++moved;
        }
    }
    EXPECT_EQ(moved, lifted.vertices);
}

TEST(LiftWorstHexes, NoHexAroundAMovedVertexEndsBelowTheMinimumItsHexesHad) {
    HexMesh mesh = cases::perturbed_grid(5, 0.3, 7);
    ASSERT_EQ(cases::inverted_hex_count(mesh), 0u);
    const VertexConstraints constraints = make_constraints(mesh, {}).value();
    std::vector<double> sj_before;
    for (Cell c : mesh.cells()) sj_before.push_back(hex_scaled_jacobian(mesh.cell_points(c)));
    const double min_before = min_scaled_jacobian(mesh);
    lift_worst_hexes(mesh, constraints, 0.8, 10);
    // Each accepted move raises the minimum of the hexes around the vertex, so every hex ends at
    // or above the mesh's minimum before, and none is inverted.
    for (Cell c : mesh.cells()) EXPECT_GE(hex_scaled_jacobian(mesh.cell_points(c)), min_before) << "cell " << c.idx();
    EXPECT_EQ(cases::inverted_hex_count(mesh), 0u);
}

TEST(LiftWorstHexes, LeavesFixedVerticesAndDoesNothingAboveTheThreshold) {
    HexMesh mesh = cases::perturbed_grid(6, 0.3);
    VertexConstraints constraints = make_constraints(mesh, {}).value();
    for (Vertex v : mesh.vertices())
        if (!mesh.is_boundary(v)) constraints.set_role(v, VertexRole::fixed);
    const std::vector<Vec3> before = positions(mesh);
    EXPECT_EQ(lift_worst_hexes(mesh, constraints, 0.9, 10).moves, 0u);
    EXPECT_EQ(positions(mesh), before);

    const VertexConstraints free_inside = make_constraints(mesh, {}).value();
    const double min_now = min_scaled_jacobian(mesh);
    EXPECT_EQ(lift_worst_hexes(mesh, free_inside, min_now, 10).moves, 0u);  // no hex below the threshold
    EXPECT_EQ(lift_worst_hexes(mesh, free_inside, 0.9, 0).moves, 0u);       // no sweeps
    EXPECT_EQ(positions(mesh), before);
}

TEST(LiftWorstHexes, ConstraintsOfAnotherMeshThrow) {
    HexMesh mesh = cases::perturbed_grid(4, 0.3);
    const HexMesh other = cases::perturbed_grid(5, 0.3);
    const VertexConstraints constraints = make_constraints(other, {}).value();
    EXPECT_THROW(lift_worst_hexes(mesh, constraints), std::invalid_argument);
}

TEST(LiftWorstHexes, OptimizeEndsWithIt) {
    HexMesh with = cases::perturbed_grid(6, 0.3);
    HexMesh without = with;
    const VertexConstraints constraints = make_constraints(with, {}).value();
    OptimizeOptions options;
    options.max_iterations = 1;  // the shape phase stopped early leaves poor hexes
    options.polish_iterations = 0;
    const auto lifted = optimize(with, constraints, options);
    ASSERT_TRUE(lifted);
    options.lift_rounds = 0;
    const auto plain = optimize(without, constraints, options);
    ASSERT_TRUE(plain);
    ASSERT_LT(plain->after.min_scaled_jacobian, 0.5);
    EXPECT_GT(lifted->after.min_scaled_jacobian, plain->after.min_scaled_jacobian + 0.1);  // 0.326 -> 0.500
}

}  // namespace
}  // namespace hexsheet
