// Tests for libhex/src/io/medit.cpp: MEDIT (.mesh) reading and writing, checked against meshio
// and the real gmsh program where they are installed.
#include "hexsheet/hex/io/medit.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "hex/io/io_test_support.h"
#include "hexsheet/hex/io/gmsh.h"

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

VolumeData read_back(const std::string& content) {
    Result<VolumeData> r = parse_medit(content, "test.mesh");
    if (!r.ok()) ADD_FAILURE() << r.error().message;
    return r.ok() ? std::move(r).value() : VolumeData{};
}

/// The test volume with vertex references (point data "medit:ref") instead of "fixed".
VolumeData make_referenced_volume() {
    VolumeData d = make_test_volume();
    d.point_data[0].name = "medit:ref";
    d.point_data[0].values[5] = 17;
    return d;
}

TEST(MeditRoundTrip, PointsHexesMaterialsAndVertexReferencesSurvive) {
    VolumeData d = make_referenced_volume();
    std::string text = format_medit(d, {});
    EXPECT_EQ(text.rfind("MeshVersionFormatted 2\nDimension 3\n", 0), 0u);
    VolumeData back = read_back(text);
    expect_same_geometry(d, back);
    expect_same_cell_data(d, back, "material");
    ASSERT_NE(back.find_point_data("medit:ref"), nullptr);
    EXPECT_EQ(back.find_point_data("medit:ref")->values, d.point_data[0].values);
    EXPECT_TRUE(back.find_cell_data("material")->integer);
    // Only the references travel: "quality" has no place in the format.
    EXPECT_EQ(back.cell_data.size(), 1u);
}

TEST(MeditRoundTrip, WithoutDataReferencesAreZero) {
    VolumeData d = make_test_volume(1, 2, 1);
    d.cell_data.clear();
    d.point_data.clear();
    VolumeData back = read_back(format_medit(d, {}));
    expect_same_geometry(d, back);
    EXPECT_EQ(back.find_cell_data("material")->values, std::vector<double>(d.hexes.size(), 0.0));
    EXPECT_TRUE(back.point_data.empty());  // all vertex references 0: no "medit:ref"
}

TEST(MeditRoundTrip, EmptyMesh) {
    VolumeData back = read_back(format_medit(VolumeData{}, {}));
    EXPECT_TRUE(back.points.empty());
    EXPECT_TRUE(back.hexes.empty());
}

TEST(MeditWrite, RejectsInconsistentData) {
    VolumeData d = make_test_volume(1, 1, 1);
    d.hexes[0][0] = -1;
    EXPECT_THROW((void)format_medit(d, {}), std::invalid_argument);
    d = make_test_volume(1, 1, 1);
    d.cell_data[0].values[0] = 1e12;
    EXPECT_THROW((void)format_medit(d, {}), std::invalid_argument);
    d = make_test_volume(1, 1, 1);
    d.points[0].x = INFINITY;
    EXPECT_THROW((void)format_medit(d, {}), std::invalid_argument);
}

TEST(MeditRead, CommentsKeywordCaseSkippedSectionsAndSeveralHexSections) {
    const char* text =
        "# written by hand\n"
        "MeshVersionFormatted 1 # single precision\n"
        "Dimension\n3\n"
        "vertices\n10\n"
        "0 0 0 0\n1 0 0 0\n1 1 0 0\n0 1 0 0\n0 0 1 3\n1 0 1 0\n1 1 1 0\n0 1 1 0\n# a comment line\n0 0 2 0\n1 0 2 0\n"
        "Edges 1\n1 2 5\n"
        "Triangles\n1\n1 2 3 7\n"
        "Quadrilaterals\n2\n1 2 3 4 1\n5 6 7 8 2\n"
        "Corners\n1\n1\n"
        "Ridges\n1\n1\n"
        "Identifier\n\"some name\"\n"
        "Tetrahedra\n0\n"
        "Hexaedra\n1\n1 2 3 4 5 6 7 8 4\n"
        "HEXAHEDRA\n1\n5 6 7 8 9 10 7 8 -2\n"
        "End\n"
        "anything after End is ignored\n";
    VolumeData d = read_back(text);
    ASSERT_EQ(d.points.size(), 10u);
    EXPECT_EQ(d.points[9], (Vec3{1, 0, 2}));
    ASSERT_EQ(d.hexes.size(), 2u);
    EXPECT_EQ(d.hexes[1], (std::array<std::int32_t, 8>{4, 5, 6, 7, 8, 9, 6, 7}));
    EXPECT_EQ(d.find_cell_data("material")->values, (std::vector<double>{4, -2}));
    ASSERT_NE(d.find_point_data("medit:ref"), nullptr);
    EXPECT_EQ(d.find_point_data("medit:ref")->values[4], 3.0);
}

TEST(MeditRead, NonHexVolumesAndOtherDimensionsAreUnsupported) {
    const std::string head = "MeshVersionFormatted 2\nDimension 3\nVertices\n4\n0 0 0 0\n1 0 0 0\n0 1 0 0\n0 0 1 0\n";
    for (const char* section : {"Tetrahedra\n1\n1 2 3 4 0\n", "Prisms\n1\n1 2 3 4 1 2 0\n", "Pyramids\n1\n1 2 3 4 1 0\n"}) {
        Result<VolumeData> r = parse_medit(head + section + "End\n", "tet.mesh");
        ASSERT_FALSE(r.ok()) << section;
        EXPECT_EQ(r.error().code, ErrorCode::unsupported);
        EXPECT_NE(r.error().message.find("tet.mesh: line 9: 1 "), std::string::npos) << r.error().message;
    }
    Result<VolumeData> r = parse_medit("MeshVersionFormatted 2\nDimension 2\n", "flat.mesh");
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().code, ErrorCode::unsupported);
    EXPECT_NE(r.error().message.find("flat.mesh: line 2: Dimension 2"), std::string::npos) << r.error().message;
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
    std::size_t at = text.find(from);
    if (at == std::string::npos) throw std::logic_error("test setup: '" + from + "' not found");
    return text.replace(at, from.size(), to);
}

struct Malformed {
    const char* what;
    std::string content;
    std::string fragment;  ///< expected in the message, after "bad.mesh: "
};

TEST(MeditRead, MalformedInputIsRejectedWithLocation) {
    const std::string base =
        "MeshVersionFormatted 2\nDimension 3\nVertices\n8\n"
        "0 0 0 0\n1 0 0 0\n1 1 0 0\n0 1 0 0\n0 0 1 0\n1 0 1 0\n1 1 1 0\n0 1 1 0\n"
        "Hexahedra\n1\n1 2 3 4 5 6 7 8 1\nEnd\n";
    ASSERT_TRUE(parse_medit(base, "ok.mesh").ok());
    const std::vector<Malformed> cases = {
        {"empty", "", "line 1: empty file"},
        {"only comments", "# nothing\n\n", "line 1: empty file"},
        {"not medit", "$MeshFormat\n4.1 0 8\n", "line 1: expected 'MeshVersionFormatted', found '$MeshFormat'"},
        {"version word", replaced(base, "Formatted 2", "Formatted two"), "line 1: expected mesh version (an integer), found 'two'"},
        {"no dimension", replaced(base, "Dimension 3\n", ""), "line 2: Vertices before Dimension"},
        {"second vertices", replaced(base, "Hexahedra", "Vertices\n0\nHexahedra"), "line 13: second Vertices section"},
        {"hexes first", replaced(base, "Vertices\n8\n", "Hexahedra\n0\nVertices\n8\n"), "line 3: Hexahedra before Vertices"},
        {"unknown keyword", replaced(base, "Hexahedra", "Hexahedrons"), "line 13: unknown keyword 'Hexahedrons'"},
        {"missing end", replaced(base, "End\n", ""), "line 16: unexpected end of file, expected 'End'"},
        {"truncated vertices", base.substr(0, base.find("0 1 1 0\nHexa") + 4), "line 4: vertex count 8 exceeds what the remaining 61 bytes"},
        {"truncated vertex", replaced(base, "0 0 0 0\n1 0 0 0", "0.0000 0.0000 0.0000 0\n1 0 0 0").substr(0, base.find("0 1 1 0\nHexa") + 4 + 15),
         "line 12: unexpected end of file, expected z coordinate"},
        {"truncated hexes", base.substr(0, base.find("8 1\nEnd")), "line 14: hexahedron count 1 exceeds what the remaining 15 bytes"},
        {"truncated hex", replaced(base, "Hexahedra\n1\n", "Hexahedra\n1\n    ").substr(0, base.find("8 1\nEnd") + 4),
         "line 15: unexpected end of file, expected vertex index"},
        {"vertex count beyond file", replaced(base, "Vertices\n8", "Vertices\n800"), "line 4: vertex count 800 exceeds what the remaining"},
        {"huge vertex count", replaced(base, "Vertices\n8", "Vertices\n99999999999"), "line 4: number of vertices 99999999999 is out of range"},
        {"negative count", replaced(base, "Vertices\n8", "Vertices\n-8"), "line 4: number of vertices -8 is out of range"},
        {"hex count beyond file", replaced(base, "Hexahedra\n1", "Hexahedra\n2"), "line 14: hexahedron count 2 exceeds"},
        {"skipped count beyond file", replaced(base, "Hexahedra", "Triangles\n1000\nHexahedra"), "line 14: Triangles count 1000 exceeds"},
        {"index 0", replaced(base, "1 2 3 4 5 6 7 8 1", "0 2 3 4 5 6 7 8 1"), "line 15: vertex index 0 is out of range [1, 8]"},
        {"index too big", replaced(base, "1 2 3 4 5 6 7 8 1", "1 2 3 4 5 6 7 9 1"), "line 15: vertex index 9 is out of range [1, 8]"},
        {"index real", replaced(base, "1 2 3 4 5 6 7 8 1", "1 2 3 4 5 6 7 8.0 1"), "line 15: expected vertex index (an integer), found '8.0'"},
        {"nan", replaced(base, "1 1 1 0", "1 nan 1 0"), "line 11: y coordinate is not finite"},
        {"inf", replaced(base, "1 1 1 0", "1 1 -inf 0"), "line 11: z coordinate is not finite"},
        {"overflow", replaced(base, "1 1 1 0", "1e400 1 1 0"), "line 11: x coordinate '1e400' overflows"},
        {"reference real", replaced(base, "1 1 1 0", "1 1 1 0.5"), "line 11: expected vertex reference (an integer), found '0.5'"},
        {"bad skipped value", replaced(base, "Hexahedra", "Corners\n1\nx\nHexahedra"), "line 15: expected value (a number), found 'x'"},
        {"no vertices", "MeshVersionFormatted 2\nDimension 3\nEnd\n", "line 3: no Vertices section before End"},
    };
    for (const Malformed& c : cases) {
        Result<VolumeData> r = parse_medit(c.content, "bad.mesh");
        ASSERT_FALSE(r.ok()) << c.what;
        const std::string& m = r.error().message;
        EXPECT_EQ(r.error().code, ErrorCode::parse) << c.what;
        EXPECT_EQ(m.rfind("bad.mesh: line ", 0), 0u) << c.what << ": " << m;
        EXPECT_NE(m.find(c.fragment), std::string::npos) << c.what << ": expected '" << c.fragment << "' in\n  " << m;
    }
}

TEST(MeditRead, EveryTruncationFailsCleanly) {
    std::string full = format_medit(make_referenced_volume(), {});
    std::size_t end = full.rfind("End") + 3;
    for (std::size_t n = 0; n < full.size(); ++n) {
        Result<VolumeData> r = parse_medit(std::string_view(full).substr(0, n), "cut.mesh");
        if (n >= end) {
            EXPECT_TRUE(r.ok()) << n;
            continue;
        }
        ASSERT_FALSE(r.ok()) << "prefix of " << n << " bytes was accepted";
        EXPECT_EQ(r.error().message.rfind("cut.mesh: line ", 0), 0u) << r.error().message;
    }
}

// ---- real clients -------------------------------------------------------------------------------

TEST(MeditMeshio, ReadsOurFiles) {
    VolumeData d = make_referenced_volume();
    std::filesystem::path path = temp_path("ours.mesh");
    write_file(path, format_medit(d, {}));
    test::expect_meshio_reads(path, d, "medit:ref");
}

TEST(MeditMeshio, WeReadFilesMeshioWrote) {
    if (!test::meshio_available()) GTEST_SKIP() << "python3-meshio is not installed";
    VolumeData d = make_test_volume();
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
    std::filesystem::path out = temp_path("meshio.mesh");
    std::string script =
        "import meshio, numpy as np\n"
        "pts = np.loadtxt('" + points.string() + "')\n"
        "hexes = np.loadtxt('" + hexes.string() + "', dtype=int)\n"
        "mesh = meshio.Mesh(pts, [('hexahedron', hexes)],\n"
        "    point_data={'medit:ref': np.arange(len(pts)) % 3},\n"
        "    cell_data={'medit:ref': [np.arange(len(hexes)) + 10]})\n"
        "meshio.write('" + out.string() + "', mesh)\n";
    std::filesystem::path script_path = temp_path("write.py");
    write_file(script_path, script);
    std::string output;
    ASSERT_EQ(run("/usr/bin/python3 '" + script_path.string() + "'", &output), 0) << output;
    Result<VolumeData> r = parse_medit(read_file(out), "meshio.mesh");
    ASSERT_TRUE(r.ok()) << r.error().message;
    expect_same_geometry(d, r.value());
    std::vector<double> materials;
    for (std::size_t i = 0; i < d.hexes.size(); ++i) materials.push_back(static_cast<double>(i + 10));
    EXPECT_EQ(r.value().find_cell_data("material")->values, materials);
    ASSERT_NE(r.value().find_point_data("medit:ref"), nullptr);
    EXPECT_EQ(r.value().find_point_data("medit:ref")->values[4], 1.0);
}

TEST(MeditGmsh, GmshReadsOurFilesAndWeReadGmshFiles) {
    if (!gmsh_available()) GTEST_SKIP() << "gmsh is not installed (/usr/bin/gmsh)";
    // Ours, converted by gmsh to MSH and read back by our MSH reader.
    VolumeData d = make_referenced_volume();
    std::filesystem::path ours = temp_path("ours.mesh");
    write_file(ours, format_medit(d, {}));
    std::filesystem::path converted = temp_path("converted.msh");
    std::string output;
    ASSERT_EQ(run("/usr/bin/gmsh '" + ours.string() + "' -0 -o '" + converted.string() + "'", &output), 0) << output;
    EXPECT_EQ(output.find("Error"), std::string::npos) << output;
    Result<VolumeData> back = parse_msh(read_file(converted), "converted.msh");
    ASSERT_TRUE(back.ok()) << back.error().message;
    expect_same_geometry(d, back.value(), 1e-15);
    expect_same_cell_data(d, back.value(), "material");  // gmsh maps the references to entities

    // A gmsh-made extruded hex box, written as MEDIT (with its boundary quadrangles).
    std::filesystem::path geo = temp_path("box.geo");
    write_file(geo,
               "Point(1) = {0, 0, 0, 1};\n"
               "l[] = Extrude {1, 0, 0} { Point{1}; Layers{2}; };\n"
               "s[] = Extrude {0, 1, 0} { Line{l[1]}; Layers{3}; Recombine; };\n"
               "v[] = Extrude {0, 0, 1} { Surface{s[1]}; Layers{4}; Recombine; };\n");
    std::filesystem::path box = temp_path("box.mesh");
    ASSERT_EQ(run("/usr/bin/gmsh -3 '" + geo.string() + "' -o '" + box.string() + "'", &output), 0) << output;
    Result<VolumeData> r = parse_medit(read_file(box), "box.mesh");
    ASSERT_TRUE(r.ok()) << r.error().message;
    EXPECT_EQ(r.value().hexes.size(), 24u);
    EXPECT_EQ(r.value().points.size(), 60u);
}

}  // namespace
}  // namespace hexsheet
