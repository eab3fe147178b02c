// Tests of non-manifold repair (libsheet/src/manifold_repair.cpp) and of the boundary's
// topology (hex_set_boundary.cpp).
#include <gtest/gtest.h>

#include <random>

#include "hexsheet/hex/grid.h"
#include "hexsheet/sheet/hex_set_boundary.h"
#include "hexsheet/sheet/manifold_repair.h"

namespace hexsheet {
namespace {

std::vector<Cell> members(const HexMesh& mesh, const std::vector<std::uint8_t>& mask) {
    std::vector<Cell> out;
    for (Cell c : mesh.cells()) if (mask[static_cast<std::size_t>(c.idx())]) out.push_back(c);
    return out;
}

TEST(ManifoldRepair, EdgeContactIsBridgedWhereTheScoreSays) {
    HexMesh mesh = make_grid(2, 2, 1);
    std::vector<std::uint8_t> mask(4, 0);
    mask[0] = mask[3] = 1;  // diagonal pair: touching along an edge only
    // Cells 0 and 3 want in; cell 1 leans in, cell 2 out: bridging through 1 is the best move.
    auto report = repair_manifold(mesh, mask, [](Cell c) { return c == Cell(1) ? 0.4 : c == Cell(2) ? -0.4 : 1.0; });
    EXPECT_TRUE(report.manifold());
    EXPECT_EQ(report.added, 1u);
    EXPECT_EQ(report.removed, 0u);
    EXPECT_EQ(members(mesh, mask), (std::vector<Cell>{Cell(0), Cell(1), Cell(3)}));
    EXPECT_TRUE(hex_set_boundary(mesh, members(mesh, mask)).manifold());
}

TEST(ManifoldRepair, VertexContactIsCutWhereTheScoreSays) {
    HexMesh mesh = make_grid(2, 2, 2);
    std::vector<std::uint8_t> mask(8, 0);
    mask[0] = mask[7] = 1;  // touching at the centre vertex only
    auto report = repair_manifold(mesh, mask, [](Cell c) { return c == Cell(0) ? 1.0 : -0.1; });
    EXPECT_TRUE(report.manifold());
    EXPECT_EQ(report.removed, 1u);
    EXPECT_EQ(members(mesh, mask), std::vector<Cell>{Cell(0)});
}

TEST(ManifoldRepair, RandomSetsOfAGridBecomeManifold) {
    HexMesh mesh = make_grid(8, 8, 8);
    int repaired = 0;
    for (unsigned seed = 1; seed <= 5; ++seed) {
        std::mt19937 rng(seed);
        std::uniform_real_distribution<double> u(-1, 1);
        // A noisy ball: the score is the signed distance to a sphere plus noise.
        std::vector<double> score(mesh.cell_slots());
        std::vector<std::uint8_t> mask(mesh.cell_slots(), 0);
        for (Cell c : mesh.cells()) {
            Vec3 centre;
            for (const Vec3& p : mesh.cell_points(c)) centre += p / 8.0;
            double s = 0.35 - length(centre - Vec3{0.5, 0.5, 0.5}) + 0.08 * u(rng);
            score[static_cast<std::size_t>(c.idx())] = s;
            mask[static_cast<std::size_t>(c.idx())] = s > 0 ? 1 : 0;
        }
        auto before = hex_set_boundary(mesh, members(mesh, mask));
        auto report = repair_manifold(mesh, mask, [&](Cell c) { return score[static_cast<std::size_t>(c.idx())]; });
        EXPECT_TRUE(report.manifold()) << "seed " << seed << ": " << report.remaining_edges << " edges, " << report.remaining_vertices << " vertices left";
        EXPECT_TRUE(hex_set_boundary(mesh, members(mesh, mask)).manifold());
        if (before.manifold()) {
            EXPECT_EQ(report.added + report.removed, 0u);
        } else {
            ++repaired;
        }
    }
    EXPECT_GE(repaired, 3);  // the noise must make real problems to repair
}

TEST(BoundaryTopology, ComponentsAndGenusOfSetsOfAGrid) {
    // A 4 x 4 x 2 grid (cell i + 4 j + 16 k).
    const HexMesh mesh = make_grid(4, 4, 2);
    std::vector<std::uint8_t> mask(32, 1);
    EXPECT_EQ(boundary_topology(mesh, members(mesh, mask)).components, 1u);
    EXPECT_EQ(boundary_topology(mesh, members(mesh, mask)).genus, 0);
    // A hole through both layers at (1, 1): a handle.
    mask[5] = mask[21] = 0;
    EXPECT_EQ(boundary_topology(mesh, members(mesh, mask)).genus, 1);
    // A second beside it, at (2, 1), joins it: one larger hole. Two holes apart (at (1, 1) and
    // (3, 3) of a 5 x 5 x 1 grid) are two handles.
    mask[6] = mask[22] = 0;
    EXPECT_EQ(boundary_topology(mesh, members(mesh, mask)).genus, 1);
    const HexMesh wide = make_grid(5, 5, 1);
    std::vector<std::uint8_t> two(25, 1);
    two[6] = two[18] = 0;  // (1, 1) and (3, 3)
    EXPECT_EQ(boundary_topology(wide, members(wide, two)).genus, 2);
    // A hole in the top layer only is a dent; a hex alone in a corner beside the block's rest is
    // a part of its own.
    std::vector<std::uint8_t> dent(32, 1);
    dent[21] = 0;
    EXPECT_EQ(boundary_topology(mesh, members(mesh, dent)).genus, 0);
    std::vector<std::uint8_t> parts(32, 0);
    parts[0] = 1;
    parts[15] = 1;
    const BoundaryTopology apart = boundary_topology(mesh, members(mesh, parts));
    EXPECT_EQ(apart.components, 2u);
    EXPECT_EQ(apart.genus, 0);
}

}  // namespace
}  // namespace hexsheet
