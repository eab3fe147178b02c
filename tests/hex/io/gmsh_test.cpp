// Tests for libhex/src/io/gmsh.cpp: MSH 4.1 ASCII/binary and MSH 2.2 ASCII reading, MSH 4.1
// writing, checked against meshio and the real gmsh program where they are installed.
#include "hexsheet/hex/io/gmsh.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "hex/io/io_test_support.h"

namespace hexsheet {
namespace {

using test::expect_same_cell_data;
using test::expect_same_geometry;
using test::make_test_volume;
using test::temp_path;

std::string read_file(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

void write_file(const std::filesystem::path& path, const std::string& content) {
    std::ofstream out(path, std::ios::binary);
    out << content;
}

/// Runs a shell command, returning its exit status and (in `output`) its stdout and stderr.
int run(const std::string& command, std::string* output = nullptr) {
    FILE* pipe = popen((command + " 2>&1").c_str(), "r");
    if (!pipe) return -1;
    std::string text;
    char buffer[512];
    while (std::fgets(buffer, sizeof buffer, pipe)) text += buffer;
    int status = pclose(pipe);
    if (output) *output = text;
    return status;
}

bool gmsh_available() { return std::filesystem::exists("/usr/bin/gmsh"); }

VolumeData read_back(const std::string& content, const std::string& name = "test.msh") {
    Result<VolumeData> r = parse_msh(content, name);
    if (!r.ok()) ADD_FAILURE() << r.error().message;
    return r.ok() ? std::move(r).value() : VolumeData{};
}

WriteOptions binary_options() {
    WriteOptions o;
    o.binary = true;
    return o;
}

void expect_same_point_data(const VolumeData& a, const VolumeData& b, const std::string& name) {
    const DataArray* x = a.find_point_data(name);
    const DataArray* y = b.find_point_data(name);
    ASSERT_NE(x, nullptr);
    ASSERT_NE(y, nullptr) << "point data '" << name << "' was lost";
    EXPECT_EQ(x->components, y->components);
    EXPECT_EQ(x->values, y->values);
}

// ---- round trips --------------------------------------------------------------------------------

class MshRoundTrip : public ::testing::TestWithParam<bool> {};

TEST_P(MshRoundTrip, PointsHexesMaterialsAndDataSurvive) {
    VolumeData d = make_test_volume();
    WriteOptions o;
    o.binary = GetParam();
    VolumeData back = read_back(format_msh(d, o));
    expect_same_geometry(d, back);  // shortest round-trip decimal or raw doubles: exact
    expect_same_cell_data(d, back, "material");
    expect_same_cell_data(d, back, "quality");
    expect_same_point_data(d, back, "fixed");
    EXPECT_TRUE(back.find_cell_data("material")->integer);
    EXPECT_EQ(back.cell_data.size(), 2u);
    EXPECT_EQ(back.point_data.size(), 1u);
}

TEST_P(MshRoundTrip, MaterialsThatAreNotPositiveIntegersTravelAsElementData) {
    VolumeData d = make_test_volume();
    d.cell_data[0].values[3] = 0;
    d.cell_data[0].values[4] = -7;
    d.cell_data[0].values[5] = 2.5;
    WriteOptions o;
    o.binary = GetParam();
    std::string text = format_msh(d, o);
    EXPECT_EQ(text.find("$PhysicalNames"), std::string::npos);
    VolumeData back = read_back(text);
    expect_same_geometry(d, back);
    expect_same_cell_data(d, back, "material");
    expect_same_cell_data(d, back, "quality");
}

TEST_P(MshRoundTrip, MultiComponentData) {
    VolumeData d = make_test_volume(1, 1, 2);
    DataArray vector{"velocity", 3, false, {}};
    for (std::size_t i = 0; i < d.points.size() * 3; ++i) vector.values.push_back(0.5 * static_cast<double>(i) - 3.25);
    d.point_data.push_back(vector);
    WriteOptions o;
    o.binary = GetParam();
    VolumeData back = read_back(format_msh(d, o));
    expect_same_point_data(d, back, "velocity");
}

TEST_P(MshRoundTrip, WithoutMaterialEveryHexGetsEntityOne) {
    VolumeData d = make_test_volume(2, 1, 1);
    d.cell_data.clear();
    d.point_data.clear();
    WriteOptions o;
    o.binary = GetParam();
    VolumeData back = read_back(format_msh(d, o));
    expect_same_geometry(d, back);
    const DataArray* material = back.find_cell_data("material");
    ASSERT_NE(material, nullptr);
    EXPECT_EQ(material->values, std::vector<double>(d.hexes.size(), 1.0));
}

TEST_P(MshRoundTrip, EmptyMeshAndPointsOnly) {
    WriteOptions o;
    o.binary = GetParam();
    VolumeData empty;
    VolumeData back = read_back(format_msh(empty, o));
    EXPECT_TRUE(back.points.empty());
    EXPECT_TRUE(back.hexes.empty());

    VolumeData points_only;
    points_only.points = {{0, 0, 0}, {1, 2, 3}};
    back = read_back(format_msh(points_only, o));
    expect_same_geometry(points_only, back);
}

INSTANTIATE_TEST_SUITE_P(AsciiAndBinary, MshRoundTrip, ::testing::Bool(),
                         [](const auto& info) { return info.param ? "binary" : "ascii"; });

TEST(MshWrite, RejectsInconsistentData) {
    VolumeData d = make_test_volume(1, 1, 1);
    d.hexes[0][3] = 99;
    EXPECT_THROW((void)format_msh(d, {}), std::invalid_argument);
    d = make_test_volume(1, 1, 1);
    d.cell_data[1].values.pop_back();
    EXPECT_THROW((void)format_msh(d, {}), std::invalid_argument);
    d = make_test_volume(1, 1, 1);
    d.points[2].y = std::nan("");
    EXPECT_THROW((void)format_msh(d, {}), std::invalid_argument);
}

// ---- hand-written files -------------------------------------------------------------------------

// One hex (tags 1..8) in MSH 4.1 ASCII, the base of the malformed-input table.
const char* one_hex_ascii =
    "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n"
    "$Nodes\n1 8 1 8\n3 1 0 8\n1\n2\n3\n4\n5\n6\n7\n8\n"
    "0 0 0\n1 0 0\n1 1 0\n0 1 0\n0 0 1\n1 0 1\n1 1 1\n0 1 1\n$EndNodes\n"
    "$Elements\n1 1 1 1\n3 1 5 1\n1 1 2 3 4 5 6 7 8\n$EndElements\n";

TEST(MshRead, SparseTagsUnsortedBlocksSkippedElementsAndUnknownSections) {
    // Node tags 10..80 in two blocks in reverse order, one of them parametric; a quad and a line
    // to skip, hexes with tags 7 and 3 (read back in tag order), a $Comments section, data on
    // the skipped quad (ignored) and entities with physical tags.
    std::string text =
        "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n"
        "$Comments\nwritten by hand; $Nodes in here is not a section\n$EndComments\n"
        "$PhysicalNames\n1\n3 12 \"steel part\"\n$EndPhysicalNames\n"
        "$Entities\n1 0 0 2\n1 0 0 0 1 5\n"
        "4 0 0 0 1 1 2 1 12 1 -3\n5 0 0 0 1 1 2 0 0\n$EndEntities\n"
        "$Nodes\n2 12 10 120\n"
        "3 4 1 4\n50\n60\n70\n80\n0 0 1 0.1 0.2 0.3\n1 0 1 0 0 0\n1 1 1 0 0 0\n0 1 1 0 0 0\n"
        "2 1 0 8\n10\n20\n30\n40\n90\n100\n110\n120\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n0 0 2\n1 0 2\n1 1 2\n0 1 2\n"
        "$EndNodes\n"
        "$Elements\n4 4 1 9\n"
        "2 1 3 1\n9 10 20 30 40\n"
        "1 1 1 1\n8 10 20\n"
        "3 4 5 1\n7 10 20 30 40 50 60 70 80\n"
        "3 5 5 1\n3 50 60 70 80 90 100 110 120\n"
        "$EndElements\n"
        "$ElementData\n1\n\"density\"\n1\n0.0\n3\n0\n1\n3\n7 1.5\n3 2.5\n9 99\n$EndElementData\n"
        "$NodeData\n1\n\"temperature\"\n0\n3\n0\n1\n1\n110 42\n$EndNodeData\n";
    VolumeData d = read_back(text);
    ASSERT_EQ(d.points.size(), 12u);
    ASSERT_EQ(d.hexes.size(), 2u);
    // Points in node-tag order: 10, 20, ..., 120.
    EXPECT_EQ(d.points[0], (Vec3{0, 0, 0}));
    EXPECT_EQ(d.points[4], (Vec3{0, 0, 1}));
    EXPECT_EQ(d.points[11], (Vec3{0, 1, 2}));
    // Hex tag 3 first.
    EXPECT_EQ(d.hexes[0], (std::array<std::int32_t, 8>{4, 5, 6, 7, 8, 9, 10, 11}));
    EXPECT_EQ(d.hexes[1], (std::array<std::int32_t, 8>{0, 1, 2, 3, 4, 5, 6, 7}));
    const DataArray* material = d.find_cell_data("material");
    ASSERT_NE(material, nullptr);
    EXPECT_EQ(material->values, (std::vector<double>{5, 12}));  // entity 5 has no physical tag
    const DataArray* density = d.find_cell_data("density");
    ASSERT_NE(density, nullptr);
    EXPECT_EQ(density->values, (std::vector<double>{2.5, 1.5}));
    const DataArray* temperature = d.find_point_data("temperature");
    ASSERT_NE(temperature, nullptr);
    EXPECT_EQ(temperature->values[10], 42.0);
    EXPECT_EQ(temperature->values[0], 0.0);
}

TEST(MshRead, OnlyTheFirstTimeStepIsKept) {
    std::string text = std::string(one_hex_ascii) +
                       "$ElementData\n1\n\"p\"\n1\n0\n3\n0\n1\n1\n1 5\n$EndElementData\n"
                       "$ElementData\n1\n\"p\"\n1\n1\n3\n1\n1\n1\n1 6\n$EndElementData\n";
    VolumeData d = read_back(text);
    ASSERT_NE(d.find_cell_data("p"), nullptr);
    EXPECT_EQ(d.find_cell_data("p")->values, std::vector<double>{5});
}

TEST(MshRead, Msh22Ascii) {
    std::string text =
        "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n"
        "$Nodes\n8\n1 0 0 0\n2 1 0 0\n3 1 1 0\n4 0 1 0\n5 0 0 1\n6 1 0 1\n7 1 1 1\n8 0 1 1\n$EndNodes\n"
        "$Elements\n3\n1 3 2 0 4 1 2 3 4\n2 5 2 0 4 1 2 3 4 5 6 7 8\n3 5 3 9 4 0 1 2 3 4 5 6 7 8\n$EndElements\n"
        "$ElementData\n1\n\"q\"\n0\n3\n0\n1\n2\n2 0.5\n3 0.75\n$EndElementData\n";
    VolumeData d = read_back(text);
    ASSERT_EQ(d.hexes.size(), 2u);
    EXPECT_EQ(d.find_cell_data("material")->values, (std::vector<double>{4, 9}));
    EXPECT_EQ(d.find_cell_data("q")->values, (std::vector<double>{0.5, 0.75}));
}

/// Appends `v` big-endian.
template <typename T>
void put_big_endian(std::string& out, T v) {
    unsigned char bytes[sizeof(T)];
    std::memcpy(bytes, &v, sizeof(T));
    if (std::endian::native == std::endian::little) std::reverse(bytes, bytes + sizeof(T));
    out.append(reinterpret_cast<const char*>(bytes), sizeof(T));
}

TEST(MshRead, BigEndianBinary) {
    std::string s = "$MeshFormat\n4.1 1 8\n";
    put_big_endian<std::int32_t>(s, 1);
    s += "\n$EndMeshFormat\n$Nodes\n";
    for (std::uint64_t v : {1, 8, 1, 8}) put_big_endian<std::uint64_t>(s, v);
    for (std::int32_t v : {3, 1, 0}) put_big_endian<std::int32_t>(s, v);
    put_big_endian<std::uint64_t>(s, 8);
    for (std::uint64_t t = 1; t <= 8; ++t) put_big_endian<std::uint64_t>(s, t);
    const double corners[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
    for (const auto& c : corners)
        for (double x : c) put_big_endian<double>(s, x + 0.25);
    s += "\n$EndNodes\n$Elements\n";
    for (std::uint64_t v : {1, 1, 1, 1}) put_big_endian<std::uint64_t>(s, v);
    for (std::int32_t v : {3, 6, 5}) put_big_endian<std::int32_t>(s, v);
    put_big_endian<std::uint64_t>(s, 1);
    for (std::uint64_t v : {1, 1, 2, 3, 4, 5, 6, 7, 8}) put_big_endian<std::uint64_t>(s, v);
    s += "\n$EndElements\n$ElementData\n1\n\"q\"\n0\n3\n0\n1\n1\n";
    put_big_endian<std::int32_t>(s, 1);
    put_big_endian<double>(s, 0.125);
    s += "\n$EndElementData\n";
    VolumeData d = read_back(s);
    ASSERT_EQ(d.points.size(), 8u);
    EXPECT_EQ(d.points[6], (Vec3{1.25, 1.25, 1.25}));
    ASSERT_EQ(d.hexes.size(), 1u);
    EXPECT_EQ(d.hexes[0], (std::array<std::int32_t, 8>{0, 1, 2, 3, 4, 5, 6, 7}));
    EXPECT_EQ(d.find_cell_data("material")->values, std::vector<double>{6});
    EXPECT_EQ(d.find_cell_data("q")->values, std::vector<double>{0.125});
}

TEST(MshRead, NonHexVolumeElementsAreUnsupported) {
    std::string text = one_hex_ascii;
    text.replace(text.find("3 1 5 1\n1 1 2 3 4 5 6 7 8"), 25, "3 1 4 1\n17 1 2 3 4");
    Result<VolumeData> r = parse_msh(text, "tets.msh");
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().code, ErrorCode::unsupported);
    EXPECT_NE(r.error().message.find("tets.msh: line 26: element 17 has type 4 (4-node tetrahedron)"), std::string::npos)
        << r.error().message;

    r = parse_msh("$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$PartitionedEntities\n2\n$EndPartitionedEntities\n", "p.msh");
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().code, ErrorCode::unsupported);
    EXPECT_NE(r.error().message.find("p.msh: line 4: partitioned"), std::string::npos) << r.error().message;

    r = parse_msh("$MeshFormat\n4.0 0 8\n$EndMeshFormat\n", "old.msh");
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().code, ErrorCode::unsupported);
}

// ---- malformed input ----------------------------------------------------------------------------

std::string replaced(std::string text, const std::string& from, const std::string& to) {
    std::size_t at = text.find(from);
    if (at == std::string::npos) throw std::logic_error("test setup: '" + from + "' not found");
    return text.replace(at, from.size(), to);
}

struct Malformed {
    const char* what;
    std::string content;
    std::string fragment;  ///< expected in the message, after "bad.msh: "
};

TEST(MshRead, MalformedInputIsRejectedWithLocation) {
    const std::string base = one_hex_ascii;
    std::string binary = format_msh(make_test_volume(1, 1, 1), binary_options());
    std::size_t nodes = binary.find("$Nodes\n") + 7;  // first byte of the binary node header
    auto patched = [&](std::size_t offset, std::uint64_t value, std::size_t bytes) {
        std::string s = binary;
        std::memcpy(s.data() + offset, &value, bytes);
        return s;
    };
    const std::vector<Malformed> cases = {
        {"empty file", "", "line 1: empty file"},
        {"blank file", "  \n\n", "line 1: empty file"},
        {"not msh", "solid cube\nfacet normal 0 0 1\n", "line 1: expected '$MeshFormat', found 'solid'"},
        {"bad version", replaced(base, "4.1 0 8", "x 0 8"), "line 2: MSH version 'x'"},
        {"bad file type", replaced(base, "4.1 0 8", "4.1 2 8"), "line 2: file-type 2 is out of range"},
        {"second format", replaced(base, "$Nodes", "$MeshFormat\n$Nodes"), "line 4: second $MeshFormat"},
        {"truncated nodes", base.substr(0, base.find("1 1 0\n0 1 0")), "line 5: node count 8 exceeds what the remaining 37 bytes can hold"},
        {"truncated coordinate", replaced(base, "0 0 0\n1 0 0", "0.000000 0.00000 0.000000\n1 0 0").substr(0, base.find("0 1 1\n$EndNodes") + 22),
         "line 22: unexpected end of file, expected y coordinate"},
        {"truncated elements", base.substr(0, base.size() - 20), "line 26: element count 1 exceeds"},
        {"missing end", replaced(base, "$EndElements", ""), "line 29: unexpected end of file, expected $EndElements"},
        {"node count", replaced(base, "1 8 1 8", "1 9 1 9"), "the $Nodes header announces 9 nodes, its blocks hold 8"},
        {"block too big", replaced(base, "3 1 0 8", "3 1 0 9"), "line 6: node blocks hold more nodes than the 8"},
        {"huge node count", replaced(base, "1 8 1 8", "1 99999999999 1 8"), "line 5: number of nodes 99999999999 is out of range"},
        {"count beyond file", replaced(base, "1 8 1 8", "1 2000000 1 8"), "line 5: node count 2000000 exceeds what the remaining"},
        {"huge blocks", replaced(base, "1 8 1 8", "88888888888 8 1 8"), "node block count 88888888888 exceeds"},
        {"nan", replaced(base, "1 1 1\n", "1 nan 1\n"), "line 21: y coordinate is not finite"},
        {"inf", replaced(base, "1 0 1\n", "1 0 inf\n"), "line 20: z coordinate is not finite"},
        {"overflow", replaced(base, "1 0 1\n", "1 0 1e999\n"), "line 20: z coordinate '1e999' overflows"},
        {"word for number", replaced(base, "1 0 1\n", "1 zero 1\n"), "line 20: expected y coordinate (a number), found 'zero'"},
        {"duplicate node tag", replaced(base, "\n7\n8\n", "\n7\n7\n"), "line 4: $Nodes section has node tag 7 twice"},
        {"node tag 0", replaced(base, "\n1\n2\n", "\n0\n2\n"), "line 7: node tag 0 is out of range"},
        {"unknown node", replaced(base, "1 1 2 3 4 5 6 7 8", "1 1 2 3 4 5 6 7 9"), "line 27: element 1 refers to node tag 9, which is not in $Nodes"},
        {"elements first", replaced(base, "$Nodes", "$Elements\n0 0 0 0\n$EndElements\n$Nodes"), "line 4: $Elements before $Nodes"},
        {"element count", replaced(base, "1 1 1 1", "1 2 1 2"), "the $Elements header announces 2 elements, its blocks hold 1"},
        {"element type", replaced(base, "3 1 5 1", "3 1 9999 1"), "line 26: element 1 has type 9999"},
        {"duplicate element", replaced(base, "1 1 1 1\n3 1 5 1\n1 1 2", "2 2 1 2\n2 1 1 1\n1 1 2\n3 1 5 1\n1 1 2"),
         "element tag 1 twice"},
        {"entity dim", replaced(base, "3 1 5 1", "4 1 5 1"), "line 26: entity dimension 4 is out of range"},
        {"garbage section", replaced(base, "$Elements", "Elements"), "line 24: expected a section header"},
        {"unclosed section", base + "$Comments\nhello\n", "line 29: section $Comments is not closed by $EndComments"},
        {"data before elements", replaced(base, "$Elements", "$ElementData\n$Elements"), "line 24: $ElementData before $Elements"},
        {"data tag", base + "$ElementData\n1\n\"q\"\n0\n3\n0\n1\n1\n5 1.0\n$EndElementData\n",
         "line 37: $ElementData 'q' refers to element tag 5, which does not exist"},
        {"node data tag", base + "$NodeData\n1\n\"q\"\n0\n3\n0\n1\n1\n9 1.0\n$EndNodeData\n",
         "line 37: $NodeData 'q' refers to node tag 9, which does not exist"},
        {"data integer tags", base + "$NodeData\n1\n\"q\"\n0\n2\n0\n1\n$EndNodeData\n", "has 2 integer tags, expected at least 3"},
        {"data count", base + "$NodeData\n1\n\"q\"\n0\n3\n0\n1\n1000000\n1 1\n$EndNodeData\n", "line 36: value count 1000000 exceeds"},
        {"data nan", base + "$NodeData\n1\n\"q\"\n0\n3\n0\n1\n1\n1 nan\n$EndNodeData\n", "line 37: data value is not finite"},
        {"data unnamed", base + "$NodeData\n0\n0\n3\n0\n1\n1\n1 1\n$EndNodeData\n", "has no name"},
        {"entities count", replaced(base, "$Nodes", "$Entities\n0 0 0 99999999\n$EndEntities\n$Nodes"), "line 5: entity count 99999999 exceeds"},
        {"physical names", replaced(base, "$Nodes", "$PhysicalNames\n2\n3 1 \"a\"\n$EndPhysicalNames\n$Nodes"),
         "expected physical dimension (an integer), found '$EndPhysicalNames'"},
        {"msh2 element tags", "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n1\n1 0 0 0\n$EndNodes\n$Elements\n1\n1 15 99999 1\n$EndElements\n",
         "line 10: element tag count 99999 exceeds"},
        // Binary files: locations are byte offsets.
        {"binary endianness", patched(binary.find("8\n") + 2, 7, 4), "byte 20: endianness check int is 7"},
        {"binary data size", replaced(binary, "4.1 1 8", "4.1 1 4"), "line 2: binary data-size 4 is not supported"},
        {"binary truncated", binary.substr(0, nodes + 50), "byte " + std::to_string(nodes + 32) + ": node count 8 exceeds"},
        {"binary truncated header", binary.substr(0, nodes + 12),
         "byte " + std::to_string(nodes + 8) + ": unexpected end of file, expected number of nodes (8 bytes)"},
        {"binary huge count", patched(nodes + 8, 0x7fffffffffffull, 8), "byte " + std::to_string(nodes + 8) + ": number of nodes"},
        {"binary count beyond file", patched(nodes + 8, 1000000, 8), "node count 1000000 exceeds"},
        {"binary nan", patched(nodes + 32 + 20 + 8 * 8 + 8, 0x7ff8000000000000ull, 8),
         "byte " + std::to_string(nodes + 32 + 20 + 8 * 8 + 8) + ": y coordinate is not finite"},
        {"binary node tag", patched(nodes + 32 + 20 + 8, 0, 8), "byte " + std::to_string(nodes + 32 + 20 + 8) + ": node tag 0 is out of range"},
        {"binary missing end", replaced(binary, "$EndNodes", "$EndNodez"), "expected '$EndNodes', found '$EndNodez'"},
    };
    for (const Malformed& c : cases) {
        Result<VolumeData> r = parse_msh(c.content, "bad.msh");
        ASSERT_FALSE(r.ok()) << c.what;
        const std::string& m = r.error().message;
        EXPECT_EQ(m.rfind("bad.msh: ", 0), 0u) << c.what << ": " << m;
        EXPECT_TRUE(m.find(": line ") != std::string::npos || m.find(": byte ") != std::string::npos) << c.what << ": " << m;
        EXPECT_NE(m.find(c.fragment), std::string::npos) << c.what << ": expected '" << c.fragment << "' in\n  " << m;
    }
}

// Found by review after fuzzing (fuzz inputs are too small to show it): thousands of tiny
// $NodeData sections, each naming a dense array of 1024 components, used to allocate
// nodes x 1024 doubles apiece, far more memory than the file holds.
TEST(MshRead, RegressionManySmallDataSectionsDoNotAllocateWithoutBound) {
    std::string text = one_hex_ascii;
    for (int i = 0; i < 2000; ++i)
        text += "$NodeData\n1\n\"f" + std::to_string(i) + "\"\n0\n3\n0\n1024\n0\n$EndNodeData\n";
    Result<VolumeData> r = parse_msh(text, "many.msh");
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().code, ErrorCode::unsupported);
    EXPECT_NE(r.error().message.find("many.msh: line "), std::string::npos) << r.error().message;
    EXPECT_NE(r.error().message.find("more than a file of this size justifies"), std::string::npos) << r.error().message;
}

TEST(MshRead, EveryTruncationFailsCleanly) {
    VolumeData d = make_test_volume(1, 2, 1);
    for (bool binary : {false, true}) {
        WriteOptions o;
        o.binary = binary;
        std::string full = format_msh(d, o);
        // A prefix is a valid file only if it ends at a section end after $EndElements.
        std::size_t end_elements = full.find("$EndElements") + std::strlen("$EndElements");
        for (std::size_t n = 0; n < full.size(); ++n) {
            std::string_view prefix = std::string_view(full).substr(0, n);
            Result<VolumeData> r = parse_msh(prefix, "cut.msh");
            std::size_t last = prefix.find_last_not_of(" \n");
            std::size_t line_start = last == std::string_view::npos ? 0 : prefix.rfind('\n', last) + 1;
            bool at_section_end = n >= end_elements && last != std::string_view::npos && full[last + 1] == '\n' &&
                                  prefix.substr(line_start).starts_with("$End");
            if (at_section_end) {
                EXPECT_TRUE(r.ok()) << n << ": " << r.error().message;
                continue;
            }
            ASSERT_FALSE(r.ok()) << (binary ? "binary" : "ascii") << " prefix of " << n << " bytes was accepted";
            EXPECT_EQ(r.error().message.rfind("cut.msh: ", 0), 0u) << r.error().message;
        }
    }
}

// ---- real clients: meshio -----------------------------------------------------------------------

TEST(MshMeshio, ReadsOurAsciiAndBinaryFiles) {
    VolumeData d = make_test_volume();
    for (bool binary : {false, true}) {
        WriteOptions o;
        o.binary = binary;
        std::filesystem::path path = temp_path(binary ? "ours_binary.msh" : "ours_ascii.msh");
        write_file(path, format_msh(d, o));
        test::expect_meshio_reads(path, d, "quality,gmsh:physical");
    }
}

TEST(MshMeshio, WeReadFilesMeshioWrote) {
    if (!test::meshio_available()) GTEST_SKIP() << "python3-meshio is not installed";
    VolumeData d = make_test_volume(2, 2, 1);
    std::filesystem::path points = temp_path("points.txt");
    std::filesystem::path hexes = temp_path("hexes.txt");
    {
        std::ofstream out(points);
        out.precision(17);
        for (const Vec3& p : d.points) out << p.x << " " << p.y << " " << p.z << "\n";
        std::ofstream out_hexes(hexes);
        for (const auto& h : d.hexes)
            for (int i = 0; i < 8; ++i) out_hexes << h[i] << (i == 7 ? "\n" : " ");
    }
    struct Variant {
        const char* file;
        const char* format;
        const char* binary;
    };
    for (const Variant& v : {Variant{"meshio41.msh", "gmsh", "False"}, Variant{"meshio41b.msh", "gmsh", "True"},
                             Variant{"meshio22.msh", "gmsh22", "False"}}) {
        std::filesystem::path out = temp_path(v.file);
        std::string script =
            "import meshio, numpy as np\n"
            "pts = np.loadtxt('" + points.string() + "')\n"
            "hexes = np.loadtxt('" + hexes.string() + "', dtype=int)\n"
            "n = len(pts)\n"
            "m = len(hexes)\n"
            "mesh = meshio.Mesh(pts, [('hexahedron', hexes)],\n"
            "    point_data={'gmsh:dim_tags': np.tile([3, 1], (n, 1)), 'heat': np.arange(n) * 0.5},\n"
            "    cell_data={'gmsh:physical': [np.full(m, 7)], 'gmsh:geometrical': [np.full(m, 1)],\n"
            "               'quality': [np.arange(m) * 0.25]})\n"
            "meshio.write('" + out.string() + "', mesh, file_format='" + v.format + "', binary=" + v.binary + ")\n";
        std::filesystem::path script_path = temp_path(std::string(v.file) + ".py");
        write_file(script_path, script);
        std::string output;
        ASSERT_EQ(run("/usr/bin/python3 '" + script_path.string() + "'", &output), 0) << output;
        Result<VolumeData> r = parse_msh(read_file(out), v.file);
        ASSERT_TRUE(r.ok()) << r.error().message;
        const VolumeData& back = r.value();
        expect_same_geometry(d, back, 1e-15);
        ASSERT_NE(back.find_cell_data("material"), nullptr);
        EXPECT_EQ(back.find_cell_data("material")->values, std::vector<double>(d.hexes.size(), 7.0)) << v.file;
        ASSERT_NE(back.find_cell_data("quality"), nullptr) << v.file;
        EXPECT_EQ(back.find_cell_data("quality")->values[3], 0.75);
        ASSERT_NE(back.find_point_data("heat"), nullptr) << v.file;
        EXPECT_EQ(back.find_point_data("heat")->values[5], 2.5);
    }
}

// ---- real clients: gmsh -------------------------------------------------------------------------

TEST(MshGmsh, GmshChecksAndRewritesOurFiles) {
    if (!gmsh_available()) GTEST_SKIP() << "gmsh is not installed (/usr/bin/gmsh)";
    VolumeData d = make_test_volume();
    for (bool binary : {false, true}) {
        WriteOptions o;
        o.binary = binary;
        std::filesystem::path path = temp_path(binary ? "ours_binary.msh" : "ours_ascii.msh");
        write_file(path, format_msh(d, o));
        std::string output;
        ASSERT_EQ(run("/usr/bin/gmsh -check '" + path.string() + "'", &output), 0) << output;
        EXPECT_NE(output.find(std::to_string(d.hexes.size()) + " elements"), std::string::npos) << output;
        EXPECT_NE(output.find(std::to_string(d.points.size()) + " nodes"), std::string::npos) << output;
        EXPECT_EQ(output.find("Error"), std::string::npos) << output;

        // Gmsh regroups nodes and elements by entity when it saves; tags keep the order.
        std::filesystem::path rewritten = temp_path(binary ? "gmsh_binary.msh" : "gmsh_ascii.msh");
        ASSERT_EQ(run("/usr/bin/gmsh '" + path.string() + "' -0 " + (binary ? "-bin " : "") + "-o '" +
                          rewritten.string() + "'", &output), 0) << output;
        Result<VolumeData> r = parse_msh(read_file(rewritten), rewritten.filename().string());
        ASSERT_TRUE(r.ok()) << r.error().message;
        expect_same_geometry(d, r.value(), 1e-15);
        expect_same_cell_data(d, r.value(), "material");
    }
}

TEST(MshGmsh, WeReadGmshMeshesAndViews) {
    if (!gmsh_available()) GTEST_SKIP() << "gmsh is not installed (/usr/bin/gmsh)";
    // An extruded, recombined 2x3x4 hex box, with physical volume 42.
    std::filesystem::path geo = temp_path("box.geo");
    write_file(geo,
               "Point(1) = {0, 0, 0, 1};\n"
               "l[] = Extrude {1, 0, 0} { Point{1}; Layers{2}; };\n"
               "s[] = Extrude {0, 1, 0} { Line{l[1]}; Layers{3}; Recombine; };\n"
               "v[] = Extrude {0, 0, 1} { Surface{s[1]}; Layers{4}; Recombine; };\n"
               "Physical Volume(42) = {v[1]};\n");
    struct Variant {
        const char* file;
        const char* flags;
    };
    for (const Variant& v : {Variant{"box41.msh", ""}, Variant{"box41b.msh", "-bin"},
                             Variant{"box41_all.msh", "-save_all"}, Variant{"box41b_all.msh", "-bin -save_all"},
                             Variant{"box22.msh", "-format msh22"}}) {
        std::filesystem::path out = temp_path(v.file);
        std::string output;
        ASSERT_EQ(run("/usr/bin/gmsh -3 '" + geo.string() + "' " + v.flags + " -o '" + out.string() + "'", &output), 0)
            << output;
        Result<VolumeData> r = parse_msh(read_file(out), v.file);
        ASSERT_TRUE(r.ok()) << r.error().message;
        EXPECT_EQ(r.value().hexes.size(), 24u) << v.file;
        EXPECT_EQ(r.value().points.size(), 60u) << v.file;
        EXPECT_EQ(r.value().find_cell_data("material")->values, std::vector<double>(24, 42.0)) << v.file;
    }

    // Views: gmsh loads our $ElementData / $NodeData as views and saves them in its own layout
    // (binary, two string tags, an $InterpolationScheme section).
    VolumeData d = make_test_volume();
    std::filesystem::path ours = temp_path("ours.msh");
    write_file(ours, format_msh(d, binary_options()));
    std::filesystem::path script = temp_path("views.geo");
    std::filesystem::path quality = temp_path("quality_view.msh");
    std::filesystem::path fixed = temp_path("fixed_view.msh");
    write_file(script, "Merge \"" + ours.string() + "\";\nPostProcessing.SaveMesh = 1;\nMesh.Binary = 1;\n"
                       "Save View[0] \"" + quality.string() + "\";\nSave View[1] \"" + fixed.string() + "\";\n");
    std::string output;
    ASSERT_EQ(run("/usr/bin/gmsh '" + script.string() + "' -0 -o '" + temp_path("views.geo_unrolled").string() + "'", &output), 0)
        << output;
    Result<VolumeData> q = parse_msh(read_file(quality), "quality_view.msh");
    ASSERT_TRUE(q.ok()) << q.error().message;
    expect_same_geometry(d, q.value(), 1e-15);
    expect_same_cell_data(d, q.value(), "quality");
    expect_same_cell_data(d, q.value(), "material");
    Result<VolumeData> f = parse_msh(read_file(fixed), "fixed_view.msh");
    ASSERT_TRUE(f.ok()) << f.error().message;
    expect_same_point_data(d, f.value(), "fixed");
}

}  // namespace
}  // namespace hexsheet
