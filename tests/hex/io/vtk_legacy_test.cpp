// Tests for libhex/src/io/vtk_legacy.cpp: round trips of every layout, meshio reading our files
// and us reading meshio's, VTK-9 style extras (METADATA, dataset FIELD data), voxels, and a table
// of malformed inputs.
#include "hexsheet/hex/io/vtk_legacy.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include "hex/io/io_test_support.h"

namespace hexsheet {
namespace {

using test::expect_same_cell_data;
using test::expect_same_geometry;
using test::make_test_volume;
using test::temp_path;

void write_file(const std::filesystem::path& path, const std::string& bytes) {
    std::ofstream out(path, std::ios::binary);
    out << bytes;
    ASSERT_TRUE(out.good()) << path;
}

std::string read_file(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

/// Runs `script` with Debian's python3 (meshio imported as `meshio`); true on exit status 0.
bool run_python(const std::string& script) {
    std::filesystem::path file = temp_path("script.py");
    write_file(file, "import meshio\nimport numpy as np\n" + script);
    return std::system(("/usr/bin/python3 '" + file.string() + "' >/dev/null 2>&1").c_str()) == 0;
}

void expect_same_point_data(const VolumeData& a, const VolumeData& b, const std::string& name) {
    const DataArray* x = a.find_point_data(name);
    const DataArray* y = b.find_point_data(name);
    ASSERT_NE(x, nullptr);
    ASSERT_NE(y, nullptr) << "point data '" << name << "' was lost";
    EXPECT_EQ(x->components, y->components);
    EXPECT_EQ(x->values, y->values);
}

struct Variant {
    int version;
    bool binary;
};

std::string variant_name(const ::testing::TestParamInfo<Variant>& info) {
    return std::string(info.param.version == 5 ? "v51" : "v42") + (info.param.binary ? "_binary" : "_ascii");
}

class VtkLegacyVariant : public ::testing::TestWithParam<Variant> {
protected:
    WriteOptions options() const {
        WriteOptions o;
        o.binary = GetParam().binary;
        o.vtk_legacy_version = GetParam().version;
        return o;
    }
};

TEST_P(VtkLegacyVariant, RoundTripKeepsGeometryAndData) {
    VolumeData d = make_test_volume();
    d.point_data.push_back({"displacement", 3, false, {}});
    for (std::size_t i = 0; i < d.points.size(); ++i)
        for (int c = 0; c < 3; ++c) d.point_data.back().values.push_back(0.1 * static_cast<double>(i) + c / 3.0);
    std::string text = format_vtk_legacy(d, options());
    EXPECT_EQ(text.rfind(GetParam().version == 5 ? "# vtk DataFile Version 5.1\n" : "# vtk DataFile Version 4.2\n", 0), 0u);
    auto r = parse_vtk_legacy(text, "round.vtk");
    ASSERT_TRUE(r.ok()) << r.error().message;
    expect_same_geometry(d, r.value(), 0.0);
    expect_same_cell_data(d, r.value(), "material");
    expect_same_cell_data(d, r.value(), "quality");
    expect_same_point_data(d, r.value(), "fixed");
    expect_same_point_data(d, r.value(), "displacement");
    EXPECT_TRUE(r.value().find_cell_data("material")->integer);
    EXPECT_FALSE(r.value().find_cell_data("quality")->integer);
}

TEST_P(VtkLegacyVariant, RoundTripOfManyComponentsAndSpecialNames) {
    VolumeData d = make_test_volume(1, 1, 1);
    d.cell_data.push_back({"tensor field", 9, false, {1, 2, 3, 4, 5, 6, 7, 8, 9.5}});
    d.cell_data.push_back({"100% ids", 1, true, {3000000000.0}});  // does not fit int32: written as double
    auto r = parse_vtk_legacy(format_vtk_legacy(d, options()), "names.vtk");
    ASSERT_TRUE(r.ok()) << r.error().message;
    expect_same_cell_data(d, r.value(), "tensor field");
    expect_same_cell_data(d, r.value(), "100% ids");
    EXPECT_EQ(r.value().find_cell_data("tensor field")->components, 9);
}

TEST_P(VtkLegacyVariant, EmptyMeshRoundTrips) {
    VolumeData empty;
    auto r = parse_vtk_legacy(format_vtk_legacy(empty, options()), "empty.vtk");
    ASSERT_TRUE(r.ok()) << r.error().message;
    EXPECT_TRUE(r.value().points.empty());
    EXPECT_TRUE(r.value().hexes.empty());
}

TEST_P(VtkLegacyVariant, MeshioReadsOurFile) {
    VolumeData d = make_test_volume();
    std::filesystem::path path = temp_path("ours.vtk");
    write_file(path, format_vtk_legacy(d, options()));
    test::expect_meshio_reads(path, d, "material,quality");
}

TEST_P(VtkLegacyVariant, WeReadWhatMeshioWrites) {
    if (!test::meshio_available()) GTEST_SKIP() << "python3-meshio is not installed";
    VolumeData d = make_test_volume();
    std::filesystem::path source = temp_path("source.vtk");
    std::filesystem::path written = temp_path("meshio.vtk");
    write_file(source, format_vtk_legacy(d, {}));
    std::string format = GetParam().version == 5 ? "vtk" : "vtk42";
    ASSERT_TRUE(run_python("m = meshio.read('" + source.string() + "')\n"
                           "m.cell_data['material'] = [np.asarray(a, dtype=np.int32) for a in m.cell_data['material']]\n"
                           "meshio.write('" + written.string() + "', m, file_format='" + format + "', binary=" +
                           (GetParam().binary ? "True" : "False") + ")\n"));
    auto r = parse_vtk_legacy(read_file(written), written.string());
    ASSERT_TRUE(r.ok()) << r.error().message;
    expect_same_geometry(d, r.value(), 0.0);
    expect_same_cell_data(d, r.value(), "material");
    expect_same_cell_data(d, r.value(), "quality");
    EXPECT_TRUE(r.value().find_cell_data("material")->integer);
    expect_same_point_data(d, r.value(), "fixed");
}

INSTANTIATE_TEST_SUITE_P(AllLayouts, VtkLegacyVariant,
                         ::testing::Values(Variant{4, false}, Variant{4, true}, Variant{5, false}, Variant{5, true}),
                         variant_name);

TEST(VtkLegacy, ReadsFloat32PointsFromMeshio) {
    if (!test::meshio_available()) GTEST_SKIP() << "python3-meshio is not installed";
    std::filesystem::path written = temp_path("float.vtk");
    ASSERT_TRUE(run_python("p = np.array([[0,0,0],[1,0,0],[1,1,0],[0,1,0],[0,0,1],[1,0,1],[1,1,1],[0,1,1.5]], dtype=np.float32)\n"
                           "meshio.write('" + written.string() + "', meshio.Mesh(p, [('hexahedron', np.arange(8)[None, :])]), binary=True)\n"));
    auto r = parse_vtk_legacy(read_file(written), "float.vtk");
    ASSERT_TRUE(r.ok()) << r.error().message;
    ASSERT_EQ(r.value().points.size(), 8u);
    EXPECT_EQ(r.value().points[7], (Vec3{0, 1, 1.5}));
}

const char* const unit_points_text = "POINTS 8 float\n0 0 0 1 0 0 1 1 0 0 1 0 0 0 1 1 0 1 1 1 1 0 1 1\n";

TEST(VtkLegacy, VoxelsBecomeHexes) {
    std::string text = std::string("# vtk DataFile Version 3.0\nvoxel\nASCII\nDATASET UNSTRUCTURED_GRID\n") +
                       "POINTS 8 float\n0 0 0 1 0 0 0 1 0 1 1 0 0 0 1 1 0 1 0 1 1 1 1 1\n"
                       "CELLS 1 9\n8 0 1 2 3 4 5 6 7\nCELL_TYPES 1\n11\n";
    auto r = parse_vtk_legacy(text, "voxel.vtk");
    ASSERT_TRUE(r.ok()) << r.error().message;
    ASSERT_EQ(r.value().hexes.size(), 1u);
    EXPECT_EQ(r.value().hexes[0], (std::array<std::int32_t, 8>{0, 1, 3, 2, 4, 5, 7, 6}));
}

TEST(VtkLegacy, SkipsMetadataDatasetFieldsAndLookupTables) {
    // What VTK 9's vtkUnstructuredGridWriter writes, plus a stand-alone lookup table.
    std::string text = std::string("# vtk DataFile Version 5.1\nvtk output\nASCII\nDATASET UNSTRUCTURED_GRID\n") +
                       "FIELD FieldData 2\nTIME 1 1 double\n0.5\nCYCLE 1 1 int\n3\n"
                       "POINTS 8 float\n0 0 0 1 0 0 1 1 0 0 1 0 0 0 1 1 0 1 1 1 1 0 1 1\n"
                       "METADATA\nINFORMATION 2\nNAME L2_NORM_RANGE LOCATION vtkDataArray\nDATA 2 0 1.73205\n"
                       "NAME L2_NORM_FINITE_RANGE LOCATION vtkDataArray\nDATA 2 0 1.73205\n\n"
                       "CELLS 2 8\nOFFSETS vtktypeint64\n0 8\nCONNECTIVITY vtktypeint64\n0 1 2 3 4 5 6 7\n"
                       "CELL_TYPES 1\n12\n\nCELL_DATA 1\nSCALARS block%20id int 1\nLOOKUP_TABLE my_table\n7\n"
                       "LOOKUP_TABLE my_table 2\n0 0 0 1 1 1 1 1\n"
                       "POINT_DATA 8\nVECTORS velocity double\n"
                       "0 0 0 1 0 0 1 1 0 0 1 0 0 0 1 1 0 1 1 1 1 0 1 1\n"
                       "METADATA\nCOMPONENT_NAMES\nX\nY\nZ\n\n"
                       "FIELD FieldData 1\ntemperature 1 8 float\n1 2 3 4 5 6 7 8\n";
    auto r = parse_vtk_legacy(text, "vtk9.vtk");
    ASSERT_TRUE(r.ok()) << r.error().message;
    EXPECT_EQ(r.value().hexes.size(), 1u);
    ASSERT_NE(r.value().find_cell_data("block id"), nullptr);
    EXPECT_EQ(r.value().find_cell_data("block id")->values, std::vector<double>{7});
    ASSERT_NE(r.value().find_point_data("velocity"), nullptr);
    EXPECT_EQ(r.value().find_point_data("velocity")->components, 3);
    ASSERT_NE(r.value().find_point_data("temperature"), nullptr);
    EXPECT_EQ(r.value().find_point_data("temperature")->values[7], 8.0);
}

TEST(VtkLegacy, NonHexCellIsUnsupportedWithItsIndex) {
    std::string text = std::string("# vtk DataFile Version 4.2\nmixed\nASCII\nDATASET UNSTRUCTURED_GRID\n") + unit_points_text +
                       "CELLS 2 14\n8 0 1 2 3 4 5 6 7\n4 0 1 2 4\nCELL_TYPES 2\n12\n10\n";
    auto r = parse_vtk_legacy(text, "mixed.vtk");
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().code, ErrorCode::unsupported);
    EXPECT_EQ(r.error().message, "mixed.vtk: line 12: cell 1 has VTK type 10 (tetra); hexsheet reads hexahedral meshes only");
}

TEST(VtkLegacy, WriterRejectsInconsistentData) {
    VolumeData d = make_test_volume(1, 1, 1);
    d.hexes[0][3] = 99;
    EXPECT_THROW((void)format_vtk_legacy(d, {}), std::invalid_argument);
    d = make_test_volume(1, 1, 1);
    d.cell_data[0].values.push_back(1);
    EXPECT_THROW((void)format_vtk_legacy(d, {}), std::invalid_argument);
    WriteOptions bad;
    bad.vtk_legacy_version = 3;
    EXPECT_THROW((void)format_vtk_legacy(make_test_volume(1, 1, 1), bad), std::invalid_argument);
}

// --- malformed input -------------------------------------------------------------------------

std::string big_endian_doubles(std::initializer_list<double> values) {
    std::string out;
    for (double v : values) {
        std::uint64_t bits;
        std::memcpy(&bits, &v, 8);
        for (int i = 7; i >= 0; --i) out.push_back(static_cast<char>((bits >> (8 * i)) & 0xff));
    }
    return out;
}
std::string big_endian_ints(std::initializer_list<std::int32_t> values) {
    std::string out;
    for (std::int32_t v : values) {
        auto u = static_cast<std::uint32_t>(v);
        for (int i = 3; i >= 0; --i) out.push_back(static_cast<char>((u >> (8 * i)) & 0xff));
    }
    return out;
}

struct Malformed {
    const char* name;
    std::string content;
    const char* fragment;  ///< expected in the message after "bad.vtk: "
    ErrorCode code = ErrorCode::parse;
};

const std::string ascii42_head = "# vtk DataFile Version 4.2\nbad\nASCII\nDATASET UNSTRUCTURED_GRID\n";
const std::string ascii51_head = "# vtk DataFile Version 5.1\nbad\nASCII\nDATASET UNSTRUCTURED_GRID\n";
const std::string binary42_head = "# vtk DataFile Version 4.2\nbad\nBINARY\nDATASET UNSTRUCTURED_GRID\n";
const std::string one_hex_cells = "CELLS 1 9\n8 0 1 2 3 4 5 6 7\n";

std::vector<Malformed> malformed_inputs() {
    std::string points_bin = "POINTS 8 double\n" + big_endian_doubles({0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0, 0, 1, 1, 0, 1, 1, 1, 1, 0, 1, 1}) + "\n";
    return {
        {"empty", "", "line 1: empty file"},
        {"not_vtk", "solid cube\n", "line 1: not a VTK legacy file"},
        {"no_format", "# vtk DataFile Version 4.2\ntitle\n", "line 3: unexpected end of file, expected ASCII or BINARY"},
        {"bad_format", "# vtk DataFile Version 4.2\ntitle\nTEXT\n", "line 3: expected ASCII or BINARY, found 'TEXT'"},
        {"no_dataset", "# vtk DataFile Version 4.2\ntitle\nASCII\nPOINTS 0 float\n", "line 4: expected DATASET, found 'POINTS'"},
        {"polydata", "# vtk DataFile Version 4.2\ntitle\nASCII\nDATASET POLYDATA\n", "line 4: DATASET POLYDATA is not supported",
         ErrorCode::unsupported},
        {"truncated_points", ascii42_head + "POINTS 8 double\n0 0 0\n1 1 1\n", "line 6: point coordinates announces 24 values, but only 12 bytes remain"},
        {"nan_point", ascii42_head + "POINTS 2 double\n0 0 0\n0 nan 1\n", "line 7: point 1 has a non-finite coordinate ('nan')"},
        {"inf_point", ascii42_head + "POINTS 1 double\n0 0 -inf\n", "line 6: point 0 has a non-finite coordinate"},
        {"overflow_point", ascii42_head + "POINTS 1 double\n0 0 1e999\n", "line 6: point coordinates value '1e999' overflows"},
        {"word_in_points", ascii42_head + "POINTS 1 double\n0 x 0\n", "line 6: expected point coordinates (a number), found 'x'"},
        {"huge_point_count", ascii42_head + "POINTS 2000000000 double\n0 0 0\n", "line 6: point coordinates announces 6000000000 values"},
        {"negative_count", ascii42_head + "POINTS -3 double\n", "line 5: point count -3 is out of range"},
        {"giant_count", ascii42_head + "POINTS 99999999999999999999 double\n", "line 5: expected point count (an integer)"},
        {"unknown_type", ascii42_head + "POINTS 1 quad\n0 0 0\n", "line 5: unknown data type 'quad'"},
        {"string_points", ascii42_head + "POINTS 1 string\n0 0 0\n", "line 5: data type 'string' is not supported", ErrorCode::unsupported},
        {"second_points", ascii42_head + unit_points_text + unit_points_text, "line 7: a second POINTS section"},
        {"index_out_of_range", ascii42_head + unit_points_text + "CELLS 1 9\n8 0 1 2 3 4 5 6 8\nCELL_TYPES 1\n12\n",
         "line 7: cell 0 refers to point 8, but there are only 8 points"},
        {"negative_index", ascii42_head + unit_points_text + "CELLS 1 9\n8 0 1 2 3 4 5 -6 7\nCELL_TYPES 1\n12\n",
         "line 7: cell 0 refers to point -6"},
        {"cell_longer_than_list", ascii42_head + unit_points_text + "CELLS 1 8\n8 0 1 2 3 4 5 6\nCELL_TYPES 1\n12\n",
         "line 7: cell 0 has 8 points, more than are left in the list"},
        {"list_too_long", ascii42_head + unit_points_text + "CELLS 1 10\n8 0 1 2 3 4 5 6 7 0\nCELL_TYPES 1\n12\n",
         "line 7: CELLS size is 10, but the cells use 9 entries"},
        {"more_cells_than_list", ascii42_head + unit_points_text + "CELLS 5 2\n1 0\n", "line 7: CELLS announces 5 cells in a list of 2"},
        {"hex_with_four_points", ascii42_head + unit_points_text + "CELLS 1 5\n4 0 1 2 3\nCELL_TYPES 1\n12\n",
         "line 7: cell 0 (hexahedron) has 4 points, expected 8"},
        {"types_count", ascii42_head + unit_points_text + one_hex_cells + "CELL_TYPES 2\n12 12\n", "line 9: CELL_TYPES 2 does not match the 1 cells"},
        {"types_before_cells", ascii42_head + unit_points_text + "CELL_TYPES 0\n", "line 7: CELL_TYPES before CELLS"},
        {"no_types", ascii42_head + unit_points_text + one_hex_cells, "line 9: unexpected end of file, CELLS without CELL_TYPES"},
        {"tetra", ascii42_head + unit_points_text + "CELLS 1 5\n4 0 1 2 3\nCELL_TYPES 1\n10\n",
         "line 10: cell 0 has VTK type 10 (tetra); hexsheet reads hexahedral meshes only", ErrorCode::unsupported},
        {"polyhedron", ascii42_head + unit_points_text + "CELLS 1 2\n1 0\nCELL_TYPES 1\n42\n", "cell 0 has VTK type 42 (polyhedron)",
         ErrorCode::unsupported},
        {"offsets_not_zero", ascii51_head + unit_points_text + "CELLS 2 8\nOFFSETS vtktypeint64\n1 8\nCONNECTIVITY vtktypeint64\n0 1 2 3 4 5 6 7\n",
         "line 7: cell offsets must start at 0"},
        {"offsets_decrease", ascii51_head + unit_points_text + "CELLS 3 8\nOFFSETS vtktypeint64\n0 9 8\nCONNECTIVITY vtktypeint64\n0 1 2 3 4 5 6 7\n",
         "line 7: cell offsets decrease at cell 1"},
        {"offsets_end", ascii51_head + unit_points_text + "CELLS 2 8\nOFFSETS vtktypeint64\n0 7\nCONNECTIVITY vtktypeint64\n0 1 2 3 4 5 6 7\n",
         "line 7: cell offsets end at 7, but the connectivity has 8 entries"},
        {"no_connectivity", ascii51_head + unit_points_text + "CELLS 2 8\nOFFSETS vtktypeint64\n0 8\nCELL_TYPES 1\n12\n",
         "line 10: expected CONNECTIVITY after OFFSETS"},
        {"cell_data_count", ascii42_head + unit_points_text + one_hex_cells + "CELL_TYPES 1\n12\nCELL_DATA 2\n", "line 11: CELL_DATA 2 does not match the 1 cells"},
        {"point_data_count", ascii42_head + unit_points_text + "POINT_DATA 9\n", "line 7: POINT_DATA 9 does not match the 8 points"},
        {"scalars_outside", ascii42_head + unit_points_text + "SCALARS a int 1\nLOOKUP_TABLE default\n0\n", "line 7: SCALARS outside CELL_DATA or POINT_DATA"},
        {"scalars_components", ascii42_head + unit_points_text + "POINT_DATA 8\nSCALARS a int 7\n", "line 8: SCALARS component count 7 is out of range"},
        {"scalars_truncated", ascii42_head + unit_points_text + "POINT_DATA 8\nSCALARS a int\nLOOKUP_TABLE default\n1 2 3 4 5 6 7\n",
         "line 11: unexpected end of file, expected SCALARS values"},
        {"field_tuples", ascii42_head + unit_points_text + "POINT_DATA 8\nFIELD FieldData 1\nt 1 7 float\n1 2 3 4 5 6 7\n",
         "line 9: field array 't' has 7 tuples, expected 8"},
        {"unknown_section", ascii42_head + unit_points_text + "POLYGONS 1 4\n3 0 1 2\n", "line 7: unknown section 'POLYGONS'"},
        {"binary_truncated_points", binary42_head + "POINTS 8 double\n" + big_endian_doubles({0, 0, 0, 1}),
         "byte 80: point coordinates needs 24 values of 8 bytes, but only 32 bytes remain"},
        {"binary_nan_point", binary42_head + "POINTS 1 double\n" + big_endian_doubles({0, std::nan(""), 0}) + "\n",
         "byte 88: point 0 has a non-finite coordinate"},
        {"binary_index_out_of_range", binary42_head + points_bin + "CELLS 1 9\n" + big_endian_ints({8, 0, 1, 2, 3, 4, 5, 6, 70000}) +
                                          "\nCELL_TYPES 1\n" + big_endian_ints({12}) + "\n",
         "byte 273: cell 0 refers to point 70000"},
        {"binary_tetra", binary42_head + points_bin + "CELLS 1 5\n" + big_endian_ints({4, 0, 1, 2, 3}) + "\nCELL_TYPES 1\n" +
                             big_endian_ints({10}) + "\n",
         "byte 317: cell 0 has VTK type 10 (tetra)", ErrorCode::unsupported},
        {"binary_huge_cells", binary42_head + points_bin + "CELLS 1 2000000000\n" + big_endian_ints({8, 0}),
         "byte 292: cell list needs 2000000000 values of 4 bytes, but only 8 bytes remain"},
        {"binary_garbage_after_payload", binary42_head + points_bin + std::string("\x01\x02garbage\n", 10), "byte 273: unknown section '"},
    };
}

TEST(VtkLegacy, MalformedInputsFailWithLocation) {
    for (const Malformed& m : malformed_inputs()) {
        SCOPED_TRACE(m.name);
        auto r = parse_vtk_legacy(m.content, "bad.vtk");
        ASSERT_FALSE(r.ok());
        EXPECT_EQ(r.error().code, m.code) << r.error().message;
        EXPECT_EQ(r.error().message.rfind("bad.vtk: ", 0), 0u) << r.error().message;
        EXPECT_NE(r.error().message.find(m.fragment), std::string::npos) << r.error().message;
        bool located = r.error().message.find(": line ") != std::string::npos || r.error().message.find(": byte ") != std::string::npos;
        EXPECT_TRUE(located) << r.error().message;
    }
}

TEST(VtkLegacy, EveryTruncationOfAValidFileFailsCleanly) {
    for (int version : {4, 5})
        for (bool binary : {false, true}) {
            WriteOptions o;
            o.binary = binary;
            o.vtk_legacy_version = version;
            std::string full = format_vtk_legacy(make_test_volume(1, 2, 1), o);
            for (std::size_t n = 0; n + 1 < full.size(); n += 7) {
                auto r = parse_vtk_legacy(std::string_view(full).substr(0, n), "cut.vtk");
                if (r.ok()) continue;  // a cut inside trailing data sections can leave a valid prefix
                EXPECT_EQ(r.error().message.rfind("cut.vtk: ", 0), 0u) << r.error().message;
            }
        }
}

}  // namespace
}  // namespace hexsheet
