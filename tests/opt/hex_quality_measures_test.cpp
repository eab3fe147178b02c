// Tests of measure_hex_quality and inverted_cells (libopt/src/hex_quality_measures.cpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "hexsheet/hex/grid.h"
#include "hexsheet/hex/quality_hex.h"
#include "hexsheet/opt/hex_quality_measures.h"

namespace hexsheet {
namespace {

TEST(HexQualityMeasures, EmptyMeshGivesZeros) {
    const HexMesh mesh;
    const HexQualityMeasures m = measure_hex_quality(mesh);
    EXPECT_EQ(m.cells, 0u);
    EXPECT_EQ(m.inverted, 0u);
    EXPECT_EQ(m.min_scaled_jacobian, 0.0);
    EXPECT_EQ(m.mean_scaled_jacobian, 0.0);
    EXPECT_EQ(m.max_condition, 0.0);
    EXPECT_EQ(m.mean_condition, 0.0);
    EXPECT_TRUE(inverted_cells(mesh).empty());
    const HexMesh grid = make_grid(2, 2, 2);
    EXPECT_EQ(measure_hex_quality(grid, std::span<const Cell>{}).cells, 0u);
}

TEST(HexQualityMeasures, CubesArePerfect) {
    const HexMesh mesh = make_grid(2, 3, 4);
    const HexQualityMeasures m = measure_hex_quality(mesh);
    EXPECT_EQ(m.cells, 24u);
    EXPECT_EQ(m.inverted, 0u);
    // Boxes of 1/2 x 1/3 x 1/4: right angles everywhere, so the scaled Jacobian is 1 ...
    EXPECT_NEAR(m.min_scaled_jacobian, 1.0, 1e-12);
    EXPECT_NEAR(m.mean_scaled_jacobian, 1.0, 1e-12);
    // ... and the condition number of diag(a, b, c) is |A| |A^-1| / 3.
    const double a = 0.5, b = 1.0 / 3.0, c = 0.25;
    const double expected = std::sqrt(a * a + b * b + c * c) * std::sqrt(1 / (a * a) + 1 / (b * b) + 1 / (c * c)) / 3.0;
    EXPECT_NEAR(m.max_condition, expected, 1e-12);
    EXPECT_NEAR(m.mean_condition, expected, 1e-12);
}

TEST(HexQualityMeasures, OneStretchedCell) {
    // Two unit cubes; pulling the right face out to x = 3 makes the right cell a 2 x 1 x 1 box,
    // whose corner matrix diag(2, 1, 1) has condition |A| |A^-1| / 3 = sqrt(6) sqrt(2.25) / 3
    // = sqrt(6) / 2.
    HexMesh mesh = make_grid(2, 1, 1, {0, 0, 0}, {2, 1, 1});
    for (int index : {2, 5, 8, 11}) {
        Vec3 p = mesh.position(Vertex(index));
        ASSERT_EQ(p.x, 2.0);
        p.x = 3.0;
        mesh.set_position(Vertex(index), p);
    }
    const HexQualityMeasures m = measure_hex_quality(mesh);
    EXPECT_EQ(m.cells, 2u);
    EXPECT_EQ(m.inverted, 0u);
    EXPECT_NEAR(m.min_scaled_jacobian, 1.0, 1e-12);
    EXPECT_NEAR(m.max_condition, std::sqrt(6.0) / 2.0, 1e-12);
    EXPECT_NEAR(m.mean_condition, (1.0 + std::sqrt(6.0) / 2.0) / 2.0, 1e-12);

    const Cell left(0);
    const HexQualityMeasures only_left = measure_hex_quality(mesh, std::span<const Cell>(&left, 1));
    EXPECT_EQ(only_left.cells, 1u);
    EXPECT_NEAR(only_left.max_condition, 1.0, 1e-12);
}

TEST(HexQualityMeasures, VertexMovedThroughTheOppositeFaceInvertsItsCell) {
    // Cells [0,1] and [1,2] in x. Vertex 2 = (2, 0, 0) is corner 1 of cell 1 only; moved to
    // x = 0.5 it passes the cell's face x = 1, and the corner-0 Jacobian of cell 1 becomes
    // det((-0.5, 0, 0), (0, 1, 0), (0, 0, 1)) = -0.5.
    HexMesh mesh = make_grid(2, 1, 1, {0, 0, 0}, {2, 1, 1});
    ASSERT_EQ(mesh.position(Vertex(2)), (Vec3{2, 0, 0}));
    mesh.set_position(Vertex(2), {0.5, 0, 0});
    ASSERT_LT(hex_jacobian(mesh.cell_points(Cell(1))), 0.0);

    const HexQualityMeasures m = measure_hex_quality(mesh);
    EXPECT_EQ(m.cells, 2u);
    EXPECT_EQ(m.inverted, 1u);
    EXPECT_LT(m.min_scaled_jacobian, 0.0);
    EXPECT_EQ(m.max_condition, 1e30);  // Verdict's sentinel for a non-positive corner
    EXPECT_EQ(inverted_cells(mesh), std::vector<Cell>{Cell(1)});

    const Cell left(0);
    EXPECT_EQ(measure_hex_quality(mesh, std::span<const Cell>(&left, 1)).inverted, 0u);

    // A deleted cell is no longer measured, and listing it is a precondition violation.
    mesh.delete_cell(Cell(1));
    EXPECT_EQ(measure_hex_quality(mesh).cells, 1u);
    EXPECT_EQ(measure_hex_quality(mesh).inverted, 0u);
    EXPECT_TRUE(inverted_cells(mesh).empty());
    const Cell deleted(1);
    EXPECT_THROW(measure_hex_quality(mesh, std::span<const Cell>(&deleted, 1)), std::invalid_argument);
}

TEST(HexQualityMeasures, ThreadedResultsMatchASerialLoop) {
    // 8000 cells (several TBB chunks), perturbed by up to 0.45 of the spacing so that some
    // cells invert.
    HexMesh mesh = make_grid(20, 20, 20);
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> offset(-0.45 / 20, 0.45 / 20);
    for (Vertex v : mesh.vertices()) mesh.set_position(v, mesh.position(v) + Vec3{offset(rng), offset(rng), offset(rng)});

    std::size_t inverted = 0;
    std::vector<Cell> expected_inverted;
    double min_sj = 1e300, sum_sj = 0, max_cond = -1e300, sum_cond = 0;
    for (Cell c : mesh.cells()) {
        const auto p = mesh.cell_points(c);
        if (hex_jacobian(p) <= 0) {
            ++inverted;
            expected_inverted.push_back(c);
        }
        min_sj = std::min(min_sj, hex_scaled_jacobian(p));
        sum_sj += hex_scaled_jacobian(p);
        max_cond = std::max(max_cond, hex_condition(p));
        sum_cond += hex_condition(p);
    }
    ASSERT_GT(inverted, 0u);
    ASSERT_LT(inverted, mesh.cell_count());

    const HexQualityMeasures m = measure_hex_quality(mesh);
    EXPECT_EQ(m.cells, 8000u);
    EXPECT_EQ(m.inverted, inverted);
    EXPECT_EQ(m.min_scaled_jacobian, min_sj);
    EXPECT_NEAR(m.mean_scaled_jacobian, sum_sj / 8000, 1e-12);
    EXPECT_EQ(m.max_condition, max_cond);
    EXPECT_NEAR(m.mean_condition / (sum_cond / 8000), 1.0, 1e-12);
    EXPECT_EQ(inverted_cells(mesh), expected_inverted);

    // The same cells listed in reverse give the same numbers.
    std::vector<Cell> all;
    for (Cell c : mesh.cells()) all.push_back(c);
    std::reverse(all.begin(), all.end());
    const HexQualityMeasures listed = measure_hex_quality(mesh, all);
    EXPECT_EQ(listed.inverted, inverted);
    EXPECT_EQ(listed.min_scaled_jacobian, min_sj);
    EXPECT_NEAR(listed.mean_scaled_jacobian, m.mean_scaled_jacobian, 1e-12);
    // Repeated runs agree to the last bit.
    EXPECT_EQ(measure_hex_quality(mesh).mean_condition, m.mean_condition);
}

}  // namespace
}  // namespace hexsheet
