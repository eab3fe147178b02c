// Regression (found in review): add_cell matched an existing face by its vertex set alone, so a
// hex whose face had the same four vertices in a crossed cyclic order was accepted, and later
// cell_edges() returned an invalid edge that compute_sheets() then indexed with.
#include <gtest/gtest.h>

#include "hexsheet/hex/io/mesh_conversion.h"
#include "hexsheet/hex/mesh.h"

namespace hexsheet {
namespace {

TEST(RegressionCrossedFace, AddCellRefusesAFaceWithTheSameVerticesInAnotherOrder) {
    HexMesh mesh;
    std::array<Vertex, 8> a;
    const double unit[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
    for (int i = 0; i < 8; ++i) a[i] = mesh.add_vertex({unit[i][0], unit[i][1], unit[i][2]});
    mesh.add_cell(a);
    std::array<Vertex, 4> n;
    for (int i = 0; i < 4; ++i) n[i] = mesh.add_vertex({unit[i][0], unit[i][1], 2.0});
    // B's bottom loop (listed 0-3-2-1) is (5, 4, 6, 7): A's top face (4, 5, 6, 7), crossed.
    std::array<Vertex, 8> b{a[5], a[7], a[6], a[4], n[0], n[1], n[2], n[3]};
    try {
        mesh.add_cell(b);
        FAIL() << "the crossed face was accepted";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("cyclic order"), std::string::npos) << e.what();
    }
    EXPECT_EQ(mesh.cell_count(), 1u);
    EXPECT_EQ(mesh.face_count(), 6u);
}

TEST(RegressionCrossedFace, ToMeshValidatesArraySizes) {
    VolumeData d;
    for (int i = 0; i < 8; ++i) d.points.push_back({double(i & 1), double((i >> 1) & 1), double(i >> 2)});
    d.hexes.push_back({0, 1, 3, 2, 4, 5, 7, 6});
    d.cell_data.push_back({"material", 1, true, {1, 2, 3}});  // 3 values for 1 cell
    auto r = to_mesh(d);
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.error().message.find("material"), std::string::npos);
    d.cell_data[0].values = {5e9};  // does not fit an int: imported as a real number
    auto ok = to_mesh(d);
    ASSERT_TRUE(ok.ok()) << ok.error().message;
    EXPECT_TRUE((ok.value().mesh.find_property<Cell, double>("material").has_value()));
}

}  // namespace
}  // namespace hexsheet
