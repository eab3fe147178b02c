// Tests of the staircase smoothing before sheet insertion (libsheet/src/staircase_smoothing.cpp).
#include "hexsheet/sheet/staircase_smoothing.h"

#include <gtest/gtest.h>

#include <stdexcept>

#include "hexsheet/hex/grid.h"

namespace hexsheet {
namespace {

constexpr int n = 5;
std::size_t at(int i, int j, int k) { return static_cast<std::size_t>(i + n * (j + n * k)); }
Cell cell(int i, int j, int k) { return Cell(static_cast<std::int32_t>(at(i, j, k))); }

// The lower `layers` layers of a 5 x 5 x 5 grid.
std::vector<std::uint8_t> slab(int layers) {
    std::vector<std::uint8_t> mask(n * n * n, 0);
    for (int k = 0; k < layers; ++k)
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i) mask[at(i, j, k)] = 1;
    return mask;
}

const auto anywhere = [](Cell) { return true; };

TEST(StaircaseSmoothing, RemovesAOneCellBump) {
    const HexMesh mesh = make_grid(n, n, n);
    std::vector<std::uint8_t> mask = slab(2);
    mask[at(2, 2, 2)] = 1;
    std::vector<Cell> asked;
    const StaircaseSmoothingReport report = smooth_staircase(mesh, mask, [&](Cell c) {
        asked.push_back(c);
        return true;
    });
    EXPECT_EQ(report.removed, 1u);
    EXPECT_EQ(report.added, 0u);
    EXPECT_EQ(mask, slab(2));
    EXPECT_EQ(asked, std::vector<Cell>{cell(2, 2, 2)});  // the only candidate
}

TEST(StaircaseSmoothing, FillsAOneCellDent) {
    const HexMesh mesh = make_grid(n, n, n);
    std::vector<std::uint8_t> mask = slab(2);
    mask[at(1, 3, 1)] = 0;
    const StaircaseSmoothingReport report = smooth_staircase(mesh, mask, anywhere);
    EXPECT_EQ(report.added, 1u);
    EXPECT_EQ(report.removed, 0u);
    EXPECT_EQ(mask, slab(2));
}

TEST(StaircaseSmoothing, LeavesAFlatStepAndWhatTheCallerHolds) {
    const HexMesh mesh = make_grid(n, n, n);
    // A step one cell high over half the slab: its hexes have two or more neighbours in the set.
    std::vector<std::uint8_t> mask = slab(2);
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < 2; ++i) mask[at(i, j, 2)] = 1;
    const std::vector<std::uint8_t> step = mask;
    const StaircaseSmoothingReport report = smooth_staircase(mesh, mask, anywhere);
    EXPECT_EQ(report.removed + report.added, 0u);
    EXPECT_EQ(mask, step);
    // A bump the caller does not let go (the surface far from its centre) stays.
    mask[at(3, 3, 2)] = 1;
    const std::vector<std::uint8_t> held = mask;
    EXPECT_EQ(smooth_staircase(mesh, mask, [](Cell c) { return c != cell(3, 3, 2); }).removed, 0u);
    EXPECT_EQ(mask, held);
}

TEST(StaircaseSmoothing, KeepsTheTipOfAThinPart) {
    const HexMesh mesh = make_grid(n, n, n);
    // A finger one cell thin, two tall: its tip stands on a hex with no neighbour beside it.
    std::vector<std::uint8_t> mask = slab(2);
    mask[at(2, 2, 2)] = mask[at(2, 2, 3)] = 1;
    const std::vector<std::uint8_t> finger = mask;
    EXPECT_EQ(smooth_staircase(mesh, mask, anywhere).removed, 0u);
    EXPECT_EQ(mask, finger);
    // A bump at the edge of a step: its support has a neighbour outside, so it stays too.
    mask = slab(2);
    for (int j = 0; j < n; ++j) mask[at(4, j, 1)] = 0;
    mask[at(3, 2, 2)] = 1;
    const std::vector<std::uint8_t> edge = mask;
    EXPECT_EQ(smooth_staircase(mesh, mask, anywhere).removed, 0u);
    EXPECT_EQ(mask, edge);
}

TEST(StaircaseSmoothing, FillsOnlyTheBottomOfANarrowHole) {
    const HexMesh mesh = make_grid(n, n, n);
    // A hole one cell wide, two deep: its bottom hex has one outside neighbour (the one above),
    // the upper one two. One pass, decided on the set as it was: only the bottom is filled.
    std::vector<std::uint8_t> mask = slab(3);
    mask[at(2, 2, 2)] = mask[at(2, 2, 1)] = 0;
    const StaircaseSmoothingReport report = smooth_staircase(mesh, mask, anywhere);
    EXPECT_EQ(report.added, 1u);
    EXPECT_EQ(mask[at(2, 2, 1)], 1);
    EXPECT_EQ(mask[at(2, 2, 2)], 0);
}

TEST(StaircaseSmoothing, NeverPullsInAHexOnTheMeshBoundary) {
    const HexMesh mesh = make_grid(3, 3, 3);
    // Everything but the middle of the bottom face: that hex has five neighbours in the set and
    // its sixth face on the mesh's boundary.
    std::vector<std::uint8_t> mask(27, 1);
    mask[1 + 3 * 1] = 0;
    const StaircaseSmoothingReport report = smooth_staircase(mesh, mask, anywhere);
    EXPECT_EQ(report.added, 0u);
    EXPECT_EQ(mask[1 + 3 * 1], 0);
}

TEST(StaircaseSmoothing, RefusesAMaskOfTheWrongSize) {
    const HexMesh mesh = make_grid(2, 2, 2);
    std::vector<std::uint8_t> mask(7, 1);
    EXPECT_THROW(smooth_staircase(mesh, mask, anywhere), std::invalid_argument);
}

}  // namespace
}  // namespace hexsheet
