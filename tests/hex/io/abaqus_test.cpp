// Tests for the Abaqus .inp writer (libhex/src/io/abaqus.cpp).
#include "hexsheet/hex/io/abaqus.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "hex/io/io_test_support.h"

namespace hexsheet {
namespace {

std::filesystem::path write_text(const std::string& name, const std::string& text) {
    auto path = test::temp_path(name);
    std::ofstream(path, std::ios::binary) << text;
    return path;
}

TEST(AbaqusWrite, Structure) {
    VolumeData d = test::make_test_volume(2, 3, 2);
    std::string text = format_abaqus(d, {});
    EXPECT_EQ(text.rfind("*Heading\n", 0), 0u);
    EXPECT_NE(text.find("\n*Node\n1, "), std::string::npos);
    EXPECT_NE(text.find("\n*Element, TYPE=C3D8, ELSET=hexes\n1, 1, 2, 5, 4, 13, 14, 17, 16\n"), std::string::npos);
    EXPECT_NE(text.find("\n*Elset, ELSET=material_1\n"), std::string::npos);
    EXPECT_NE(text.find("\n*Elset, ELSET=material_3\n"), std::string::npos);
    // No data line has more than 16 entries.
    std::istringstream in(text);
    std::string line;
    while (std::getline(in, line)) {
        if (line.empty() || line[0] == '*') continue;
        EXPECT_LE(std::count(line.begin(), line.end(), ',') + 1, 16) << line;
    }
}

TEST(AbaqusWrite, LongElsetsWrapAtSixteen) {
    VolumeData d = test::make_test_volume(5, 5, 2);
    d.cell_data[0].values.assign(d.hexes.size(), -2.0);  // one material, 50 elements
    std::string text = format_abaqus(d, {});
    auto at = text.find("*Elset, ELSET=material_m2\n");
    ASSERT_NE(at, std::string::npos);
    std::istringstream in(text.substr(at));
    std::string line;
    std::getline(in, line);
    std::getline(in, line);
    EXPECT_EQ(line, "1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16");
}

TEST(AbaqusWrite, NoElsetsWithoutIntegerMaterial) {
    VolumeData d = test::make_test_volume(1, 1, 1);
    d.cell_data[0].values[0] = 1.5;
    EXPECT_EQ(format_abaqus(d, {}).find("*Elset"), std::string::npos);
    d.cell_data.clear();
    EXPECT_EQ(format_abaqus(d, {}).find("*Elset"), std::string::npos);
}

TEST(AbaqusWrite, IntegerCoordinatesKeepADecimalPoint) {
    VolumeData d;
    d.points = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
    d.hexes.push_back({0, 1, 2, 3, 4, 5, 6, 7});
    std::string text = format_abaqus(d, {});
    EXPECT_NE(text.find("\n2, 1., 0., 0.\n"), std::string::npos) << text;
    auto path = write_text("cube.inp", text);
    test::expect_meshio_reads(path, d);
}

TEST(AbaqusWrite, RejectsIndexOutOfRange) {
    VolumeData d = test::make_test_volume(1, 1, 1);
    d.hexes[0][3] = 1000;
    EXPECT_THROW((void)format_abaqus(d, {}), std::invalid_argument);
}

TEST(AbaqusWrite, MeshioReadsIt) {
    VolumeData d = test::make_test_volume(3, 2, 2);
    auto path = write_text("grid.inp", format_abaqus(d, {}));
    test::expect_meshio_reads(path, d);
}

TEST(AbaqusWrite, MeshioReadsEmptyMesh) {
    VolumeData d;
    d.points = {{0, 0, 0}, {1, 2, 3}};
    auto path = write_text("points.inp", format_abaqus(d, {}));
    test::expect_meshio_reads(path, d);
}

}  // namespace
}  // namespace hexsheet
