// Tests for the OpenVolumeMesh ASCII reader and writer (libhex/src/io/ovm.cpp).
#include "hexsheet/hex/io/ovm.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "hex/io/io_test_support.h"

namespace hexsheet {
namespace {

// The unit cube as OpenVolumeMesh's own unit tests build it (faces f0..f5 with the half-face
// sides they use), written out by hand. Line numbers are in the comments; tests edit lines.
std::vector<std::string> cube_lines() {
    return {
        "OVM ASCII",         // 1
        "Vertices",          // 2
        "8",                 // 3
        "0 0 0",             // 4
        "1 0 0",             // 5
        "1 1 0",             // 6
        "0 1 0",             // 7
        "0 0 1",             // 8
        "1 0 1",             // 9
        "1 1 1",             // 10
        "0 1 1",             // 11
        "Edges",             // 12
        "12",                // 13
        "0 1",               // 14  e0
        "1 2",               // 15  e1
        "2 3",               // 16  e2
        "3 0",               // 17  e3
        "4 5",               // 18  e4
        "5 6",               // 19  e5
        "6 7",               // 20  e6
        "7 4",               // 21  e7
        "0 4",               // 22  e8
        "1 5",               // 23  e9
        "2 6",               // 24  e10
        "3 7",               // 25  e11
        "Faces",             // 26
        "6",                 // 27
        "4 0 2 4 6",         // 28  f0: 0 1 2 3 (z = 0, normal +z)
        "4 8 10 12 14",      // 29  f1: 4 5 6 7 (z = 1, normal +z)
        "4 18 10 21 3",      // 30  f2: 1 5 6 2 (x = 1, normal -x)
        "4 16 15 23 6",      // 31  f3: 0 4 7 3 (x = 0, normal -x)
        "4 0 18 9 17",       // 32  f4: 0 1 5 4 (y = 0, normal -y)
        "4 5 20 12 23",      // 33  f5: 3 2 6 7 (y = 1, normal +y)
        "Polyhedra",         // 34
        "1",                 // 35
        "6 1 2 5 6 8 11",    // 36  outward half-faces
        "CProp int \"material\"",  // 37
        "7",                       // 38
        "VProp double \"weight\"", // 39
        "0.5", "1", "1.5", "2", "2.5", "3", "3.5", "4",  // 40-47
    };
}

std::string join(const std::vector<std::string>& lines) {
    std::string s;
    for (const auto& l : lines) s += l + "\n";
    return s;
}

double jacobian_at_corner0(const VolumeData& d, std::size_t h) {
    const auto& x = d.hexes[h];
    Vec3 p0 = d.points[static_cast<std::size_t>(x[0])];
    return triple_product(d.points[static_cast<std::size_t>(x[1])] - p0, d.points[static_cast<std::size_t>(x[3])] - p0,
                          d.points[static_cast<std::size_t>(x[4])] - p0);
}

void expect_error(const Result<VolumeData>& r, ErrorCode code, const std::string& fragment) {
    ASSERT_FALSE(r.ok()) << "expected an error containing '" << fragment << "'";
    EXPECT_EQ(static_cast<int>(r.error().code), static_cast<int>(code)) << r.error().message;
    EXPECT_NE(r.error().message.find(fragment), std::string::npos) << "message: " << r.error().message;
}

TEST(OvmRead, HandWrittenCubeHasPositiveJacobian) {
    auto r = parse_ovm(join(cube_lines()), "cube.ovm");
    ASSERT_TRUE(r.ok()) << r.error().message;
    const VolumeData& d = r.value();
    ASSERT_EQ(d.points.size(), 8u);
    ASSERT_EQ(d.hexes.size(), 1u);
    std::array<std::int32_t, 8> expected{0, 1, 2, 3, 4, 5, 6, 7};
    EXPECT_EQ(d.hexes[0], expected);
    EXPECT_GT(jacobian_at_corner0(d, 0), 0.0);
    ASSERT_EQ(d.cell_data.size(), 1u);
    EXPECT_EQ(d.cell_data[0].name, "material");
    EXPECT_TRUE(d.cell_data[0].integer);
    EXPECT_EQ(d.cell_data[0].values, std::vector<double>{7});
    ASSERT_EQ(d.point_data.size(), 1u);
    EXPECT_EQ(d.point_data[0].name, "weight");
    EXPECT_FALSE(d.point_data[0].integer);
    EXPECT_EQ(d.point_data[0].values.size(), 8u);
    EXPECT_EQ(d.point_data[0].values[7], 4.0);
}

TEST(OvmRead, CommentsLowercaseKeywordsAndNoHeader) {
    auto lines = cube_lines();
    lines.erase(lines.begin());  // OpenVolumeMesh accepts a file without the "OVM ASCII" line
    lines[0] = "vertices";
    lines.insert(lines.begin() + 2, "# a comment line");
    lines.insert(lines.begin() + 2, "   ");
    for (auto& l : lines)
        if (l == "Polyhedra") l = "POLYHEDRA";
    auto r = parse_ovm(join(lines), "cube.ovm");
    ASSERT_TRUE(r.ok()) << r.error().message;
    EXPECT_EQ(r.value().hexes.size(), 1u);
}

TEST(OvmRead, CellStartingAtAnotherHalfFaceIsStillPositive) {
    // The same cube with its half-faces listed in another order: the top face (f1) first.
    auto lines = cube_lines();
    lines[35] = "6 2 1 8 11 5 6";
    auto r = parse_ovm(join(lines), "cube.ovm");
    ASSERT_TRUE(r.ok()) << r.error().message;
    EXPECT_GT(jacobian_at_corner0(r.value(), 0), 0.0);
    std::vector<std::int32_t> vs(r.value().hexes[0].begin(), r.value().hexes[0].end());
    std::sort(vs.begin(), vs.end());
    EXPECT_EQ(vs, (std::vector<std::int32_t>{0, 1, 2, 3, 4, 5, 6, 7}));
}

TEST(OvmRoundTrip, GridWithDataIsExact) {
    VolumeData d = test::make_test_volume(2, 3, 2);
    std::string text = format_ovm(d, {});
    auto r = parse_ovm(text, "grid.ovm");
    ASSERT_TRUE(r.ok()) << r.error().message;
    test::expect_same_geometry(d, r.value());
    test::expect_same_cell_data(d, r.value(), "material");
    test::expect_same_cell_data(d, r.value(), "quality");
    ASSERT_NE(r.value().find_point_data("fixed"), nullptr);
    EXPECT_EQ(r.value().find_point_data("fixed")->values, d.find_point_data("fixed")->values);
    EXPECT_TRUE(r.value().find_cell_data("material")->integer);
    EXPECT_FALSE(r.value().find_cell_data("quality")->integer);
    EXPECT_NE(text.find("CProp int \"material\""), std::string::npos);
    EXPECT_NE(text.find("CProp double \"quality\""), std::string::npos);
    EXPECT_NE(text.find("VProp int \"fixed\""), std::string::npos);
    for (std::size_t h = 0; h < d.hexes.size(); ++h) EXPECT_GT(jacobian_at_corner0(r.value(), h), 0.0) << h;
}

TEST(OvmRoundTrip, MultiComponentAndNonIntegerArrays) {
    VolumeData d = test::make_test_volume(1, 1, 2);
    DataArray vec{"direction", 3, false, {}};
    DataArray wide{"tensor", 5, false, {}};
    DataArray fake_int{"labels", 1, true, {}};
    for (std::size_t h = 0; h < d.hexes.size(); ++h) {
        for (int c = 0; c < 3; ++c) vec.values.push_back(0.1 * static_cast<double>(h) + c);
        for (int c = 0; c < 5; ++c) wide.values.push_back(1.0 / (1.0 + static_cast<double>(h + c)));
        fake_int.values.push_back(0.5 + static_cast<double>(h));  // flagged integer but is not
    }
    d.cell_data = {vec, wide, fake_int};
    std::string text = format_ovm(d, {});
    EXPECT_NE(text.find("CProp vec3d \"direction\""), std::string::npos);
    EXPECT_NE(text.find("CProp double \"tensor[4]\""), std::string::npos);
    EXPECT_NE(text.find("CProp double \"labels\""), std::string::npos);
    auto r = parse_ovm(text, "arrays.ovm");
    ASSERT_TRUE(r.ok()) << r.error().message;
    const DataArray* v = r.value().find_cell_data("direction");
    ASSERT_NE(v, nullptr);
    EXPECT_EQ(v->components, 3);
    EXPECT_EQ(v->values, vec.values);
    const DataArray* t4 = r.value().find_cell_data("tensor[4]");
    ASSERT_NE(t4, nullptr);
    for (std::size_t h = 0; h < d.hexes.size(); ++h) EXPECT_EQ(t4->values[h], wide.values[h * 5 + 4]);
    EXPECT_EQ(r.value().find_cell_data("labels")->values, fake_int.values);
}

TEST(OvmWrite, GridSharesEdgesAndFaces) {
    VolumeData d = test::make_test_volume(3, 3, 3);
    std::string text = format_ovm(d, {});
    // A 3x3x3 grid: 4*4*4 vertices, 3*(3*4*4) edges, 3*(3*3*4) faces.
    EXPECT_NE(text.find("Edges\n144\n"), std::string::npos);
    EXPECT_NE(text.find("Faces\n108\n"), std::string::npos);
    std::istringstream in(text.substr(text.find("Polyhedra\n")));
    std::string keyword;
    int n = 0;
    in >> keyword >> n;
    ASSERT_EQ(n, 27);
    std::map<int, int> halfface_uses, face_uses;
    for (int c = 0; c < n; ++c) {
        int valence = 0;
        in >> valence;
        ASSERT_EQ(valence, 6);
        for (int k = 0; k < 6; ++k) {
            int hf = 0;
            in >> hf;
            ++halfface_uses[hf];
            ++face_uses[hf / 2];
        }
    }
    for (auto [hf, uses] : halfface_uses) EXPECT_EQ(uses, 1) << "half-face " << hf << " is used by two cells";
    int interior = 0;
    for (auto [f, uses] : face_uses) interior += uses == 2;
    EXPECT_EQ(interior, 3 * 2 * 3 * 3);  // 54 interior faces, each seen from both sides
    auto r = parse_ovm(text, "grid.ovm");
    ASSERT_TRUE(r.ok()) << r.error().message;
    test::expect_same_geometry(d, r.value());
}

TEST(OvmRoundTrip, HexesSharingTheirBottomFaceComeBackRotated) {
    VolumeData d;
    for (int z = -1; z <= 1; ++z)
        for (int y = 0; y <= 1; ++y)
            for (int x = 0; x <= 1; ++x) d.points.push_back({double(x), double(y), double(z)});
    auto v = [](int x, int y, int z) { return static_cast<std::int32_t>(x + 2 * y + 4 * (z + 1)); };
    // Upper cube in the usual order; the lower cube uses the same face z = 0 as its bottom.
    d.hexes.push_back({v(0, 0, 0), v(1, 0, 0), v(1, 1, 0), v(0, 1, 0), v(0, 0, 1), v(1, 0, 1), v(1, 1, 1), v(0, 1, 1)});
    d.hexes.push_back({v(0, 0, 0), v(0, 1, 0), v(1, 1, 0), v(1, 0, 0), v(0, 0, -1), v(0, 1, -1), v(1, 1, -1), v(1, 0, -1)});
    ASSERT_GT(jacobian_at_corner0(d, 1), 0.0);
    auto r = parse_ovm(format_ovm(d, {}), "two.ovm");
    ASSERT_TRUE(r.ok()) << r.error().message;
    EXPECT_EQ(r.value().hexes[0], d.hexes[0]);
    const auto& got = r.value().hexes[1];
    bool is_rotation = false;
    for (int s = 0; s < 4; ++s) {
        bool same = true;
        for (int i = 0; i < 4; ++i)
            same = same && got[i] == d.hexes[1][(i + s) % 4] && got[4 + i] == d.hexes[1][4 + (i + s) % 4];
        is_rotation = is_rotation || same;
    }
    EXPECT_TRUE(is_rotation);
    EXPECT_GT(jacobian_at_corner0(r.value(), 1), 0.0);
}

TEST(OvmWrite, RejectsDegenerateHex) {
    VolumeData d = test::make_test_volume(1, 1, 1);
    d.hexes[0][7] = d.hexes[0][6];
    EXPECT_THROW((void)format_ovm(d, {}), std::invalid_argument);
    d.hexes[0][7] = 99;
    EXPECT_THROW((void)format_ovm(d, {}), std::invalid_argument);
}

TEST(OvmWrite, EmptyMeshRoundTrips) {
    VolumeData d;
    auto r = parse_ovm(format_ovm(d, {}), "empty.ovm");
    ASSERT_TRUE(r.ok()) << r.error().message;
    EXPECT_TRUE(r.value().points.empty());
    EXPECT_TRUE(r.value().hexes.empty());
}

// ---- malformed input: each error names the file, the line and the problem ----

TEST(OvmErrors, EmptyFile) {
    expect_error(parse_ovm("", "cube.ovm"), ErrorCode::parse, "cube.ovm: line 1: empty file");
    expect_error(parse_ovm("  \n\n", "cube.ovm"), ErrorCode::parse, "cube.ovm: line 1: empty file");
}

TEST(OvmErrors, Truncated) {
    std::string text = join(cube_lines());
    text = text.substr(0, text.find("4 5 20 12 23"));  // stops before the last face
    expect_error(parse_ovm(text, "cube.ovm"), ErrorCode::parse, "cube.ovm: line 33: unexpected end of file");
    std::string cut = join(cube_lines());
    cut = cut.substr(0, cut.find("2.5"));  // property values missing
    expect_error(parse_ovm(cut, "cube.ovm"), ErrorCode::parse, "cube.ovm: line 39: property 'weight' needs 8 values");
    cut = join(cube_lines());
    cut = cut.substr(0, cut.find("3.5")) + "          \n";  // room enough, but values missing
    expect_error(parse_ovm(cut, "cube.ovm"), ErrorCode::parse, "cube.ovm: line 47: unexpected end of file, expected property value");
}

TEST(OvmErrors, CountsWrong) {
    auto lines = cube_lines();
    lines[2] = "9";  // one vertex too many: "Edges" is read as a coordinate
    expect_error(parse_ovm(join(lines), "cube.ovm"), ErrorCode::parse,
                 "cube.ovm: line 12: expected vertex x coordinate (a number), found 'Edges'");
    lines = cube_lines();
    lines[12] = "11";  // one edge too few
    expect_error(parse_ovm(join(lines), "cube.ovm"), ErrorCode::parse, "cube.ovm: line 25: expected 'Faces', found '3'");
    lines = cube_lines();
    lines[34] = "2";
    expect_error(parse_ovm(join(lines), "cube.ovm"), ErrorCode::parse, "cube.ovm: line 37: ");
    lines = cube_lines();
    lines[26] = "-1";
    expect_error(parse_ovm(join(lines), "cube.ovm"), ErrorCode::parse, "cube.ovm: line 27: face count -1 is out of range");
}

TEST(OvmErrors, HugeCountIsRejectedBeforeAllocating) {
    auto lines = cube_lines();
    lines[2] = "900000000";
    expect_error(parse_ovm(join(lines), "cube.ovm"), ErrorCode::parse,
                 "cube.ovm: line 3: vertex count 900000000 is more than the remaining");
    lines = cube_lines();
    lines[29] = "2000000000 18 10 21 3";
    expect_error(parse_ovm(join(lines), "cube.ovm"), ErrorCode::parse, "cube.ovm: line 30: face valence 2000000000 is");
}

TEST(OvmErrors, IndicesOutOfRange) {
    auto lines = cube_lines();
    lines[35] = "6 1 2 5 6 8 12";
    expect_error(parse_ovm(join(lines), "cube.ovm"), ErrorCode::parse,
                 "cube.ovm: line 36: half-face index 12 is out of range [0, 11]");
    lines = cube_lines();
    lines[28] = "4 8 10 12 24";
    expect_error(parse_ovm(join(lines), "cube.ovm"), ErrorCode::parse,
                 "cube.ovm: line 29: half-edge index 24 is out of range [0, 23]");
    lines = cube_lines();
    lines[15] = "2 8";
    expect_error(parse_ovm(join(lines), "cube.ovm"), ErrorCode::parse,
                 "cube.ovm: line 16: edge vertex index 8 is out of range [0, 7]");
}

TEST(OvmErrors, NotANumber) {
    auto lines = cube_lines();
    lines[5] = "1 nan 0";
    expect_error(parse_ovm(join(lines), "cube.ovm"), ErrorCode::parse, "cube.ovm: line 6: vertex y coordinate is not finite");
    lines = cube_lines();
    lines[6] = "0 1 1e999";
    expect_error(parse_ovm(join(lines), "cube.ovm"), ErrorCode::parse, "cube.ovm: line 7: vertex z coordinate '1e999' overflows");
    lines = cube_lines();
    lines[37] = "seven";
    expect_error(parse_ovm(join(lines), "cube.ovm"), ErrorCode::parse,
                 "cube.ovm: line 38: expected property value (an integer), found 'seven'");
}

TEST(OvmErrors, BrokenTopology) {
    auto lines = cube_lines();
    lines[13] = "0 0";
    expect_error(parse_ovm(join(lines), "cube.ovm"), ErrorCode::parse, "cube.ovm: line 14: edge 0 joins vertex 0 to itself");
    lines = cube_lines();
    lines[27] = "4 0 2 6 4";  // 0->1, 1->2, 3->0, 2->3
    expect_error(parse_ovm(join(lines), "cube.ovm"), ErrorCode::parse, "cube.ovm: line 28: face 0: half-edges 2 and 6 do not join");
    lines = cube_lines();
    lines[35] = "6 1 2 4 6 8 11";  // the +x face seen from inside
    expect_error(parse_ovm(join(lines), "cube.ovm"), ErrorCode::parse,
                 "cube.ovm: line 36: polyhedron 0: its half-faces are not consistently oriented");
}

TEST(OvmErrors, NonHexCells) {
    auto lines = cube_lines();
    lines[35] = "5 1 2 5 6 8";
    expect_error(parse_ovm(join(lines), "cube.ovm"), ErrorCode::unsupported,
                 "cube.ovm: line 36: polyhedron 0 has 5 half-faces; only hexahedra");
    lines = cube_lines();
    lines[35] = "6 1 1 5 6 8 11";  // the bottom twice, no top
    expect_error(parse_ovm(join(lines), "cube.ovm"), ErrorCode::unsupported,
                 "cube.ovm: line 36: polyhedron 0 is not a hexahedron");
}

TEST(OvmErrors, NonQuadFaceInCell) {
    // Add the diagonal edge 0-2 and the triangle 0 1 2, and let the cell use the triangle.
    auto lines = cube_lines();
    lines[12] = "13";
    lines.insert(lines.begin() + 25, "0 2");        // e12, line 26
    lines[27] = "7";                                // face count, line 28
    lines.insert(lines.begin() + 34, "3 0 2 25");   // f6: 0->1->2->0, line 35
    lines[37] = "6 12 2 5 6 8 11";                  // line 38
    expect_error(parse_ovm(join(lines), "cube.ovm"), ErrorCode::unsupported,
                 "cube.ovm: line 38: polyhedron 0 is not a hexahedron: half-face 12 has 3 edges");
}

TEST(OvmRead, DuplicateFaceUsedFromEitherSide) {
    // A second copy of f0 (a valid, if odd, file); using it from the other side is still the cube.
    auto lines = cube_lines();
    lines[26] = "7";
    lines.insert(lines.begin() + 33, "4 4 6 0 2");  // f6 = f0 starting at vertex 2, line 34
    lines[36] = "6 13 2 5 6 8 11";
    auto r = parse_ovm(join(lines), "cube.ovm");
    ASSERT_TRUE(r.ok()) << r.error().message;
    EXPECT_EQ(r.value().hexes[0][0], 2);  // vertex 0 is the first vertex of the first half-face
    EXPECT_GT(jacobian_at_corner0(r.value(), 0), 0.0);
    lines[36] = "6 12 2 5 6 8 11";  // the copy from the wrong side
    expect_error(parse_ovm(join(lines), "cube.ovm"), ErrorCode::parse, "line 37: polyhedron 0: its half-faces are not consistently");
}

TEST(OvmErrors, HeaderAndProperties) {
    auto lines = cube_lines();
    lines[0] = "OVM BINARY";
    expect_error(parse_ovm(join(lines), "cube.ovm"), ErrorCode::unsupported, "cube.ovm: line 1: binary OVM files are not supported");
    lines[0] = "OVM TEXT";
    expect_error(parse_ovm(join(lines), "cube.ovm"), ErrorCode::parse, "cube.ovm: line 1: expected 'ASCII' after 'OVM'");
    lines[0] = "PLY";
    expect_error(parse_ovm(join(lines), "cube.ovm"), ErrorCode::parse, "cube.ovm: line 1: expected 'OVM ASCII' or 'Vertices'");
    lines = cube_lines();
    lines[36] = "CProp string \"label\"";
    expect_error(parse_ovm(join(lines), "cube.ovm"), ErrorCode::unsupported,
                 "cube.ovm: line 37: property 'label' has type 'string'");
    lines[36] = "CProp int material";
    expect_error(parse_ovm(join(lines), "cube.ovm"), ErrorCode::parse, "cube.ovm: line 37: expected a quoted property name");
    lines[36] = "XProp int \"m\"";
    expect_error(parse_ovm(join(lines), "cube.ovm"), ErrorCode::parse, "cube.ovm: line 37: expected a property");
    lines = cube_lines();
    lines.push_back("EProp double \"length\"");
    for (int e = 0; e < 12; ++e) lines.push_back("1.0");
    lines.push_back("HFProp vec2i \"pairs\"");
    for (int e = 0; e < 12; ++e) lines.push_back("1 2");
    lines.push_back("MProp int \"version\"");
    lines.push_back("3");
    auto r = parse_ovm(join(lines), "cube.ovm");
    ASSERT_TRUE(r.ok()) << r.error().message;  // other entities' properties are read and dropped
    EXPECT_EQ(r.value().cell_data.size(), 1u);
    EXPECT_EQ(r.value().point_data.size(), 1u);
}

// What the fuzzer checks, run systematically on the cube: every prefix and every file with one
// line removed gives a mesh or an error naming the file and a line, never a crash.
TEST(OvmErrors, EveryPrefixAndEveryDroppedLine) {
    const auto lines = cube_lines();
    const std::string text = join(lines);
    auto check = [](const std::string& input) {
        auto r = parse_ovm(input, "cube.ovm");
        if (!r.ok()) {
            EXPECT_EQ(r.error().message.rfind("cube.ovm: line ", 0), 0u) << r.error().message;
            return;
        }
        for (const auto& h : r.value().hexes)
            for (std::int32_t v : h) EXPECT_LT(static_cast<std::size_t>(v), r.value().points.size());
    };
    for (std::size_t n = 0; n < text.size(); ++n) check(text.substr(0, n));
    for (std::size_t i = 0; i < lines.size(); ++i) {
        auto fewer = lines;
        fewer.erase(fewer.begin() + static_cast<std::ptrdiff_t>(i));
        check(join(fewer));
    }
}

}  // namespace
}  // namespace hexsheet
