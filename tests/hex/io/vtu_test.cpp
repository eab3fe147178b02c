// Tests for libhex/src/io/vtu.cpp: round trips, meshio reading our files and us reading meshio's
// (its default is inline base64 with zlib), every encoding the reader claims (generated here with
// zlib: inline / appended raw / appended base64, compressed or not, UInt32 / UInt64 headers, both
// byte orders), voxels, pieces, and a table of malformed inputs.
#include "hexsheet/hex/io/vtu.h"

#include <gtest/gtest.h>
#include <zlib.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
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

// --- our writer ------------------------------------------------------------------------------

class VtuFormat : public ::testing::TestWithParam<bool> {};

TEST_P(VtuFormat, RoundTripKeepsGeometryAndData) {
    VolumeData d = make_test_volume();
    d.point_data.push_back({"a \"quoted\" <name> & more", 2, false, {}});
    for (std::size_t i = 0; i < 2 * d.points.size(); ++i) d.point_data.back().values.push_back(1.0 / (1.0 + static_cast<double>(i)));
    WriteOptions o;
    o.binary = GetParam();
    std::string text = format_vtu(d, o);
    EXPECT_EQ(text.find("format=\"appended\"") != std::string::npos, GetParam());
    auto r = parse_vtu(text, "round.vtu");
    ASSERT_TRUE(r.ok()) << r.error().message;
    expect_same_geometry(d, r.value(), 0.0);
    expect_same_cell_data(d, r.value(), "material");
    expect_same_cell_data(d, r.value(), "quality");
    expect_same_point_data(d, r.value(), "fixed");
    expect_same_point_data(d, r.value(), "a \"quoted\" <name> & more");
    EXPECT_TRUE(r.value().find_cell_data("material")->integer);
    EXPECT_FALSE(r.value().find_cell_data("quality")->integer);
}

TEST_P(VtuFormat, EmptyMeshRoundTrips) {
    WriteOptions o;
    o.binary = GetParam();
    auto r = parse_vtu(format_vtu(VolumeData{}, o), "empty.vtu");
    ASSERT_TRUE(r.ok()) << r.error().message;
    EXPECT_TRUE(r.value().points.empty());
}

TEST_P(VtuFormat, MeshioReadsOurFile) {
    VolumeData d = make_test_volume();
    WriteOptions o;
    o.binary = GetParam();
    std::filesystem::path path = temp_path("ours.vtu");
    write_file(path, format_vtu(d, o));
    test::expect_meshio_reads(path, d, "material,quality");
}

INSTANTIATE_TEST_SUITE_P(AsciiAndAppended, VtuFormat, ::testing::Values(false, true),
                         [](const auto& info) { return info.param ? std::string("appended") : std::string("ascii"); });

// Found by fuzz/vtu_fuzz.cpp: a name with a NUL (which the reader accepts inside an attribute)
// was written as "&#0;", which no XML parser accepts, so our own output did not read back.
TEST(Vtu, RegressionControlCharactersInNamesAreWrittenAsValidXml) {
    VolumeData d = make_test_volume(1, 1, 1);
    d.cell_data[0].name = std::string("ma\0t\x01\ta", 7);
    for (bool binary : {false, true}) {
        WriteOptions o;
        o.binary = binary;
        std::string text = format_vtu(d, o);
        EXPECT_EQ(text.find("&#0;"), std::string::npos);
        auto r = parse_vtu(text, "names.vtu");
        ASSERT_TRUE(r.ok()) << r.error().message;
        EXPECT_NE(r.value().find_cell_data("ma_t_\ta"), nullptr);
    }
}

TEST(Vtu, WriterRejectsInconsistentData) {
    VolumeData d = make_test_volume(1, 1, 1);
    d.points[2].y = std::nan("");
    EXPECT_THROW((void)format_vtu(d, {}), std::invalid_argument);
}

// --- meshio's files --------------------------------------------------------------------------

struct MeshioVariant {
    const char* name;
    const char* arguments;  ///< for meshio.write
    double tolerance = 0.0;  ///< meshio's ASCII writer prints 11 significant digits
};

class VtuFromMeshio : public ::testing::TestWithParam<MeshioVariant> {};

TEST_P(VtuFromMeshio, WeReadIt) {
    if (!test::meshio_available()) GTEST_SKIP() << "python3-meshio is not installed";
    VolumeData d = make_test_volume();
    std::filesystem::path source = temp_path("source.vtu");
    std::filesystem::path written = temp_path("meshio.vtu");
    write_file(source, format_vtu(d, {}));
    ASSERT_TRUE(run_python("m = meshio.read('" + source.string() + "')\nmeshio.write('" + written.string() + "', m" +
                           GetParam().arguments + ")\n"));
    auto r = parse_vtu(read_file(written), written.string());
    ASSERT_TRUE(r.ok()) << r.error().message;
    expect_same_geometry(d, r.value(), GetParam().tolerance);
    expect_same_cell_data(d, r.value(), "material");
    expect_same_cell_data(d, r.value(), "quality", GetParam().tolerance);
    expect_same_point_data(d, r.value(), "fixed");
}

INSTANTIATE_TEST_SUITE_P(
    Encodings, VtuFromMeshio,
    ::testing::Values(MeshioVariant{"default_zlib", ""}, MeshioVariant{"ascii", ", binary=False", 1e-10},
                      MeshioVariant{"uncompressed", ", compression=None"},
                      MeshioVariant{"zlib_uint64", ", header_type='UInt64'"},
                      MeshioVariant{"uncompressed_uint64", ", compression=None, header_type='UInt64'"}),
    [](const auto& info) { return std::string(info.param.name); });

// --- every encoding, generated here ----------------------------------------------------------

enum class Encoding { inline_base64, appended_raw, appended_base64 };

struct Generated {
    Encoding encoding;
    bool zlib;
    int header_size;  ///< 4 (UInt32) or 8 (UInt64)
    bool big_endian;
};

std::string base64(const std::string& bytes) {
    static const char* alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    for (std::size_t i = 0; i < bytes.size(); i += 3) {
        std::uint32_t b = static_cast<unsigned char>(bytes[i]) << 16;
        if (i + 1 < bytes.size()) b |= static_cast<unsigned char>(bytes[i + 1]) << 8;
        if (i + 2 < bytes.size()) b |= static_cast<unsigned char>(bytes[i + 2]);
        out.push_back(alphabet[(b >> 18) & 63]);
        out.push_back(alphabet[(b >> 12) & 63]);
        out.push_back(i + 1 < bytes.size() ? alphabet[(b >> 6) & 63] : '=');
        out.push_back(i + 2 < bytes.size() ? alphabet[b & 63] : '=');
    }
    return out;
}

/// Writes .vtu files the way VTK's vtkXMLWriter lays them out, in every encoding.
class VtuGenerator {
public:
    explicit VtuGenerator(Generated g) : g_(g) {}

    std::string put(std::uint64_t value, int size) const {
        std::string out;
        for (int i = 0; i < size; ++i) {
            int shift = 8 * (g_.big_endian ? size - 1 - i : i);
            out.push_back(static_cast<char>((value >> shift) & 0xff));
        }
        return out;
    }
    std::string put_double(double v) const { std::uint64_t b; std::memcpy(&b, &v, 8); return put(b, 8); }
    std::string put_float(float v) const { std::uint32_t b; std::memcpy(&b, &v, 4); return put(b, 4); }

    /// The encoded form of one array's bytes (header included).
    std::string encode(const std::string& data) const {
        std::string header, body;
        if (!g_.zlib) {
            header = put(data.size(), g_.header_size);
            body = data;
        } else {
            const std::size_t block = 100;  // small, so that arrays span several blocks
            std::size_t blocks = (data.size() + block - 1) / block;
            header = put(blocks, g_.header_size) + put(block, g_.header_size) + put(data.size() % block, g_.header_size);
            for (std::size_t b = 0; b < blocks; ++b) {
                std::string chunk = data.substr(b * block, block);
                uLongf n = compressBound(chunk.size());
                std::string z(n, '\0');
                compress2(reinterpret_cast<Bytef*>(z.data()), &n, reinterpret_cast<const Bytef*>(chunk.data()), chunk.size(), 6);
                z.resize(n);
                header += put(n, g_.header_size);
                body += z;
            }
        }
        if (g_.encoding == Encoding::appended_raw) return header + body;
        // Compressed arrays are base64-encoded as two runs (header, then data), as VTK does.
        return g_.zlib ? base64(header) + base64(body) : base64(header + body);
    }

    void array(std::string& xml, const char* type, const std::string& name, int components, const std::string& data) {
        xml += "<DataArray type=\"" + std::string(type) + "\" Name=\"" + name + "\" NumberOfComponents=\"" + std::to_string(components) + "\" ";
        std::string encoded = encode(data);
        if (g_.encoding == Encoding::inline_base64) {
            xml += "format=\"binary\">\n" + encoded + "\n</DataArray>\n";
        } else {
            xml += "format=\"appended\" offset=\"" + std::to_string(appended_.size()) + "\"/>\n";
            appended_ += encoded;
        }
    }

    /// Points as Float32 and connectivity as Int32 with 4-byte headers, Float64 / Int64 otherwise.
    std::string file(const VolumeData& d) {
        bool narrow = g_.header_size == 4;
        std::string xml = "<?xml version=\"1.0\"?>\n<!-- generated -->\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"" +
                          std::string(g_.big_endian ? "BigEndian" : "LittleEndian") + "\" header_type=\"" +
                          (narrow ? "UInt32" : "UInt64") + "\"" + (g_.zlib ? " compressor=\"vtkZLibDataCompressor\"" : "") +
                          ">\n<UnstructuredGrid>\n<Piece NumberOfPoints=\"" + std::to_string(d.points.size()) + "\" NumberOfCells=\"" +
                          std::to_string(d.hexes.size()) + "\">\n<Points>\n";
        std::string bytes;
        for (const Vec3& p : d.points)
            for (int c = 0; c < 3; ++c) bytes += narrow ? put_float(static_cast<float>(p[c])) : put_double(p[c]);
        array(xml, narrow ? "Float32" : "Float64", "Points", 3, bytes);
        xml += "</Points>\n<Cells>\n";
        bytes.clear();
        for (const auto& h : d.hexes)
            for (std::int32_t v : h) bytes += put(static_cast<std::uint64_t>(v), narrow ? 4 : 8);
        array(xml, narrow ? "Int32" : "Int64", "connectivity", 1, bytes);
        bytes.clear();
        for (std::size_t c = 1; c <= d.hexes.size(); ++c) bytes += put(8 * c, narrow ? 4 : 8);
        array(xml, narrow ? "UInt32" : "Int64", "offsets", 1, bytes);
        bytes.clear();
        for (std::size_t c = 0; c < d.hexes.size(); ++c) bytes += put(12, 1);
        array(xml, "UInt8", "types", 1, bytes);
        xml += "</Cells>\n<CellData>\n";
        bytes.clear();
        for (double v : d.find_cell_data("material")->values) bytes += put(static_cast<std::uint64_t>(v), 2);
        array(xml, "Int16", "material", 1, bytes);
        bytes.clear();
        for (double v : d.find_cell_data("quality")->values) bytes += put_double(v);
        array(xml, "Float64", "quality", 1, bytes);
        xml += "</CellData>\n</Piece>\n</UnstructuredGrid>\n";
        if (g_.encoding != Encoding::inline_base64)
            xml += std::string("<AppendedData encoding=\"") + (g_.encoding == Encoding::appended_raw ? "raw" : "base64") + "\">\n  _" +
                   appended_ + "\n</AppendedData>\n";
        return xml + "</VTKFile>\n";
    }

private:
    Generated g_;
    std::string appended_;
};

class VtuEncodings : public ::testing::TestWithParam<Generated> {};

TEST_P(VtuEncodings, ReadsEveryEncoding) {
    VolumeData d = make_test_volume(3, 3, 2);
    if (GetParam().header_size == 4)
        for (Vec3& p : d.points) p = {static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z)};
    std::string file = VtuGenerator(GetParam()).file(d);
    auto r = parse_vtu(file, "generated.vtu");
    ASSERT_TRUE(r.ok()) << r.error().message;
    expect_same_geometry(d, r.value(), 0.0);
    expect_same_cell_data(d, r.value(), "material");
    expect_same_cell_data(d, r.value(), "quality");
    EXPECT_TRUE(r.value().find_cell_data("material")->integer);
}

std::vector<Generated> all_encodings() {
    std::vector<Generated> all;
    for (Encoding e : {Encoding::inline_base64, Encoding::appended_raw, Encoding::appended_base64})
        for (bool zlib : {false, true})
            for (int header : {4, 8})
                for (bool big : {false, true}) all.push_back({e, zlib, header, big});
    return all;
}

INSTANTIATE_TEST_SUITE_P(All, VtuEncodings, ::testing::ValuesIn(all_encodings()), [](const auto& info) {
    const Generated& g = info.param;
    std::string name = g.encoding == Encoding::inline_base64 ? "inline" : g.encoding == Encoding::appended_raw ? "raw" : "appended64";
    return name + (g.zlib ? "_zlib" : "_plain") + (g.header_size == 4 ? "_u32" : "_u64") + (g.big_endian ? "_be" : "_le");
});

// --- cells and pieces ------------------------------------------------------------------------

std::string ascii_vtu(const std::string& points, const std::string& connectivity, const std::string& offsets, const std::string& types,
                      std::size_t n_points = 8, std::size_t n_cells = 1) {
    return "<VTKFile type=\"UnstructuredGrid\">\n<UnstructuredGrid>\n<Piece NumberOfPoints=\"" + std::to_string(n_points) +
           "\" NumberOfCells=\"" + std::to_string(n_cells) + "\">\n<Points>\n<DataArray type=\"Float64\" NumberOfComponents=\"3\">\n" +
           points + "\n</DataArray>\n</Points>\n<Cells>\n<DataArray type=\"Int64\" Name=\"connectivity\">\n" + connectivity +
           "\n</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\">\n" + offsets +
           "\n</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\">\n" + types + "\n</DataArray>\n</Cells>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n";
}

const std::string unit_points = "0 0 0 1 0 0 1 1 0 0 1 0 0 0 1 1 0 1 1 1 1 0 1 1";
const std::string unit_hex = "0 1 2 3 4 5 6 7";

TEST(Vtu, VoxelsBecomeHexes) {
    auto r = parse_vtu(ascii_vtu("0 0 0 1 0 0 0 1 0 1 1 0 0 0 1 1 0 1 0 1 1 1 1 1", unit_hex, "8", "11"), "voxel.vtu");
    ASSERT_TRUE(r.ok()) << r.error().message;
    EXPECT_EQ(r.value().hexes[0], (std::array<std::int32_t, 8>{0, 1, 3, 2, 4, 5, 7, 6}));
}

TEST(Vtu, NonHexCellIsUnsupportedWithItsIndex) {
    auto r = parse_vtu(ascii_vtu(unit_points, unit_hex + " 0 1 2 4", "8 12", "12\n10", 8, 2), "mixed.vtu");
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().code, ErrorCode::unsupported);
    EXPECT_EQ(r.error().message, "mixed.vtu: line 18: cell 1 has VTK type 10 (tetra); hexsheet reads hexahedral meshes only");
}

TEST(Vtu, PiecesAreConcatenated) {
    std::string piece = "<Piece NumberOfPoints=\"8\" NumberOfCells=\"1\"><Points><DataArray type=\"Float32\" NumberOfComponents=\"3\">" +
                        unit_points + "</DataArray></Points><Cells><DataArray type=\"Int32\" Name=\"connectivity\">" + unit_hex +
                        "</DataArray><DataArray type=\"Int32\" Name=\"offsets\">8</DataArray><DataArray type=\"Int32\" Name=\"types\">12"
                        "</DataArray></Cells><CellData><DataArray type=\"Int8\" Name=\"id\">-3</DataArray></CellData></Piece>";
    auto r = parse_vtu("<VTKFile type='UnstructuredGrid'><UnstructuredGrid>" + piece + piece + "</UnstructuredGrid></VTKFile>", "pieces.vtu");
    ASSERT_TRUE(r.ok()) << r.error().message;
    ASSERT_EQ(r.value().points.size(), 16u);
    ASSERT_EQ(r.value().hexes.size(), 2u);
    EXPECT_EQ(r.value().hexes[1][0], 8);
    EXPECT_EQ(r.value().find_cell_data("id")->values, (std::vector<double>{-3, -3}));
}

// --- malformed input -------------------------------------------------------------------------

struct Malformed {
    const char* name;
    std::string content;
    const char* fragment;
    ErrorCode code = ErrorCode::parse;
};

std::string with_header(const std::string& attributes, const std::string& body) {
    return "<VTKFile type=\"UnstructuredGrid\" " + attributes + ">\n<UnstructuredGrid>\n" + body + "</UnstructuredGrid>\n</VTKFile>\n";
}

std::vector<Malformed> malformed_inputs() {
    const std::string good = ascii_vtu(unit_points, unit_hex, "8", "12");
    auto replace_in = [](std::string s, const std::string& from, const std::string& to) {
        s.replace(s.find(from), from.size(), to);
        return s;
    };
    auto replace = [&](const std::string& from, const std::string& to) { return replace_in(good, from, to); };
    auto replace_all = [&](std::initializer_list<std::pair<std::string, std::string>> pairs) {
        std::string s = good;
        for (const auto& [from, to] : pairs) s = replace_in(s, from, to);
        return s;
    };
    // An inline binary Points array whose UInt32 header says 10 bytes instead of 192.
    std::string short_header = base64(std::string("\x0a\0\0\0", 4) + std::string(10, '\0'));
    std::string piece_binary = "<Piece NumberOfPoints=\"8\" NumberOfCells=\"0\"><Points><DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"binary\">";
    std::string zlib_piece = "<Piece NumberOfPoints=\"1\" NumberOfCells=\"0\"><Points><DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"binary\">";
    std::string appended_piece = "<Piece NumberOfPoints=\"8\" NumberOfCells=\"0\"><Points><DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"appended\" offset=\"";
    std::string deep;
    for (int i = 0; i < 100; ++i) deep += "<a>";
    return {
        {"empty", "", "line 1: empty file"},
        {"blank", "  \n\n", "line 3: empty file"},
        {"not_xml", "solid cube\n", "line 1: expected an XML element"},
        {"wrong_root", "<?xml version=\"1.0\"?>\n<Mesh/>\n", "line 2: expected <VTKFile>, found <Mesh>"},
        {"polydata", "<VTKFile type=\"PolyData\"><PolyData/></VTKFile>", "line 1: VTKFile type 'PolyData' is not supported", ErrorCode::unsupported},
        {"lz4", with_header("compressor=\"vtkLZ4DataCompressor\"", ""), "compressor 'vtkLZ4DataCompressor' is not supported", ErrorCode::unsupported},
        {"byte_order", with_header("byte_order=\"Middle\"", ""), "line 1: unknown byte_order 'Middle'"},
        {"header_type", with_header("header_type=\"UInt16\"", ""), "line 1: unknown header_type 'UInt16'"},
        {"no_grid", "<VTKFile type=\"UnstructuredGrid\"></VTKFile>", "line 1: <VTKFile> without <UnstructuredGrid>"},
        {"unclosed", "<VTKFile type=\"UnstructuredGrid\">\n<UnstructuredGrid>\n", "line 2: the element <UnstructuredGrid> is not closed"},
        {"mismatched", "<VTKFile type=\"UnstructuredGrid\">\n<UnstructuredGrid>\n</Piece>\n</VTKFile>", "line 3: </Piece> closes <UnstructuredGrid>"},
        {"unquoted", "<VTKFile type=UnstructuredGrid/>", "line 1: expected a quoted value for the attribute type"},
        {"entity", "<VTKFile type=\"Unstructured&nbsp;Grid\"/>", "line 1: unknown XML entity '&nbsp;'"},
        {"too_deep", "<VTKFile type=\"UnstructuredGrid\">" + deep, "nested more than 64 deep"},
        {"bad_count", replace("NumberOfPoints=\"8\"", "NumberOfPoints=\"eight\""), "line 3: NumberOfPoints 'eight' is not a count"},
        {"huge_count", replace("NumberOfPoints=\"8\"", "NumberOfPoints=\"2000000000\""), "line 5: DataArray '' should hold 6000000000 values"},
        {"few_points", replace(unit_points, unit_points.substr(0, unit_points.size() - 2) + "    "), "line 7: DataArray '' has 23 values, expected 24"},
        {"few_points_short_text", replace(unit_points, "0 0 0 1"), "line 5: DataArray '' should hold 24 values, but its text has only 9 characters"},
        {"many_points", replace(unit_points, unit_points + " 5"), "line 6: DataArray '' has more than the expected 24 values"},
        {"nan_point", replace(unit_points, "0 0 0 nan" + unit_points.substr(7)), "line 6: point 1 has a non-finite coordinate"},
        {"word_point", replace("0 0 0 1 0 0", "0 zero 1 0"), "line 6: DataArray '': expected a number, found 'zero'"},
        {"unknown_type", replace("type=\"Float64\"", "type=\"Float16\""), "line 5: DataArray '' has unknown type 'Float16'"},
        {"components", replace("NumberOfComponents=\"3\"", "NumberOfComponents=\"2\""), "line 5: Points must have NumberOfComponents=\"3\""},
        {"index_out_of_range", replace(unit_hex, "0 1 2 3 4 5 6 8"), "line 10: cell 0 refers to point 8, but there are only 8 points"},
        {"offsets_end", replace("\n8\n", "\n7\n"), "line 11: DataArray 'connectivity' has more than the expected 7 values"},
        {"offsets_negative", replace("\n8\n", "\n-8\n"), "line 13: cell offsets decrease at cell 0"},
        {"offsets_huge", replace("\n8\n", "\n900000000000\n"), "line 13: cell offsets end at 900000000000, more than the file can hold"},
        {"seven_points", ascii_vtu(unit_points, "0 1 2 3 4 5 6", "7", "12"), "line 10: cell 0 (hexahedron) has 7 points, expected 8"},
        {"tetra", replace("\n12\n", "\n10\n"), "line 17: cell 0 has VTK type 10 (tetra)", ErrorCode::unsupported},
        {"no_cells", replace_all({{"<Cells>", "<Cellz>"}, {"</Cells>", "</Cellz>"}}), "line 3: <Piece> with cells but without <Cells>"},
        {"bad_base64", with_header("", piece_binary + "AAAA*AAA</DataArray></Points></Piece>"), "byte 175: invalid base64 character '*'"},
        {"short_base64", with_header("", piece_binary + "AAAA</DataArray></Points></Piece>"), "byte 175: base64 data ends early"},
        {"size_mismatch", with_header("", piece_binary + short_header + "</DataArray></Points></Piece>"),
         "byte 171: DataArray '' header says 10 bytes, expected 192"},
        {"zlib_garbage", with_header("compressor=\"vtkZLibDataCompressor\"",
                                     zlib_piece + base64(std::string("\1\0\0\0\x18\0\0\0\0\0\0\0\x08\0\0\0", 16)) + base64("notzlib!") +
                                         "</DataArray></Points></Piece>"),
         "DataArray '' block 0 does not decompress to 24 bytes"},
        {"zlib_bomb_header", with_header("compressor=\"vtkZLibDataCompressor\"",
                                         replace_in(zlib_piece, "\"1\"", "\"100000\"") + base64(std::string("\1\0\0\0\x00\x9f\x24\0\0\0\0\0\x00\0\0\0", 16)) +
                                             "</DataArray></Points></Piece>"),
         "header claims 2400000 bytes from 0 compressed bytes"},
        {"zlib_many_blocks", with_header("compressor=\"vtkZLibDataCompressor\"",
                                         zlib_piece + base64(std::string("\xff\xff\xff\x7f\x18\0\0\0\0\0\0\0", 12)) +
                                             "</DataArray></Points></Piece>"),
         "header announces 2147483647 compressed blocks"},
        {"appended_missing", with_header("", appended_piece + "0\"/></Points></Piece>"), "is appended, but the file has no AppendedData"},
        {"appended_truncated", with_header("", appended_piece + "0\"/></Points></Piece>") + "", "is appended"},
        {"appended_short", "<VTKFile type=\"UnstructuredGrid\"><UnstructuredGrid>" + appended_piece +
                               "0\"/></Points></Piece></UnstructuredGrid><AppendedData encoding=\"raw\">_" + std::string("\xc0\0\0\0", 4) +
                               "abc</AppendedData></VTKFile>",
         "needs 192 bytes, but only 3 remain"},
        {"appended_offset", "<VTKFile type=\"UnstructuredGrid\"><UnstructuredGrid>" + appended_piece +
                                "99\"/></Points></Piece></UnstructuredGrid><AppendedData encoding=\"raw\">_abc</AppendedData></VTKFile>",
         "offset 99 is beyond the end of AppendedData"},
        {"appended_underscore", "<VTKFile type=\"UnstructuredGrid\"><UnstructuredGrid/><AppendedData encoding=\"raw\">abc</AppendedData></VTKFile>",
         "line 1: AppendedData must start with '_'"},
        {"appended_unclosed", "<VTKFile type=\"UnstructuredGrid\"><UnstructuredGrid/><AppendedData encoding=\"raw\">_abc",
         "line 1: <AppendedData> is not closed"},
        {"pieces_differ", with_header("", "<Piece NumberOfPoints=\"0\" NumberOfCells=\"0\"/>\n<Piece NumberOfPoints=\"0\" NumberOfCells=\"0\">"
                                          "<PointData><DataArray type=\"Int32\" Name=\"x\"></DataArray></PointData></Piece>"),
         "line 4: DataArray 'x' appears in piece 1 but not in piece 0"},
    };
}

TEST(Vtu, MalformedInputsFailWithLocation) {
    for (const Malformed& m : malformed_inputs()) {
        SCOPED_TRACE(m.name);
        auto r = parse_vtu(m.content, "bad.vtu");
        ASSERT_FALSE(r.ok());
        EXPECT_EQ(r.error().code, m.code) << r.error().message;
        EXPECT_EQ(r.error().message.rfind("bad.vtu: ", 0), 0u) << r.error().message;
        EXPECT_NE(r.error().message.find(m.fragment), std::string::npos) << r.error().message;
        bool located = r.error().message.find(": line ") != std::string::npos || r.error().message.find(": byte ") != std::string::npos;
        EXPECT_TRUE(located) << r.error().message;
    }
}

TEST(Vtu, EveryTruncationOfAValidFileFailsCleanly) {
    for (bool binary : {false, true}) {
        WriteOptions o;
        o.binary = binary;
        std::string full = format_vtu(make_test_volume(1, 2, 1), o);
        for (std::size_t n = 0; n + 1 < full.size(); n += 5) {
            auto r = parse_vtu(std::string_view(full).substr(0, n), "cut.vtu");
            ASSERT_FALSE(r.ok()) << n;
            EXPECT_EQ(r.error().message.rfind("cut.vtu: ", 0), 0u) << r.error().message;
        }
    }
    for (const Generated& g : all_encodings()) {
        std::string full = VtuGenerator(g).file(make_test_volume(1, 2, 1));
        for (std::size_t n = 0; n + 1 < full.size(); n += 11) {
            auto r = parse_vtu(std::string_view(full).substr(0, n), "cut.vtu");
            ASSERT_FALSE(r.ok()) << n;
        }
    }
}

}  // namespace
}  // namespace hexsheet
