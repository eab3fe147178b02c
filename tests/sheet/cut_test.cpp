// Tests of cut (libsheet/src/cut.cpp).
#include <gtest/gtest.h>

#include "hexsheet/hex/grid.h"
#include "hexsheet/sheet/cut.h"
#include "hexsheet/sheet/pillow.h"
#include "sheet/sheet_test_support.h"

namespace hexsheet {
namespace {

TEST(Cut, HalfAGridLeavesTheOtherHalfExactly) {
    HexMesh mesh = make_grid(4, 3, 2);
    std::vector<Cell> left;
    for (Cell c : mesh.cells()) if (c.idx() % 4 < 2) left.push_back(c);  // i = 0, 1
    auto report = cut(mesh, left, CutOptions{true});
    EXPECT_EQ(report.removed_hexes, 12u);
    EXPECT_EQ(mesh.cell_count(), 12u);
    // What is left is a 2 x 3 x 2 grid.
    EXPECT_EQ(mesh.vertex_count(), 3u * 4u * 3u);
    EXPECT_EQ(mesh.face_count(), 3u * 3u * 2u + 2u * 4u * 2u + 2u * 3u * 3u);
    EXPECT_EQ(report.removed_vertices, 5u * 4u * 3u - 3u * 4u * 3u);
    ASSERT_TRUE(report.maps.has_value());
    test::expect_valid(mesh);
}

TEST(Cut, OneSideOfAPillowSheet) {
    HexMesh mesh = make_grid(3, 3, 3);
    std::vector<Cell> centre{Cell(13)};
    auto p = pillow(mesh, centre);
    ASSERT_TRUE(p.ok());
    // Cutting the rebuilt centre leaves a hollow block lined by the new sheet.
    std::vector<Cell> inner{p.value().rebuilt[0].second};
    cut(mesh, inner);
    EXPECT_EQ(mesh.cell_count(), 26u + 6u);
    test::expect_valid(mesh);
    EXPECT_THROW(cut(mesh, inner), std::invalid_argument);
}

}  // namespace
}  // namespace hexsheet
