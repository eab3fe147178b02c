// Tests of non-manifold repair (libsheet/src/manifold_repair.cpp).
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

}  // namespace
}  // namespace hexsheet
