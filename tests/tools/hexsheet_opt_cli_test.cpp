// End-to-end tests of the optimisation subcommands of the hexsheet command (untangle, optimize,
// smooth), run as a user would on legacy VTK files the test writes. The results are judged from
// outside: the test parses the written POINTS and CELLS itself and computes Verdict's hex scaled
// Jacobian with its own code, so a bug shared by the command and the libraries' quality measures
// cannot hide.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cli_test_support.h"

namespace {

using namespace hexsheet_cli_test;

using Point = std::array<double, 3>;
using Hex = std::array<int, 8>;

/// The points and hexes of a legacy VTK unstructured grid.
struct VtkMesh {
    std::vector<Point> points;
    std::vector<Hex> hexes;
};

/// Reads POINTS and CELLS (4.2 count-prefixed lists or 5.1 OFFSETS/CONNECTIVITY) of an ASCII
/// legacy VTK file holding only hexahedra; fails the test (and returns what it has) otherwise.
VtkMesh read_ascii_vtk(const std::filesystem::path& path) {
    VtkMesh mesh;
    std::ifstream in(path);
    std::string line;
    std::getline(in, line);  // # vtk DataFile Version x.y
    std::getline(in, line);  // title
    std::getline(in, line);
    EXPECT_EQ(line.substr(0, 5), "ASCII") << path;
    if (line.substr(0, 5) != "ASCII") return mesh;
    auto next_int = [&in]() {
        std::string token;
        in >> token;
        return std::strtoll(token.c_str(), nullptr, 10);
    };
    std::string key;
    while (in >> key) {
        if (key == "POINTS") {
            std::size_t n = static_cast<std::size_t>(next_int());
            std::string type;
            in >> type;
            mesh.points.resize(n);
            for (Point& p : mesh.points)
                for (double& x : p) {
                    std::string token;
                    in >> token;
                    x = std::strtod(token.c_str(), nullptr);
                }
        } else if (key == "CELLS") {
            long long a = next_int();
            long long b = next_int();
            std::string word;
            in >> word;
            if (word == "OFFSETS") {  // 5.1: a offsets, then b connectivity entries
                in >> word;           // type
                std::vector<long long> offsets(static_cast<std::size_t>(a));
                for (auto& o : offsets) o = next_int();
                in >> word >> word;  // CONNECTIVITY type
                std::vector<int> connectivity(static_cast<std::size_t>(b));
                for (auto& c : connectivity) c = static_cast<int>(next_int());
                for (std::size_t c = 0; c + 1 < offsets.size(); ++c) {
                    EXPECT_EQ(offsets[c + 1] - offsets[c], 8) << path << ": cell " << c << " is not a hex";
                    Hex h{};
                    for (std::size_t k = 0; k < 8; ++k) h[k] = connectivity[static_cast<std::size_t>(offsets[c]) + k];
                    mesh.hexes.push_back(h);
                }
            } else {  // 4.2: a cells, each "8 i0 ... i7"; `word` is the first count
                long long count = std::strtoll(word.c_str(), nullptr, 10);
                for (long long c = 0; c < a; ++c) {
                    if (c > 0) count = next_int();
                    EXPECT_EQ(count, 8) << path << ": cell " << c << " is not a hex";
                    Hex h{};
                    for (int& v : h) v = static_cast<int>(next_int());
                    mesh.hexes.push_back(h);
                }
            }
        } else if (key == "CELL_TYPES") {
            long long n = next_int();
            for (long long c = 0; c < n; ++c) EXPECT_EQ(next_int(), 12) << path << ": cell " << c;
            break;  // the cell and point data that follow are not needed
        }
    }
    return mesh;
}

/// Writes a legacy 4.2 ASCII file, with a point-data array `fixed` (int) when `fixed` is given.
void write_ascii_vtk(const std::filesystem::path& path, const VtkMesh& mesh, const std::vector<int>* fixed = nullptr) {
    std::ofstream out(path);
    out.precision(17);
    out << "# vtk DataFile Version 4.2\nhexsheet_opt_cli_test\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS " << mesh.points.size()
        << " double\n";
    for (const Point& p : mesh.points) out << p[0] << " " << p[1] << " " << p[2] << "\n";
    out << "CELLS " << mesh.hexes.size() << " " << 9 * mesh.hexes.size() << "\n";
    for (const Hex& h : mesh.hexes) {
        out << 8;
        for (int v : h) out << " " << v;
        out << "\n";
    }
    out << "CELL_TYPES " << mesh.hexes.size() << "\n";
    for (std::size_t c = 0; c < mesh.hexes.size(); ++c) out << "12\n";
    if (fixed) {
        out << "POINT_DATA " << mesh.points.size() << "\nSCALARS fixed int 1\nLOOKUP_TABLE default\n";
        for (int f : *fixed) out << f << "\n";
    }
}

Point minus(const Point& a, const Point& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
Point plus(const Point& a, const Point& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
double norm(const Point& a) { return std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]); }
double det(const Point& a, const Point& b, const Point& c) {
    return a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) + a[2] * (b[0] * c[1] - b[1] * c[0]);
}
double normalized_det(const Point& a, const Point& b, const Point& c) {
    double lengths = norm(a) * norm(b) * norm(c);
    return lengths > 0 ? det(a, b, c) / lengths : 0.0;
}

/// Verdict's hex scaled Jacobian (without its degenerate-length special cases): the least
/// normalised Jacobian determinant over the 8 corners and the centre.
double scaled_jacobian(const VtkMesh& mesh, const Hex& hex) {
    std::array<Point, 8> p;
    for (std::size_t k = 0; k < 8; ++k) p[k] = mesh.points[static_cast<std::size_t>(hex[k])];
    static constexpr int corner_neighbours[8][3] = {{1, 3, 4}, {2, 0, 5}, {3, 1, 6}, {0, 2, 7}, {7, 5, 0}, {4, 6, 1}, {5, 7, 2}, {6, 4, 3}};
    double least = std::numeric_limits<double>::infinity();
    for (int k = 0; k < 8; ++k) {
        const auto& n = corner_neighbours[k];
        least = std::min(least, normalized_det(minus(p[n[0]], p[k]), minus(p[n[1]], p[k]), minus(p[n[2]], p[k])));
    }
    Point x1 = plus(plus(minus(p[1], p[0]), minus(p[2], p[3])), plus(minus(p[5], p[4]), minus(p[6], p[7])));
    Point x2 = plus(plus(minus(p[3], p[0]), minus(p[2], p[1])), plus(minus(p[7], p[4]), minus(p[6], p[5])));
    Point x3 = plus(plus(minus(p[4], p[0]), minus(p[5], p[1])), plus(minus(p[6], p[2]), minus(p[7], p[3])));
    return std::min(least, normalized_det(x1, x2, x3));
}

struct Quality {
    double min = std::numeric_limits<double>::infinity();
    double mean = 0.0;
    int inverted = 0;  // scaled Jacobian <= 0
    std::vector<double> per_hex;
};

Quality quality(const VtkMesh& mesh) {
    Quality q;
    for (const Hex& h : mesh.hexes) {
        double sj = scaled_jacobian(mesh, h);
        q.per_hex.push_back(sj);
        q.min = std::min(q.min, sj);
        q.mean += sj;
        if (sj <= 0) ++q.inverted;
    }
    if (!mesh.hexes.empty()) q.mean /= static_cast<double>(mesh.hexes.size());
    return q;
}

/// An n^3 grid of the unit cube; interior vertex (i, j, k) is moved by a pseudo-random offset of
/// up to amplitude(i, j, k) * h per coordinate (a 32-bit LCG, so the mesh is the same everywhere).
/// Vertex (i, j, k) has index i + (n+1) (j + (n+1) k); hexes are in VTK order.
VtkMesh jittered_grid(int n, const std::function<double(int, int, int)>& amplitude, std::uint32_t seed) {
    VtkMesh mesh;
    const double h = 1.0 / n;
    std::uint32_t state = seed;
    auto uniform = [&state]() {  // in [-1, 1)
        state = state * 1664525u + 1013904223u;
        return static_cast<double>(state) / 2147483648.0 - 1.0;
    };
    for (int k = 0; k <= n; ++k)
        for (int j = 0; j <= n; ++j)
            for (int i = 0; i <= n; ++i) {
                Point p{i * h, j * h, k * h};
                bool interior = i > 0 && i < n && j > 0 && j < n && k > 0 && k < n;
                for (double& x : p) {
                    double offset = uniform();
                    if (interior) x += offset * amplitude(i, j, k) * h;
                }
                mesh.points.push_back(p);
            }
    auto index = [n](int i, int j, int k) { return i + (n + 1) * (j + (n + 1) * k); };
    for (int k = 0; k < n; ++k)
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i)
                mesh.hexes.push_back({index(i, j, k), index(i + 1, j, k), index(i + 1, j + 1, k), index(i, j + 1, k), index(i, j, k + 1),
                                      index(i + 1, j, k + 1), index(i + 1, j + 1, k + 1), index(i, j + 1, k + 1)});
    return mesh;
}

constexpr int grid_n = 6;
constexpr std::uint32_t grid_seed = 12345u;

/// The shared input: a 6^3 grid with every interior vertex jittered by up to ±0.4 h.
VtkMesh tangled_grid() {
    return jittered_grid(
        grid_n, [](int, int, int) { return 0.4; }, grid_seed);
}

bool on_box_boundary(const Point& p) {
    for (double x : p)
        if (x == 0.0 || x == 1.0) return true;
    return false;
}

bool is_boundary_vertex(int n, int v) {
    int i = v % (n + 1), j = (v / (n + 1)) % (n + 1), k = v / ((n + 1) * (n + 1));
    return i == 0 || i == n || j == 0 || j == n || k == 0 || k == n;
}

/// The output has the input's connectivity, and every boundary point of the input is where it was.
void expect_same_mesh_boundary_held(const VtkMesh& in, const VtkMesh& out, int n, const std::string& what) {
    ASSERT_EQ(out.points.size(), in.points.size()) << what;
    ASSERT_EQ(out.hexes.size(), in.hexes.size()) << what;
    for (std::size_t c = 0; c < in.hexes.size(); ++c) ASSERT_EQ(out.hexes[c], in.hexes[c]) << what << ": hex " << c;
    int boundary = 0;
    for (std::size_t v = 0; v < in.points.size(); ++v) {
        ASSERT_EQ(is_boundary_vertex(n, static_cast<int>(v)), on_box_boundary(in.points[v])) << v;
        if (!on_box_boundary(in.points[v])) continue;
        ++boundary;
        EXPECT_EQ(out.points[v], in.points[v]) << what << ": boundary vertex " << v << " moved";
    }
    EXPECT_EQ(boundary, (n + 1) * (n + 1) * (n + 1) - (n - 1) * (n - 1) * (n - 1));
}

/// Runs the command with --json and parses the summary; a non-JSON answer fails the test.
nlohmann::json run_json(const std::string& arguments, int expected_status = 0) {
    CommandResult r = run(arguments + " --json");
    EXPECT_EQ(r.status, expected_status) << arguments << "\n" << r.out;
    auto j = nlohmann::json::parse(r.out, nullptr, false);
    EXPECT_FALSE(j.is_discarded()) << arguments << ": not JSON:\n" << r.out;
    return j;
}

TEST(HexsheetOptCli, TheInputIsTangled) {
    Quality q = quality(tangled_grid());
    EXPECT_EQ(q.per_hex.size(), 216u);
    EXPECT_GT(q.inverted, 0);
    EXPECT_LT(q.min, 0.0);
    // An untouched grid is perfect by the same measure.
    Quality perfect = quality(jittered_grid(
        2, [](int, int, int) { return 0.0; }, 1u));
    EXPECT_DOUBLE_EQ(perfect.min, 1.0);
    EXPECT_DOUBLE_EQ(perfect.mean, 1.0);
}

TEST(HexsheetOptCli, UntangleFixBoundary) {
    auto dir = temp_dir();
    VtkMesh input = tangled_grid();
    Quality before = quality(input);
    ASSERT_GT(before.inverted, 0);
    write_ascii_vtk(dir / "in.vtk", input);
    auto j = run_json("untangle " + (dir / "in.vtk").string() + " -o " + (dir / "out.vtk").string() + " --fix-boundary");
    EXPECT_EQ(j["operation"], "untangle");
    EXPECT_GT(j["before"]["inverted"].get<int>(), 0);
    EXPECT_EQ(j["before"]["inverted"].get<int>(), before.inverted);
    EXPECT_EQ(j["after"]["inverted"].get<int>(), 0);
    EXPECT_TRUE(j["still_inverted"].is_array());
    EXPECT_TRUE(j["still_inverted"].empty());
    EXPECT_EQ(j["output"], (dir / "out.vtk").string());
    VtkMesh output = read_ascii_vtk(dir / "out.vtk");
    expect_same_mesh_boundary_held(input, output, grid_n, "untangle");
    Quality after = quality(output);
    EXPECT_EQ(after.inverted, 0);
    EXPECT_GT(after.min, 0.0);
    EXPECT_NEAR(j["after"]["min_scaled_jacobian"].get<double>(), after.min, 1e-9);
}

TEST(HexsheetOptCli, OptimizeBothObjectivesBeatUntangle) {
    auto dir = temp_dir();
    VtkMesh input = tangled_grid();
    Quality before = quality(input);
    std::string in = (dir / "in.vtk").string();
    write_ascii_vtk(in, input);
    ASSERT_EQ(run("untangle " + in + " -o " + (dir / "untangled.vtk").string() + " --fix-boundary").status, 0);
    Quality untangled = quality(read_ascii_vtk(dir / "untangled.vtk"));
    ASSERT_EQ(untangled.inverted, 0);
    for (const std::string objective : {"condition", "mean-ratio"}) {
        std::string out = (dir / ("out_" + objective + ".vtk")).string();
        auto j = run_json("optimize " + in + " -o " + out + " --objective " + objective + " --fix-boundary");
        EXPECT_EQ(j["operation"], "optimize") << objective;
        EXPECT_EQ(j["after"]["inverted"].get<int>(), 0) << objective;
        VtkMesh output = read_ascii_vtk(out);
        expect_same_mesh_boundary_held(input, output, grid_n, objective);
        Quality after = quality(output);
        EXPECT_EQ(after.inverted, 0) << objective;
        EXPECT_GE(after.min, untangled.min) << objective;
        EXPECT_GT(after.mean, before.mean) << objective;
        EXPECT_GT(after.mean, untangled.mean) << objective;
    }
}

/// Interior vertices to hold, away from each other: (1,1,1), (3,2,4), (5,5,2), (2,4,3).
std::vector<int> held_vertices() {
    auto index = [](int i, int j, int k) { return i + (grid_n + 1) * (j + (grid_n + 1) * k); };
    return {index(1, 1, 1), index(3, 2, 4), index(5, 5, 2), index(2, 4, 3)};
}

void expect_held(const VtkMesh& input, const VtkMesh& output, const std::vector<int>& held, const std::string& what) {
    ASSERT_EQ(output.points.size(), input.points.size()) << what;
    for (int v : held)
        EXPECT_EQ(output.points[static_cast<std::size_t>(v)], input.points[static_cast<std::size_t>(v)]) << what << ": vertex " << v;
    // The others did move: holding is the command's doing, not a mesh left alone.
    int moved = 0;
    for (std::size_t v = 0; v < input.points.size(); ++v)
        if (output.points[v] != input.points[v]) ++moved;
    EXPECT_GT(moved, (grid_n - 1) * (grid_n - 1) * (grid_n - 1) / 2) << what;
    EXPECT_EQ(quality(output).inverted, 0) << what;
}

TEST(HexsheetOptCli, FixedFileHoldsVertices) {
    auto dir = temp_dir();
    VtkMesh input = tangled_grid();
    std::string in = (dir / "in.vtk").string();
    write_ascii_vtk(in, input);
    {
        std::ofstream list(dir / "fixed.txt");
        list << "# vertices to hold\n";
        for (int v : held_vertices()) list << v << "\n\n";
    }
    std::string out = (dir / "out.vtk").string();
    auto j = run_json("optimize " + in + " -o " + out + " --fix-boundary --fixed " + (dir / "fixed.txt").string());
    int boundary = (grid_n + 1) * (grid_n + 1) * (grid_n + 1) - (grid_n - 1) * (grid_n - 1) * (grid_n - 1);
    EXPECT_EQ(j["vertices"]["fixed"].get<int>(), boundary + static_cast<int>(held_vertices().size()));
    VtkMesh output = read_ascii_vtk(out);
    expect_same_mesh_boundary_held(input, output, grid_n, "--fixed");
    expect_held(input, output, held_vertices(), "--fixed");
}

TEST(HexsheetOptCli, FixedPointDataHoldsVertices) {
    auto dir = temp_dir();
    VtkMesh input = tangled_grid();
    std::vector<int> fixed(input.points.size(), 0);
    for (int v : held_vertices()) fixed[static_cast<std::size_t>(v)] = 1;
    std::string in = (dir / "in.vtk").string();
    write_ascii_vtk(in, input, &fixed);
    for (const std::string command : {"optimize", "untangle"}) {
        std::string out = (dir / (command + ".vtk")).string();
        auto j = run_json(command + " " + in + " -o " + out + " --fix-boundary");
        int boundary = (grid_n + 1) * (grid_n + 1) * (grid_n + 1) - (grid_n - 1) * (grid_n - 1) * (grid_n - 1);
        EXPECT_EQ(j["vertices"]["fixed"].get<int>(), boundary + static_cast<int>(held_vertices().size())) << command;
        VtkMesh output = read_ascii_vtk(out);
        expect_same_mesh_boundary_held(input, output, grid_n, command + " with point data 'fixed'");
        expect_held(input, output, held_vertices(), command + " with point data 'fixed'");
    }
}

/// Local mode: a 10^3 grid, mildly jittered (±0.1 h) except for a strongly jittered (±0.4 h)
/// corner block; with --threshold 0.5 (and the default 2 rings) no vertex more than 3 hexes from
/// a hex with scaled Jacobian below 0.5 may move, while a global run does move such vertices.
TEST(HexsheetOptCli, ThresholdMovesOnlyNearBadHexes) {
    auto dir = temp_dir();
    const int n = 10;
    VtkMesh input = jittered_grid(
        n, [](int i, int j, int k) { return i <= 3 && j <= 3 && k <= 3 ? 0.4 : 0.1; }, 1u);
    Quality before = quality(input);
    ASSERT_GT(before.inverted, 0);
    // Hex-index distance (Chebyshev) from each vertex to the nearest bad hex.
    std::vector<int> distance(input.points.size(), std::numeric_limits<int>::max());
    for (int c = 0; c < n * n * n; ++c) {
        if (before.per_hex[static_cast<std::size_t>(c)] >= 0.5) continue;
        int a = c % n, b = (c / n) % n, d = c / (n * n);
        for (std::size_t v = 0; v < input.points.size(); ++v) {
            int i = static_cast<int>(v) % (n + 1), j = (static_cast<int>(v) / (n + 1)) % (n + 1),
                k = static_cast<int>(v) / ((n + 1) * (n + 1));
            auto axis = [](int vertex, int hex) { return std::max({0, hex - vertex, vertex - (hex + 1)}); };
            distance[v] = std::min(distance[v], std::max({axis(i, a), axis(j, b), axis(k, d)}));
        }
    }
    int far_interior = 0;
    for (std::size_t v = 0; v < input.points.size(); ++v)
        if (distance[v] > 3 && !is_boundary_vertex(n, static_cast<int>(v))) ++far_interior;
    ASSERT_GT(far_interior, 20) << "the mild part of the input is not mild enough for this test";

    std::string in = (dir / "in.vtk").string();
    write_ascii_vtk(in, input);
    std::string out = (dir / "local.vtk").string();
    auto j = run_json("optimize " + in + " -o " + out + " --fix-boundary --threshold 0.5");
    EXPECT_EQ(j["after"]["inverted"].get<int>(), 0);
    EXPECT_LT(j["optimized_hexes"].get<int>(), n * n * n);
    VtkMesh local = read_ascii_vtk(out);
    expect_same_mesh_boundary_held(input, local, n, "--threshold");
    ASSERT_EQ(local.points.size(), input.points.size());
    int moved_near = 0;
    for (std::size_t v = 0; v < input.points.size(); ++v) {
        if (distance[v] > 3)
            EXPECT_EQ(local.points[v], input.points[v]) << "vertex " << v << " is " << distance[v] << " hexes from a bad hex";
        else if (local.points[v] != input.points[v])
            ++moved_near;
    }
    EXPECT_GT(moved_near, 0);
    Quality after = quality(local);
    EXPECT_EQ(after.inverted, 0);
    EXPECT_GT(after.min, before.min);

    // Without --threshold the far vertices move too: the check above is not vacuous.
    ASSERT_EQ(run("optimize " + in + " -o " + (dir / "global.vtk").string() + " --fix-boundary").status, 0);
    VtkMesh global = read_ascii_vtk(dir / "global.vtk");
    ASSERT_EQ(global.points.size(), input.points.size());
    int moved_far = 0;
    for (std::size_t v = 0; v < input.points.size(); ++v)
        if (distance[v] > 3 && global.points[v] != input.points[v]) ++moved_far;
    EXPECT_GT(moved_far, 0);
}

/// A ball: the n^3 grid of [-1, 1]^3 mapped by the elliptical map, so its boundary vertices lie on
/// the unit sphere and the hexes at the cube's corners are flattened.
VtkMesh ball_grid(int n) {
    VtkMesh mesh = jittered_grid(
        n, [](int, int, int) { return 0.0; }, 1u);
    for (Point& p : mesh.points) {
        double x = 2 * p[0] - 1, y = 2 * p[1] - 1, z = 2 * p[2] - 1;
        p = {x * std::sqrt(1 - y * y / 2 - z * z / 2 + y * y * z * z / 3), y * std::sqrt(1 - z * z / 2 - x * x / 2 + z * z * x * x / 3),
             z * std::sqrt(1 - x * x / 2 - y * y / 2 + x * x * y * y / 3)};
    }
    return mesh;
}

/// The unit sphere as an OFF latitude-longitude triangulation (poles included).
void write_sphere_off(const std::filesystem::path& path, int stacks, int slices) {
    const double pi = std::acos(-1.0);
    std::vector<Point> points{{0, 0, 1}};
    for (int s = 1; s < stacks; ++s)
        for (int l = 0; l < slices; ++l) {
            double theta = pi * s / stacks, phi = 2 * pi * l / slices;
            points.push_back({std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)});
        }
    points.push_back({0, 0, -1});
    auto ring = [slices](int s, int l) { return 1 + (s - 1) * slices + (l % slices); };
    std::vector<std::array<int, 3>> triangles;
    for (int l = 0; l < slices; ++l) {
        triangles.push_back({0, ring(1, l), ring(1, l + 1)});
        for (int s = 1; s + 1 < stacks; ++s) {
            triangles.push_back({ring(s, l), ring(s + 1, l), ring(s + 1, l + 1)});
            triangles.push_back({ring(s, l), ring(s + 1, l + 1), ring(s, l + 1)});
        }
        triangles.push_back({static_cast<int>(points.size()) - 1, ring(stacks - 1, l + 1), ring(stacks - 1, l)});
    }
    std::ofstream out(path);
    out.precision(17);
    out << "OFF\n" << points.size() << " " << triangles.size() << " 0\n";
    for (const Point& p : points) out << p[0] << " " << p[1] << " " << p[2] << "\n";
    for (const auto& t : triangles) out << "3 " << t[0] << " " << t[1] << " " << t[2] << "\n";
}

/// optimize --surface: the boundary vertices of a ball slide on a triangulated sphere, and the
/// flattened corner hexes get better than the mapped grid had them.
TEST(HexsheetOptCli, OptimizeOnASurface) {
    auto dir = temp_dir();
    const int n = 6;
    VtkMesh input = ball_grid(n);
    Quality before = quality(input);
    ASSERT_EQ(before.inverted, 0);
    ASSERT_LT(before.min, 0.5);
    std::string in = (dir / "ball.vtk").string();
    write_ascii_vtk(in, input);
    write_sphere_off(dir / "sphere.off", 48, 96);
    std::string out = (dir / "out.vtk").string();
    auto j = run_json("optimize " + in + " -o " + out + " --surface " + (dir / "sphere.off").string());
    EXPECT_EQ(j["after"]["inverted"].get<int>(), 0);
    EXPECT_GT(j["vertices"]["surface"].get<int>() + j["vertices"]["curve"].get<int>(), 0);
    VtkMesh output = read_ascii_vtk(out);
    ASSERT_EQ(output.points.size(), input.points.size());
    int moved_boundary = 0;
    for (std::size_t v = 0; v < input.points.size(); ++v) {
        if (!is_boundary_vertex(n, static_cast<int>(v))) continue;
        EXPECT_NEAR(norm(output.points[v]), 1.0, 2e-3) << "boundary vertex " << v << " left the sphere";
        if (output.points[v] != input.points[v]) ++moved_boundary;
    }
    EXPECT_GT(moved_boundary, 0);
    Quality after = quality(output);
    EXPECT_EQ(after.inverted, 0);
    EXPECT_GT(after.min, before.min);
    EXPECT_GT(after.mean, before.mean);
}

// --own-size on a mesh of two sizes (the tangled grid and a copy of it at 1/20 the size, apart):
// both ways untangle and optimize leave it untangled with the boundary held, and optimize gives
// other points with it than without, so the flag reaches the optimiser. untangle's Laplacian start
// untangles this mesh by itself, so there the optimiser has nothing to do and the points are the
// same. (That each hex is judged in its own size is tested in tests/opt/own_size_test.cpp.)
TEST(HexsheetOptCli, OwnSizeIsPassedToTheOptimiser) {
    auto dir = temp_dir();
    VtkMesh input = tangled_grid();
    const VtkMesh big = input;
    const int offset = static_cast<int>(big.points.size());
    for (const Point& p : big.points) input.points.push_back({2.0 + 0.05 * p[0], 0.05 * p[1], 0.05 * p[2]});
    for (Hex h : big.hexes) {
        for (int& v : h) v += offset;
        input.hexes.push_back(h);
    }
    ASSERT_GT(quality(input).inverted, 0);
    const std::string in = (dir / "two_sizes.vtk").string();
    write_ascii_vtk(in, input);
    for (const std::string command : {"untangle", "optimize"}) {
        std::vector<VtkMesh> outputs;
        for (const std::string flag : {"", " --own-size"}) {
            const std::string out = (dir / (command + (flag.empty() ? "_plain" : "_own") + ".vtk")).string();
            auto j = run_json(command + " " + in + " -o " + out + " --fix-boundary" + flag);
            EXPECT_EQ(j["after"]["inverted"].get<int>(), 0) << command << flag;
            outputs.push_back(read_ascii_vtk(out));
            const VtkMesh& output = outputs.back();
            ASSERT_EQ(output.points.size(), input.points.size()) << command << flag;
            EXPECT_EQ(quality(output).inverted, 0) << command << flag;
            for (std::size_t v = 0; v < input.points.size(); ++v)
                if (is_boundary_vertex(grid_n, static_cast<int>(v % static_cast<std::size_t>(offset)))) {
                    EXPECT_EQ(output.points[v], input.points[v]) << command << flag << ": boundary vertex " << v << " moved";
                }
        }
        std::size_t differ = 0;
        for (std::size_t v = 0; v < input.points.size(); ++v) differ += outputs[0].points[v] != outputs[1].points[v];
        if (command == std::string("optimize")) {
            EXPECT_GT(differ, 0u) << command << ": --own-size changed nothing";
        }
    }
}

TEST(HexsheetOptCli, EachUntanglerIsPassedToTheOptimiser) {
    auto dir = temp_dir();
    const VtkMesh input = tangled_grid();
    ASSERT_GT(quality(input).inverted, 0);
    const std::string in = (dir / "tangled.vtk").string();
    write_ascii_vtk(in, input);
    std::vector<VtkMesh> outputs;
    for (const std::string untangler : {"regularized", "own-size", "knupp"}) {
        const std::string out = (dir / (untangler + ".vtk")).string();
        // optimize, not untangle: untangle starts from Laplacian smoothing, which untangles this grid alone.
        auto j = run_json("optimize " + in + " -o " + out + " --untangler " + untangler);
        EXPECT_EQ(j["after"]["inverted"].get<int>(), 0) << untangler;
        outputs.push_back(read_ascii_vtk(out));
        EXPECT_EQ(quality(outputs.back()).inverted, 0) << untangler;
    }
    for (std::size_t a = 0; a < outputs.size(); ++a)
        for (std::size_t b = a + 1; b < outputs.size(); ++b) EXPECT_NE(outputs[a].points, outputs[b].points) << a << " and " << b << " gave the same mesh";
    EXPECT_EQ(run("untangle " + in + " -o " + (dir / "x.vtk").string() + " --untangler own_size").status, 2) << "a misspelt untangler is accepted";
}

TEST(HexsheetOptCli, SmoothMethods) {
    auto dir = temp_dir();
    VtkMesh input = tangled_grid();
    Quality before = quality(input);
    std::string in = (dir / "in.vtk").string();
    write_ascii_vtk(in, input);
    for (const std::string method : {"laplacian", "smart-laplacian"}) {
        std::string out = (dir / (method + ".vtk")).string();
        auto j = run_json("smooth " + in + " -o " + out + " --method " + method + " --fix-boundary");
        EXPECT_EQ(j["operation"], "smooth") << method;
        EXPECT_EQ(j["method"], method);
        VtkMesh output = read_ascii_vtk(out);
        expect_same_mesh_boundary_held(input, output, grid_n, method);
        Quality after = quality(output);
        EXPECT_EQ(j["before"]["inverted"].get<int>(), before.inverted) << method;
        EXPECT_EQ(j["after"]["inverted"].get<int>(), after.inverted) << method;
        EXPECT_NEAR(j["after"]["min_scaled_jacobian"].get<double>(), after.min, 1e-9) << method;
        if (method == "smart-laplacian") {
            EXPECT_GE(after.min, before.min);
            // Every hex is at least as good as the worst one was: no move made a hex worse than that.
            for (double sj : after.per_hex) EXPECT_GE(sj, before.min);
        }
    }
    // The default method is smart-laplacian and the default boundary is held.
    ASSERT_EQ(run("smooth " + in + " -o " + (dir / "default.vtk").string()).status, 0);
    VtkMesh smoothed = read_ascii_vtk(dir / "default.vtk");
    expect_same_mesh_boundary_held(input, smoothed, grid_n, "smooth (defaults)");
    EXPECT_GE(quality(smoothed).min, before.min);
    // centroidal-area moves the boundary, so it needs somewhere to slide.
    std::string centroidal = (dir / "centroidal.vtk").string();
    EXPECT_EQ(run("smooth " + in + " -o " + centroidal + " --method centroidal-area").status, 2);
    EXPECT_EQ(run("smooth " + in + " -o " + centroidal + " --method centroidal-area --fix-boundary").status, 2);
    EXPECT_FALSE(std::filesystem::exists(centroidal));
    EXPECT_EQ(run("smooth " + in + " -o " + centroidal + " --method centroidal-area --slide-boundary").status, 0);
    EXPECT_TRUE(std::filesystem::exists(centroidal));
}

TEST(HexsheetOptCli, BadInputs) {
    auto dir = temp_dir();
    VtkMesh input = tangled_grid();
    std::string in = (dir / "in.vtk").string();
    write_ascii_vtk(in, input);
    std::string out = (dir / "out.vtk").string();
    for (const std::string command : {"untangle", "optimize", "smooth"}) {
        EXPECT_EQ(run(command + " " + (dir / "missing.vtk").string() + " -o " + out).status, 2) << command;
        EXPECT_EQ(run(command + " " + in).status, 2) << command << " without -o";
        EXPECT_EQ(run(command + " " + in + " -o " + out + " --fix-boundary --slide-boundary").status, 2) << command;
        EXPECT_EQ(run(command + " " + in + " -o " + out + " --fixed " + (dir / "missing.txt").string()).status, 2) << command;
    }
    EXPECT_EQ(run("optimize " + in + " -o " + out + " --objective no-such-objective").status, 2);
    EXPECT_EQ(run("optimize " + in + " -o " + out + " --threshold 1.5").status, 2);
    EXPECT_EQ(run("smooth " + in + " -o " + out + " --method no-such-method").status, 2);

    std::ofstream(dir / "range.txt") << "10\n" << input.points.size() << "\n";
    std::ofstream(dir / "junk.txt") << "# comment\n10\n12 apples\n";
    std::ofstream(dir / "negative.txt") << "-1\n";
    for (const std::string command : {"untangle", "optimize", "smooth"}) {
        CommandResult range = run_stderr(command + " " + in + " -o " + out + " --fix-boundary --fixed " + (dir / "range.txt").string());
        EXPECT_EQ(range.status, 2) << command;
        EXPECT_NE(range.out.find((dir / "range.txt").string()), std::string::npos) << command << ": " << range.out;
        EXPECT_NE(range.out.find("line 2"), std::string::npos) << command << ": " << range.out;
        CommandResult junk = run_stderr(command + " " + in + " -o " + out + " --fixed " + (dir / "junk.txt").string());
        EXPECT_EQ(junk.status, 2) << command;
        EXPECT_NE(junk.out.find((dir / "junk.txt").string()), std::string::npos) << command << ": " << junk.out;
        EXPECT_NE(junk.out.find("line 3"), std::string::npos) << command << ": " << junk.out;
        EXPECT_EQ(run(command + " " + in + " -o " + out + " --fixed " + (dir / "negative.txt").string()).status, 2) << command;
    }
    EXPECT_FALSE(std::filesystem::exists(out));
}

}  // namespace
