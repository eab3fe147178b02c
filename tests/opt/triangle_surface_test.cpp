// Tests of TriangleSurface (libopt/src/triangle_surface.cpp): closest points, normals, reading
// through OpenMesh, the boundary of a hex mesh, errors.
#include <cstring>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <thread>

#include "opt/opt_test_support.h"
#include "hexsheet/hex/grid.h"
#include "hexsheet/opt/triangle_surface.h"
#include "surface_cases.h"

namespace hexsheet {
namespace {


// The unit square in z = 0, counter-clockwise seen from +z: triangle 0 below the diagonal y = x,
// triangle 1 above it.
TriangleSurface unit_square() {
    return TriangleSurface::from_triangles({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}}, {{{0, 1, 2}}, {{0, 2, 3}}}).value();
}

std::filesystem::path temp_path(const std::string& file_name) {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    const std::filesystem::path dir =
        std::filesystem::temp_directory_path() / "hexsheet_tests" / (std::string(info->test_suite_name()) + "." + info->name());
    std::filesystem::create_directories(dir);
    return dir / file_name;
}

void write_file(const std::filesystem::path& path, const std::string& text) {
    std::ofstream out(path);
    out << text;
}

TEST(TriangleSurface, ClosestPointAboveTheSquare) {
    const TriangleSurface s = unit_square();
    const SurfacePoint above = s.closest({0.25, 0.75, 2.0});
    expect_vec_near(above.point, {0.25, 0.75, 0.0});
    expect_vec_near(above.normal, {0, 0, 1});
    EXPECT_EQ(above.triangle, 1);
    EXPECT_NEAR(above.distance, 2.0, 1e-12);

    const SurfacePoint below = s.closest({0.7, 0.2, -3.0});
    expect_vec_near(below.point, {0.7, 0.2, 0.0});
    expect_vec_near(below.normal, {0, 0, 1});  // the winding's side, whichever side the query is on
    EXPECT_EQ(below.triangle, 0);
    EXPECT_NEAR(below.distance, 3.0, 1e-12);
}

TEST(TriangleSurface, ClosestPointOutsideIsOnTheBorder) {
    const TriangleSurface s = unit_square();
    const SurfacePoint side = s.closest({2.0, 0.5, -1.0});
    expect_vec_near(side.point, {1.0, 0.5, 0.0});
    EXPECT_NEAR(side.distance, std::sqrt(2.0), 1e-12);
    const SurfacePoint corner = s.closest({-1.0, 2.0, 0.0});
    expect_vec_near(corner.point, {0.0, 1.0, 0.0});
    EXPECT_NEAR(corner.distance, std::sqrt(2.0), 1e-12);
    EXPECT_EQ(corner.triangle, 1);  // only triangle 1 holds the corner (0, 1, 0)
}

TEST(TriangleSurface, AreaAndBoundingBox) {
    const TriangleSurface s = unit_square();
    EXPECT_NEAR(s.area(), 1.0, 1e-15);
    EXPECT_NEAR(s.bounding_box_diagonal(), std::sqrt(2.0), 1e-15);
    EXPECT_EQ(s.points().size(), 4u);
    ASSERT_EQ(s.triangles().size(), 2u);
    EXPECT_EQ(s.triangles()[1][2], 3);
}

TEST(TriangleSurface, BoundingBoxIgnoresUnusedPoints) {
    const TriangleSurface s =
        TriangleSurface::from_triangles({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {100, 100, 100}}, {{{0, 1, 2}}}).value();
    EXPECT_NEAR(s.bounding_box_diagonal(), std::sqrt(2.0), 1e-15);
    EXPECT_NEAR(s.area(), 0.5, 1e-15);
}

TEST(TriangleSurface, DegenerateTriangleGivesDistanceButNoNormal) {
    // Collinear, listed from +x to -x: the segment is the edge from point 0 to point 2.
    const TriangleSurface s = TriangleSurface::from_triangles({{2, 0, 0}, {1, 0, 0}, {0, 0, 0}}, {{{0, 1, 2}}}).value();
    for (double x : {0.25, 0.5, 1.5, 1.75}) {
        const SurfacePoint c = s.closest({x, 1.0, 0.0});
        expect_vec_near(c.point, {x, 0.0, 0.0});
        expect_vec_near(c.normal, {0, 0, 0});
        EXPECT_EQ(c.triangle, 0);
        EXPECT_NEAR(c.distance, 1.0, 1e-12);
    }
    EXPECT_EQ(s.area(), 0.0);
}

TEST(TriangleSurface, ProperTriangleWinsOverDegenerateOneAtTheSameDistance) {
    // The square plus a zero-area triangle along its edge y = 0.
    const TriangleSurface s = TriangleSurface::from_triangles({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0.5, 0, 0}},
                                                              {{{0, 1, 4}}, {{0, 1, 2}}, {{0, 2, 3}}})
                                  .value();
    const SurfacePoint c = s.closest({0.5, -1.0, 1.0});
    expect_vec_near(c.point, {0.5, 0.0, 0.0});
    EXPECT_EQ(c.triangle, 1);
    expect_vec_near(c.normal, {0, 0, 1});
}

TEST(TriangleSurface, HintedQueryFindsAClosestPointWhateverTheHint) {
    // A torus (curved, with a hole: the closest point jumps across it) plus one degenerate
    // triangle; hints right, wrong, far, degenerate, out of range and none.
    cases::TriangleArrays t = cases::torus(1.0, 0.3, 24, 12);
    t.points.push_back({0.0, 0.0, 0.5});
    t.points.push_back({0.0, 0.0, 0.7});
    t.points.push_back({0.0, 0.0, 0.9});
    const auto n = static_cast<std::int32_t>(t.points.size());
    t.triangles.push_back({n - 3, n - 2, n - 1});
    const std::int32_t triangles = static_cast<std::int32_t>(t.triangles.size());
    const TriangleSurface s = TriangleSurface::from_triangles(t.points, t.triangles).value();
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> coordinate(-1.6, 1.6);
    std::uniform_int_distribution<std::int32_t> any(-3, triangles + 3);
    for (int i = 0; i < 2000; ++i) {
        const Vec3 p{coordinate(rng), coordinate(rng), 0.5 * coordinate(rng)};
        const SurfacePoint plain = s.closest(p);
        for (std::int32_t hint : {plain.triangle, any(rng), triangles - 1, -1, triangles + 7}) {
            const SurfacePoint hinted = s.closest(p, hint);
            ASSERT_NEAR(hinted.distance, plain.distance, 1e-12) << "point " << i << ", hint " << hint;
            EXPECT_NEAR(length(hinted.point - p), hinted.distance, 1e-12);
            ASSERT_GE(hinted.triangle, 0);
            // The point lies on the triangle it names.
            const auto& tri = t.triangles[static_cast<std::size_t>(hinted.triangle)];
            const Vec3 a = t.points[static_cast<std::size_t>(tri[0])], b = t.points[static_cast<std::size_t>(tri[1])],
                       c = t.points[static_cast<std::size_t>(tri[2])];
            const Vec3 normal = cross(b - a, c - a);
            if (length(normal) > 1e-9) {
                EXPECT_NEAR(dot(hinted.point - a, normal / length(normal)), 0.0, 1e-9);
                EXPECT_NEAR(length(cross(b - a, hinted.point - a)) + length(cross(c - b, hinted.point - b)) + length(cross(a - c, hinted.point - c)),
                            length(normal), 1e-9);
            }
        }
    }
}

TEST(TriangleSurface, FromTrianglesErrors) {
    auto no_triangles = TriangleSurface::from_triangles({{0, 0, 0}}, {});
    ASSERT_FALSE(no_triangles.ok());
    EXPECT_NE(no_triangles.error().message.find("no triangles"), std::string::npos) << no_triangles.error().message;

    auto out_of_range = TriangleSurface::from_triangles({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {{{0, 1, 3}}});
    ASSERT_FALSE(out_of_range.ok());
    EXPECT_EQ(out_of_range.error().code, ErrorCode::invalid);
    EXPECT_NE(out_of_range.error().message.find("out of range"), std::string::npos) << out_of_range.error().message;

    auto negative = TriangleSurface::from_triangles({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {{{0, -1, 2}}});
    EXPECT_FALSE(negative.ok());

    auto nan = TriangleSurface::from_triangles({{0, 0, 0}, {1, std::numeric_limits<double>::quiet_NaN(), 0}, {0, 1, 0}}, {{{0, 1, 2}}});
    ASSERT_FALSE(nan.ok());
    EXPECT_NE(nan.error().message.find("non-finite"), std::string::npos) << nan.error().message;
    EXPECT_NE(nan.error().message.find("point 1"), std::string::npos) << nan.error().message;
}

TEST(TriangleSurface, ReadOffSplitsTheQuad) {
    const auto path = temp_path("square.off");
    write_file(path, "OFF\n4 1 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n");
    auto s = TriangleSurface::read(path.string());
    ASSERT_TRUE(s.ok()) << s.error().message;
    EXPECT_EQ(s.value().triangles().size(), 2u);
    EXPECT_EQ(s.value().points().size(), 4u);
    EXPECT_NEAR(s.value().area(), 1.0, 1e-12);
    const SurfacePoint c = s.value().closest({0.5, 0.25, 1.0});
    expect_vec_near(c.point, {0.5, 0.25, 0.0});
    expect_vec_near(c.normal, {0, 0, 1});
}

TEST(TriangleSurface, ReadOffAfterCommentLines) {
    // As CGAL's tools write OFF: a block of comments before the header, and more among the lists.
    const auto path = temp_path("commented.off");
    write_file(path, "# Output of a CGAL tool\n#CBP\n# ENDCBP\n\nOFF\n4 2 0\n\n# 4 vertices\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n"
                     "# 2 facets\n3 0 1 2\n3 0 2 3\n");
    auto s = TriangleSurface::read(path.string());
    ASSERT_TRUE(s.ok()) << s.error().message;
    EXPECT_EQ(s.value().triangles().size(), 2u);
    EXPECT_NEAR(s.value().area(), 1.0, 1e-12);
    // Comments before a header that is not OFF still fail, naming the file.
    const auto bad = temp_path("commented_bad.off");
    write_file(bad, "# nothing here\nPLY\n1 0 0\n");
    auto b = TriangleSurface::read(bad.string());
    ASSERT_FALSE(b.ok());
    EXPECT_NE(b.error().message.find(bad.string()), std::string::npos) << b.error().message;
}

TEST(TriangleSurface, ReadObjTetrahedron) {
    const auto path = temp_path("tet.OBJ");  // the extension is matched without case
    write_file(path, "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n");
    auto s = TriangleSurface::read(path.string());
    ASSERT_TRUE(s.ok()) << s.error().message;
    EXPECT_EQ(s.value().triangles().size(), 4u);
    // Three right triangles of area 1/2 and one equilateral triangle of side sqrt(2).
    EXPECT_NEAR(s.value().area(), 1.5 + std::sqrt(3.0) / 2.0, 1e-12);
    const SurfacePoint c = s.value().closest({0.25, 0.25, -1.0});
    expect_vec_near(c.point, {0.25, 0.25, 0.0});
    expect_vec_near(c.normal, {0, 0, -1});  // faces wound outward
}

TEST(TriangleSurface, ReadMissingFileNamesThePath) {
    const std::string path = (std::filesystem::temp_directory_path() / "hexsheet_tests" / "no_such_surface.off").string();
    auto s = TriangleSurface::read(path);
    ASSERT_FALSE(s.ok());
    EXPECT_EQ(s.error().code, ErrorCode::io);
    EXPECT_NE(s.error().message.find(path), std::string::npos) << s.error().message;
}

TEST(TriangleSurface, ReadUnknownExtension) {
    const auto path = temp_path("square.xyz");
    write_file(path, "0 0 0\n");
    auto s = TriangleSurface::read(path.string());
    ASSERT_FALSE(s.ok());
    EXPECT_EQ(s.error().code, ErrorCode::unsupported);
    EXPECT_NE(s.error().message.find(path.string()), std::string::npos) << s.error().message;
    EXPECT_NE(s.error().message.find(".xyz"), std::string::npos) << s.error().message;
}

TEST(TriangleSurface, ReadFileWithoutFaces) {
    const auto path = temp_path("points.off");
    write_file(path, "OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n");
    auto s = TriangleSurface::read(path.string());
    ASSERT_FALSE(s.ok());
    EXPECT_NE(s.error().message.find(path.string()), std::string::npos) << s.error().message;
    EXPECT_NE(s.error().message.find("no triangles"), std::string::npos) << s.error().message;
}

TEST(TriangleSurface, ReadRefusesCountsTheFileCannotHoldNamingTheLine) {
    // A header declaring 10^9 vertices made OpenMesh reserve them: "std::bad_alloc", no file named.
    const std::string tail = "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
    const auto off = temp_path("huge.off");
    write_file(off, "OFF\n# counts\n1000000000 1 0\n" + tail);
    auto a = TriangleSurface::read(off.string());
    ASSERT_FALSE(a.ok());
    EXPECT_EQ(a.error().code, ErrorCode::parse);
    EXPECT_NE(a.error().message.find(off.string() + ": line 3 declares 1000000000 vertices"), std::string::npos) << a.error().message;
    // The counts on the header's own line, and too many faces rather than vertices.
    const auto same_line = temp_path("huge_faces.off");
    write_file(same_line, "OFF 3 4000000000 0\n" + tail);
    auto b = TriangleSurface::read(same_line.string());
    ASSERT_FALSE(b.ok());
    EXPECT_NE(b.error().message.find("line 1 declares 3 vertices and 4000000000 faces"), std::string::npos) << b.error().message;
    const auto ply = temp_path("huge.ply");
    write_file(ply, "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                    "element face 999999999999\nproperty list uchar int vertex_indices\nend_header\n" + tail);
    auto c = TriangleSurface::read(ply.string());
    ASSERT_FALSE(c.ok());
    EXPECT_NE(c.error().message.find(ply.string() + ": line 3 declares"), std::string::npos) << c.error().message;
    const auto negative = temp_path("negative.off");
    write_file(negative, "OFF\n3 -14 0\n" + tail);
    auto g = TriangleSurface::read(negative.string());
    ASSERT_FALSE(g.ok());
    EXPECT_NE(g.error().message.find("line 2 declares 3 vertices and -14 faces: a count cannot be negative"), std::string::npos) << g.error().message;
    // Missing counts: OpenMesh reserved whatever its uninitialised counts held (4.7 GB for
    // "OFF" alone, found by fuzz/surface_fuzz.cpp).
    const auto bare = temp_path("bare.off");
    write_file(bare, "OFF");
    auto h = TriangleSurface::read(bare.string());
    ASSERT_FALSE(h.ok());
    EXPECT_NE(h.error().message.find(bare.string() + ": line 1: the file ends before the vertex and face counts"), std::string::npos) << h.error().message;
    const auto half = temp_path("half.off");
    write_file(half, "OFF\n# counts\n3\n" + tail);
    auto k = TriangleSurface::read(half.string());
    ASSERT_FALSE(k.ok());
    EXPECT_NE(k.error().message.find(half.string() + ": line 3: expected the vertex and face counts of the OFF header, got '3'"), std::string::npos)
        << k.error().message;
    // "OFF" inside the first word is no header (OpenMesh read garbage counts after such a line);
    // the line is shown with its unprintable bytes as '?'.
    const auto inside = temp_path("inside.off");
    write_file(inside, std::string("\0elemen[\t0OFF 0 ?3\t0", 20));
    auto m = TriangleSurface::read(inside.string());
    ASSERT_FALSE(m.ok());
    EXPECT_NE(m.error().message.find(inside.string() + ": line 1: expected an OFF header (OFF, COFF, NOFF, STOFF...; nOFF and 4OFF are not "
                                                         "read), got '?elemen[?0OFF 0 ?3?0'"),
              std::string::npos)
        << m.error().message;
    // The counts on the header's line (OpenMesh lost them), and faces with colours after their corners.
    const auto colours = temp_path("colours.off");
    write_file(colours, "COFF 4 2 0\n0 0 0 255 0 0\n1 0 0 255 0 0\n1 1 0 255 0 0\n0 1 0 255 0 0\n3 0 1 2 0.5 0.5 0.5\n3 0 2 3 1 1 1\n");
    auto n = TriangleSurface::read(colours.string());
    ASSERT_TRUE(n.ok()) << n.error().message;
    EXPECT_EQ(n.value().triangles().size(), 2u);
    EXPECT_NEAR(n.value().area(), 1.0, 1e-12);
    // A file that ends before its faces, and a face naming a vertex it does not have.
    const auto short_file = temp_path("short.off");
    write_file(short_file, "OFF\n3 2 0\n" + tail);
    auto q = TriangleSurface::read(short_file.string());
    ASSERT_FALSE(q.ok());
    EXPECT_NE(q.error().message.find(short_file.string() + ": the file ends after 4 of the 3 vertices and 2 faces its header declares (line 2)"),
              std::string::npos)
        << q.error().message;
    const auto beyond = temp_path("beyond.off");
    write_file(beyond, "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n");
    auto r = TriangleSurface::read(beyond.string());
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.error().message.find(beyond.string() + ": line 6: face 0: corner 2 is not one of the 3 vertex indices"), std::string::npos)
        << r.error().message;
    // A face declaring more corners than its line holds: OpenMesh reserved 4 * 10^10 of them.
    const auto corners = temp_path("corners.off");
    write_file(corners, "OFF\n3 1 0\n0 0 0\n# a comment\n1 0 0\n0 1 0\n39999999999 0 1 2\n");
    auto f = TriangleSurface::read(corners.string());
    ASSERT_FALSE(f.ok());
    EXPECT_NE(f.error().message.find(corners.string() + ": line 7: face 0 needs a corner count of at least 3 and that many vertex indices, got '39999999999 0 1 2'"), std::string::npos) << f.error().message;
    // Counts the file can hold are read as before: exactly one triangle's worth, no final newline.
    const auto exact = temp_path("exact.off");
    write_file(exact, "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2");
    auto d = TriangleSurface::read(exact.string());
    ASSERT_TRUE(d.ok()) << d.error().message;
    EXPECT_EQ(d.value().triangles().size(), 1u);
    const auto exact_ply = temp_path("exact.ply");
    write_file(exact_ply, "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                          "element face 1\nproperty list uchar int vertex_indices\nend_header\n" + tail);
    auto e = TriangleSurface::read(exact_ply.string());
    ASSERT_TRUE(e.ok()) << e.error().message;
    EXPECT_EQ(e.value().triangles().size(), 1u);
}

TEST(TriangleSurface, ReadRefusesABinaryStlShorterThanItsCount) {
    // 80 header bytes, a little-endian count, then 50 bytes per triangle: normal, three corners,
    // two attribute bytes.
    auto stl = [](std::uint32_t count, int triangles) {
        std::string bytes(80, 'x');
        for (int i = 0; i < 4; ++i) bytes += static_cast<char>((count >> (8 * i)) & 0xff);
        const float values[12] = {0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0};
        for (int t = 0; t < triangles; ++t) {
            bytes.append(reinterpret_cast<const char*>(values), sizeof values);
            bytes.append(2, '\0');
        }
        return bytes;
    };
    const auto truncated = temp_path("truncated.stl");
    std::ofstream(truncated, std::ios::binary) << stl(1000, 1);
    auto a = TriangleSurface::read(truncated.string());
    ASSERT_FALSE(a.ok());
    EXPECT_NE(a.error().message.find(truncated.string() + ": the binary STL header declares 1000 triangles, but the file has room for 1"),
              std::string::npos)
        << a.error().message;
    const auto whole = temp_path("whole.stl");
    std::ofstream(whole, std::ios::binary) << stl(1, 1);
    auto b = TriangleSurface::read(whole.string());
    ASSERT_TRUE(b.ok()) << b.error().message;
    EXPECT_EQ(b.value().triangles().size(), 1u);
}

// A binary OFF of a tetrahedron as OFF(5) has it: big-endian counts, floats and indices, each
// face ending with a colour count (face 3 with an RGB colour). `keyword` may carry prefixes (their
// floats follow each vertex's coordinates); `corners` and `index` replace face 0's corner count and
// first corner; `little` writes the machine order of OpenMesh's writer instead.
std::string binary_off(const std::string& keyword = "OFF", std::int32_t corners = 3, std::int32_t index = 0, bool little = false) {
    std::string out = keyword + " BINARY\n";
    auto put = [&](std::uint32_t bits) {
        for (int k = 0; k < 4; ++k) out.push_back(static_cast<char>((bits >> (8 * (little ? k : 3 - k))) & 0xff));
    };
    auto put_float = [&](float x) {
        std::uint32_t bits;
        std::memcpy(&bits, &x, 4);
        put(bits);
    };
    const int extra = (keyword.find("ST") == 0 ? 2 : 0) + (keyword.find('C') != std::string::npos ? 4 : 0) + (keyword.find("NOFF") != std::string::npos ? 3 : 0);
    put(4), put(4), put(6);
    const float points[4][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    for (const auto& p : points) {
        for (float x : p) put_float(x);
        for (int k = 0; k < extra; ++k) put_float(0.5f);
    }
    const int faces[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
    for (int f = 0; f < 4; ++f) {
        put(static_cast<std::uint32_t>(f == 0 ? corners : 3));
        for (int k = 0; k < 3; ++k) put(static_cast<std::uint32_t>(f == 0 && k == 0 ? index : faces[f][k]));
        put(f == 3 ? 3 : 0);
        if (f == 3) put_float(1.0f), put_float(0.0f), put_float(0.0f);
    }
    return out;
}

TEST(TriangleSurface, ReadsABinaryOffAsGeomviewDefinesItAndRefusesABrokenOneNamingTheByte) {
    // OpenMesh read these as "no triangles": it takes the machine's byte order and no colour count.
    for (const char* keyword : {"OFF", "NOFF", "CNOFF", "STCNOFF"}) {
        const auto path = temp_path(std::string("binary_") + keyword + ".off");
        write_file(path, "# a comment first\n" + binary_off(keyword));
        auto s = TriangleSurface::read(path.string());
        ASSERT_TRUE(s.ok()) << keyword << ": " << s.error().message;
        ASSERT_EQ(s->triangles().size(), 4u) << keyword;
        ASSERT_EQ(s->points().size(), 4u) << keyword;
        EXPECT_EQ(s->points()[3].z, 1.0) << keyword;
        EXPECT_EQ(s->triangles()[3][0], 1) << keyword;
    }
    struct Broken {
        std::string file, expected;
    };
    const std::string header = "OFF BINARY\n";
    const std::size_t face0 = header.size() + 12 + 4 * 12;
    std::vector<Broken> cases = {
        {binary_off("OFF", 2000000000), "face 0 (at byte " + std::to_string(face0) + ") has 2000000000 corners: at least 3 are needed"},
        {binary_off("OFF", -5), "face 0 (at byte " + std::to_string(face0) + ") has -5 corners"},
        {binary_off("OFF", 3, 4), "face 0 (at byte " + std::to_string(face0) + "): corner 0 names vertex 4, not one of the 4"},
        {binary_off("OFF", 3, 0, true), "the binary header declares 67108864 vertices and 67108864 faces, more than its"},
        {header + std::string(8, '\0'), "the file ends before the vertex, face and edge counts"},
        {binary_off().substr(0, binary_off().size() - 8), "face 3 (at byte " + std::to_string(face0 + 3 * 20) + ") has a colour count of 3"},
    };
    {
        // Found by fuzz/surface_fuzz.cpp (a heap overflow): face 0's four colour values leave face 1
        // its corner count and nothing after it.
        std::string file = binary_off();
        const std::size_t face1 = face0 + 20;
        file.replace(header.size() + 4, 4, std::string("\0\0\0\2", 4));             // 2 faces
        file.replace(face0 + 16, 4, std::string("\0\0\0\4", 4));                    // face 0: 4 colours
        file = file.substr(0, face1) + std::string(16, '\0') + std::string("\0\0\0\3", 4);  // and face 1's count
        cases.push_back({file, "face 1 (at byte " + std::to_string(face1 + 16) + ") has 3 corners: at least 3 are needed, and no more than the file holds"});
    }
    for (std::size_t i = 0; i < cases.size(); ++i) {
        const auto path = temp_path("broken_binary" + std::to_string(i) + ".off");
        write_file(path, cases[i].file);
        auto s = TriangleSurface::read(path.string());
        ASSERT_FALSE(s.ok()) << i;
        EXPECT_NE(s.error().message.find(path.string() + ": " + cases[i].expected), std::string::npos) << i << ": " << s.error().message;
        EXPECT_NE(s.error().message.find("big-endian"), std::string::npos) << s.error().message;
    }
}

// A binary PLY of a tetrahedron: float coordinates, faces as a list of `count_type` lengths and
// int indices, in either byte order; `length` and `index` replace the first face's length and
// first corner, `cut` bytes are taken off the end.
std::string binary_ply(bool big_endian, const std::string& count_type, std::int64_t length = 3, std::int64_t index = 0, std::size_t cut = 0) {
    std::string out = std::string("ply\nformat ") + (big_endian ? "binary_big_endian" : "binary_little_endian") +
                      " 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\nelement face 4\nproperty list " + count_type +
                      " int vertex_indices\nend_header\n";
    auto put = [&](std::uint64_t bits, int bytes) {
        for (int k = 0; k < bytes; ++k) out.push_back(static_cast<char>((bits >> (8 * (big_endian ? bytes - 1 - k : k))) & 0xff));
    };
    const float points[4][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    for (const auto& p : points)
        for (float x : p) {
            std::uint32_t bits;
            std::memcpy(&bits, &x, 4);
            put(bits, 4);
        }
    const int faces[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
    const int count_bytes = count_type == "uchar" ? 1 : 4;
    for (int f = 0; f < 4; ++f) {
        put(static_cast<std::uint64_t>(f == 0 ? length : 3), count_bytes);
        for (int k = 0; k < 3; ++k) put(static_cast<std::uint64_t>(static_cast<std::uint32_t>(f == 0 && k == 0 ? index : faces[f][k])), 4);
    }
    out.resize(out.size() - cut);
    return out;
}

TEST(TriangleSurface, ReadsBinaryPlyVariantsOpenMeshMisread) {
    // OpenMesh found a binary body at a fixed offset after the header's last word: a comment line
    // or a trailing space before end_header shifted it ("no triangles", or not read at all).
    const std::string good = binary_ply(false, "uchar");
    const std::size_t body = good.find("end_header\n") + 11;
    const std::string header = good.substr(0, body), values = good.substr(body);
    auto with_header = [&](const std::string& from, const std::string& to) {
        std::string h = header;
        h.replace(h.find(from), from.size(), to);
        return h + values;
    };
    const std::vector<std::string> variants = {
        with_header("end_header\n", "comment written by hand\nend_header\n"),
        with_header("ply\n", "ply\ncomment first\n"),
        with_header("vertex_indices\n", "vertex_indices \n"),
        with_header("end_header\n", "end_header \r\n"),
        with_header("end_header\n", "\nend_header\n"),
    };
    for (std::size_t i = 0; i < variants.size(); ++i) {
        const auto path = temp_path("variant" + std::to_string(i) + ".ply");
        write_file(path, variants[i]);
        auto s = TriangleSurface::read(path.string());
        ASSERT_TRUE(s.ok()) << i << ": " << s.error().message;
        EXPECT_EQ(s->triangles().size(), 4u) << i;
        EXPECT_EQ(s->points()[3].z, 1.0) << i;
    }
    // Other properties around the ones read: double coordinates after a normal, a face flag and a
    // texture list before the corners (named vertex_index), an edge element after the faces.
    std::string file = "ply\nformat binary_big_endian 1.0\nelement vertex 4\nproperty float nx\nproperty double x\nproperty double y\n"
                       "property double z\nproperty uchar red\nelement face 4\nproperty uchar flags\nproperty list uchar float texcoord\n"
                       "property list int uint vertex_index\nelement edge 1\nproperty int vertex1\nproperty int vertex2\nend_header\n";
    auto put = [&file](std::uint64_t bits, int bytes) {
        for (int k = bytes - 1; k >= 0; --k) file.push_back(static_cast<char>((bits >> (8 * k)) & 0xff));
    };
    const double points[4][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1.5}};
    for (const auto& p : points) {
        put(0, 4);
        for (double x : p) {
            std::uint64_t bits;
            std::memcpy(&bits, &x, 8);
            put(bits, 8);
        }
        put(200, 1);
    }
    const int faces[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
    for (const auto& f : faces) {
        put(7, 1);
        put(2, 1), put(0, 4), put(0, 4);
        put(3, 4);
        for (int v : f) put(static_cast<std::uint64_t>(v), 4);
    }
    put(0, 4), put(1, 4);
    const auto mixed = temp_path("mixed.ply");
    write_file(mixed, file);
    auto m = TriangleSurface::read(mixed.string());
    ASSERT_TRUE(m.ok()) << m.error().message;
    ASSERT_EQ(m->triangles().size(), 4u);
    EXPECT_EQ(m->points()[3].z, 1.5);
    EXPECT_EQ(m->triangles()[3][2], 3);
}

TEST(TriangleSurface, ReadRefusesABinaryPlyBodyItsHeaderDoesNotDescribe) {
    // Unbroken, in both byte orders and with either length type, the tetrahedron reads.
    for (bool big : {false, true})
        for (const char* count_type : {"uchar", "int"}) {
            const auto path = temp_path(std::string("tetra_") + (big ? "be_" : "le_") + count_type + ".ply");
            write_file(path, binary_ply(big, count_type));
            auto s = TriangleSurface::read(path.string());
            ASSERT_TRUE(s.ok()) << path << ": " << s.error().message;
            EXPECT_EQ(s->triangles().size(), 4u) << path;
            EXPECT_EQ(s->points().size(), 4u) << path;
        }
    // OpenMesh took 8 GB and 35 s over the first and ran out of memory on the second (-5 read
    // as 2^64 - 5 corners).
    struct Broken {
        std::string file, expected;
    };
    // Byte offsets in the file: the header, then 4 vertices of 12 bytes; a face of 3 int corners
    // takes 13 bytes with a uchar length, 16 with an int one.
    auto body_at = [](const std::string& file) { return std::to_string(file.find("end_header\n") + 11 + 48); };
    const std::string le_int = binary_ply(false, "int", 2000000000), be_int = binary_ply(true, "int", -5), le_uchar = binary_ply(false, "uchar", 3, 7);
    const std::string header_uchar = std::to_string(le_uchar.find("end_header\n") + 11);
    const std::vector<Broken> cases = {
        {le_int, "face 0 (at byte " + body_at(le_int) + " of the file) declares a list of 2000000000 items, more than the 60 bytes left in the file hold"},
        {be_int, "face 0 (at byte " + body_at(be_int) + " of the file) declares a negative list length (-5)"},
        {le_uchar, "face 0 (at byte " + body_at(le_uchar) + " of the file) names vertex 7, not one of the 4 vertices"},
        {binary_ply(false, "int", 3, -1), "face 0 (at byte " + body_at(le_int) + " of the file) names vertex -1, not one of the 4 vertices"},
        {binary_ply(false, "uchar", 3, 0, 5), "face 3 (at byte " + std::to_string(std::stoul(body_at(le_uchar)) + 39) +
                                                  " of the file) declares a list of 3 items, more than the 7 bytes left in the file hold"},
        {binary_ply(false, "uchar", 3, 0, 60), "vertex 3 (at byte " + std::to_string(std::stoul(header_uchar) + 36) + " of the file) is cut off by the end of the file"},
    };
    for (std::size_t i = 0; i < cases.size(); ++i) {
        const auto path = temp_path("broken_binary" + std::to_string(i) + ".ply");
        write_file(path, cases[i].file);
        auto s = TriangleSurface::read(path.string());
        ASSERT_FALSE(s.ok()) << i;
        EXPECT_NE(s.error().message.find(path.string() + ": " + cases[i].expected), std::string::npos) << i << ": " << s.error().message;
    }
}

TEST(TriangleSurface, ReadRefusesABrokenPlyHeaderNamingTheLine) {
    // OpenMesh 9 crashed (SIGSEGV) on the first two and looped for ever on the third.
    const std::string body = "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
    const std::string vertex = "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n";
    const std::string face = "element face 1\nproperty list uchar int vertex_indices\n";
    struct Broken {
        std::string header;
        std::string expected;
    };
    const std::vector<Broken> cases = {
        {"ply\nformat ascii 1.0\nelem\xe7nt vertex 3\nproperty float x\nproperty float y\nproperty float z\n" + face + "end_header\n",
         "line 3 of the PLY header: unknown keyword 'elem?nt'"},
        {"ply\nformat ascii 1.property float x\n" + face + "end_header\n", "line 2 of the PLY header: expected 'format"},
        {"ply\nformat ascii 1.0\n" + vertex + face + "end_he", "the PLY header: unknown keyword 'end_he0'"},
        // Found by fuzz/surface_fuzz.cpp: OpenMesh read the binary values after the tab as the body
        // (a list of 4294967290 corners: out of memory) where the check started after the newline.
        {"ply\nformat binary_big_endian 1.0\n" + vertex + face + "end_header\t\xff\xff\xff\xfa\n",
         "line 9 of the PLY header: expected 'end_header' alone on its line, got 'end_header\?\?\?\?\?'"},
        {"ply\nformat ascii 1.0\n" + vertex + "element face,1\nproperty list uchar int vertex_indices\nend_header\n",
         "line 7 of the PLY header: expected 'element NAME COUNT'"},
        {"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n" + face + "end_header\n", "no vertex element with x, y and z properties"},
        {"ply\nformat ascii 1.0\n" + vertex + face, "line 9 of the PLY header: unknown keyword '0'"},
    };
    for (std::size_t i = 0; i < cases.size(); ++i) {
        const auto path = temp_path("broken" + std::to_string(i) + ".ply");
        write_file(path, cases[i].header + body);
        auto s = TriangleSurface::read(path.string());
        ASSERT_FALSE(s.ok()) << i;
        EXPECT_NE(s.error().message.find(path.string() + ": "), std::string::npos) << s.error().message;
        EXPECT_NE(s.error().message.find(cases[i].expected), std::string::npos) << s.error().message;
    }
    // A face list longer than its line: OpenMesh reserved 3444444444 corners (2 GB at once).
    const auto long_list = temp_path("long_list.ply");
    write_file(long_list, "ply\nformat ascii 1.0\n" + vertex + face + "end_header\n0 0 0\n1 0 0\n0 1 0\n3444444444 0 1 2\n");
    auto l = TriangleSurface::read(long_list.string());
    ASSERT_FALSE(l.ok());
    EXPECT_NE(l.error().message.find(long_list.string() + ": line 13: face 0 needs a list length its line can hold, in '3444444444 0 1 2'"), std::string::npos)
        << l.error().message;
    // A face of no corners followed by more words: OpenMesh read them as the next faces.
    const auto shifted = temp_path("shifted.ply");
    write_file(shifted, "ply\nformat ascii 1.0\n" + vertex + face + "end_header\n0 0 0\n1 0 0\n0 1 0\n0 1 3555555553\n");
    auto t = TriangleSurface::read(shifted.string());
    ASSERT_FALSE(t.ok());
    EXPECT_NE(t.error().message.find(shifted.string() + ": line 13: face 0 has more words than its properties, in '0 1 3555555553'"), std::string::npos)
        << t.error().message;
    const auto cut = temp_path("cut.ply");
    write_file(cut, "ply\nformat ascii 1.0\n" + vertex);
    auto c = TriangleSurface::read(cut.string());
    ASSERT_FALSE(c.ok());
    EXPECT_NE(c.error().message.find("the file ends before end_header"), std::string::npos) << c.error().message;
    // The same header unbroken reads, with a comment and a CRLF line.
    const auto good = temp_path("good.ply");
    write_file(good, "ply\r\nformat ascii 1.0\ncomment made by hand\n" + vertex + face + "end_header\n" + body);
    auto s = TriangleSurface::read(good.string());
    ASSERT_TRUE(s.ok()) << s.error().message;
    EXPECT_EQ(s.value().triangles().size(), 1u);
}

TEST(TriangleSurface, ReadRefusesAnObjFaceWhoseCornersAreNotVerticesNamingTheLine) {
    // OpenMesh 9 failed an assertion (abort) on the first, found by fuzz/surface_fuzz.cpp.
    const std::string vertices = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
    struct Broken {
        std::string text;
        std::string expected;
    };
    const std::vector<Broken> cases = {
        {vertices + "f /=/ 1 2\n", "line 4: face corner '/=/' is not a reference to the 3 vertices"},
        {vertices + "f 1 2 4\n", "line 4: face corner '4' is not a reference"},
        {vertices + "f 1 2 0\n", "face corner '0'"},
        {vertices + "f 1 2 -4\n", "face corner '-4'"},
        {vertices + "f 1/1 2/1 3/1\n", "face corner '1/1' is not a reference to the 3 vertices (and 0 texture coordinates"},
        {vertices + "f 1//2 2 3\n", "face corner '1//2'"},
        {vertices + "f 1/// 2 3\n", "face corner '1///'"},
        {"f 1 2 3\n" + vertices, "line 1: face corner '1'"},
        {vertices + "f 1 2\n", "line 4: a face of 2 corners"},
    };
    for (std::size_t i = 0; i < cases.size(); ++i) {
        const auto path = temp_path("broken" + std::to_string(i) + ".obj");
        write_file(path, cases[i].text);
        auto s = TriangleSurface::read(path.string());
        ASSERT_FALSE(s.ok()) << i;
        EXPECT_NE(s.error().message.find(path.string() + ": "), std::string::npos) << s.error().message;
        EXPECT_NE(s.error().message.find(cases[i].expected), std::string::npos) << s.error().message;
    }
    // Every corner form, relative indices and a trailing comment read.
    const auto good = temp_path("forms.obj");
    write_file(good, "# forms\n" + vertices + "v 0 0 1\nvt 0 0\nvn 0 0 1\nf 1 3 2 # a comment\nf 1/1 2/1 4/1\nf 1//1 4//1 3//1\nf -3/-1/-1 -2/1/1 -1\n");
    auto s = TriangleSurface::read(good.string());
    ASSERT_TRUE(s.ok()) << s.error().message;
    EXPECT_EQ(s.value().triangles().size(), 4u);
}

TEST(TriangleSurface, FromBoundaryOfOneHex) {
    const HexMesh mesh = make_grid(1, 1, 1);
    const TriangleSurface s = TriangleSurface::from_boundary(mesh);
    EXPECT_EQ(s.points().size(), 8u);
    ASSERT_EQ(s.triangles().size(), 12u);
    EXPECT_NEAR(s.area(), 6.0, 1e-12);
    EXPECT_NEAR(s.bounding_box_diagonal(), std::sqrt(3.0), 1e-12);
    // Every triangle is wound outward: its normal points away from the centre.
    const Vec3 centre{0.5, 0.5, 0.5};
    for (const auto& t : s.triangles()) {
        const Vec3 a = s.points()[static_cast<std::size_t>(t[0])], b = s.points()[static_cast<std::size_t>(t[1])],
                   c = s.points()[static_cast<std::size_t>(t[2])];
        EXPECT_GT(dot(cross(b - a, c - a), (a + b + c) / 3.0 - centre), 0.0);
    }
    const SurfacePoint top = s.closest({0.3, 0.6, 2.0});
    expect_vec_near(top.point, {0.3, 0.6, 1.0});
    expect_vec_near(top.normal, {0, 0, 1});
    const SurfacePoint left = s.closest({-1.0, 0.5, 0.4});
    expect_vec_near(left.point, {0.0, 0.5, 0.4});
    expect_vec_near(left.normal, {-1, 0, 0});
    // From inside, the nearest face wins.
    const SurfacePoint inside = s.closest({0.5, 0.9, 0.5});
    expect_vec_near(inside.point, {0.5, 1.0, 0.5});
    expect_vec_near(inside.normal, {0, 1, 0});
}

TEST(TriangleSurface, FromBoundaryOfGridSkipsInteriorFaces) {
    const HexMesh mesh = make_grid(2, 2, 2);
    const TriangleSurface s = TriangleSurface::from_boundary(mesh);
    EXPECT_EQ(s.points().size(), 27u);
    EXPECT_EQ(s.triangles().size(), 2u * 24u);  // 24 boundary quads
    EXPECT_NEAR(s.area(), 6.0, 1e-12);
    for (const auto& t : s.triangles())
        for (std::int32_t i : t) EXPECT_NE(i, 13);  // the centre vertex is on no boundary face
}

TEST(TriangleSurface, ConcurrentQueriesAgreeWithSerialOnes) {
    const HexMesh mesh = make_grid(6, 5, 4);
    const TriangleSurface s = TriangleSurface::from_boundary(mesh);
    std::vector<Vec3> queries;
    for (int i = 0; i < 400; ++i) queries.push_back({-0.5 + 0.005 * i, 0.3 + 0.001 * i, 1.5 - 0.006 * i});
    std::vector<SurfacePoint> serial;
    for (const Vec3& q : queries) serial.push_back(s.closest(q));
    std::vector<std::vector<SurfacePoint>> parallel(4);
    std::vector<std::thread> threads;
    for (std::size_t t = 0; t < parallel.size(); ++t)
        threads.emplace_back([&, t] {
            for (const Vec3& q : queries) parallel[t].push_back(s.closest(q));
        });
    for (auto& thread : threads) thread.join();
    for (const auto& results : parallel) {
        ASSERT_EQ(results.size(), serial.size());
        for (std::size_t i = 0; i < serial.size(); ++i) EXPECT_DOUBLE_EQ(results[i].distance, serial[i].distance);
    }
}

TEST(TriangleSurface, MovedSurfaceKeepsWorking) {
    TriangleSurface a = unit_square();
    TriangleSurface b = std::move(a);
    EXPECT_NEAR(b.closest({0.5, 0.5, 1.0}).distance, 1.0, 1e-12);
    TriangleSurface c = TriangleSurface::from_boundary(make_grid(1, 1, 1));
    c = std::move(b);
    EXPECT_EQ(c.triangles().size(), 2u);
    EXPECT_NEAR(c.closest({0.5, 0.5, -2.0}).distance, 2.0, 1e-12);
}

}  // namespace
}  // namespace hexsheet
