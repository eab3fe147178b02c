// End-to-end tests of `hexsheet mesh` through popen: a UV sphere written here as OFF, the summary
// and the files the command writes judged from outside (check, info, the VTU text, the SVG).
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <numbers>

#include "cli_test_support.h"

namespace hexsheet_cli_test {
namespace {

// A UV sphere of radius r: poles plus rings, counter-clockwise seen from outside (or reversed);
// the north pole at `pole` r (above 1: a spike); z scaled by `squash` (below 1: a lens); without
// the triangles of the `open_rings` rings around the north pole (above 0: a bowl).
void write_sphere_off(const std::filesystem::path& path, double r, bool inside_out = false, double pole = 1.0, double squash = 1.0,
                      int open_rings = 0) {
    const int rings = 24, segments = 48;
    std::ofstream off(path);
    const int points = 2 + (rings - 1) * segments;
    const int triangles = 2 * segments * (rings - 1) - (open_rings > 0 ? segments * (2 * open_rings - 1) : 0);
    off << "OFF\n" << points << " " << triangles << " 0\n";
    off << 0 << " " << 0 << " " << pole * r * squash << "\n";
    for (int i = 1; i < rings; ++i)
        for (int j = 0; j < segments; ++j) {
            const double t = std::numbers::pi * i / rings, p = 2 * std::numbers::pi * j / segments;
            off << r * std::sin(t) * std::cos(p) << " " << r * std::sin(t) * std::sin(p) << " " << r * std::cos(t) * squash << "\n";
        }
    off << 0 << " " << 0 << " " << -r * squash << "\n";
    auto ring = [&](int i, int j) { return 1 + (i - 1) * segments + (j % segments); };
    auto tri = [&](int a, int b, int c) {
        if (inside_out) std::swap(b, c);
        off << "3 " << a << " " << b << " " << c << "\n";
    };
    if (open_rings == 0)
        for (int j = 0; j < segments; ++j) tri(0, ring(1, j), ring(1, j + 1));
    for (int i = std::max(1, open_rings); i < rings - 1; ++i)
        for (int j = 0; j < segments; ++j) {
            tri(ring(i, j), ring(i + 1, j), ring(i + 1, j + 1));
            tri(ring(i, j), ring(i + 1, j + 1), ring(i, j + 1));
        }
    for (int j = 0; j < segments; ++j) tri(points - 1, ring(rings - 1, j + 1), ring(rings - 1, j));
}

TEST(HexsheetMeshCli, MeshesASphereAndReportsWhatItWrote) {
    const auto dir = temp_dir();
    write_sphere_off(dir / "sphere.off", 2.0);
    const auto out = dir / "sphere.vtu";
    CommandResult r = run("mesh " + (dir / "sphere.off").string() + " -o " + out.string() + " --cells 2000 --json");
    ASSERT_EQ(r.status, 0) << r.out;
    auto j = nlohmann::json::parse(r.out, nullptr, false);
    ASSERT_FALSE(j.is_discarded()) << r.out;
    EXPECT_GT(j["hexes"].get<int>(), 1200);
    EXPECT_LT(j["hexes"].get<int>(), 3000);
    EXPECT_EQ(j["inverted"].get<int>(), 0);
    EXPECT_GE(j["min_scaled_jacobian"].get<double>(), 0.3);
    EXPECT_LT(std::abs(j["volume_change"].get<double>()), 0.005);
    EXPECT_LT(j["hausdorff_relative"].get<double>(), 0.015);
    EXPECT_EQ(j["boundary_genus"].get<int>(), 0);
    EXPECT_TRUE(j["surface"]["closed"].get<bool>());
    // The surface's volume, against the UV sphere's own volume bounds: below the ball of radius 2.
    EXPECT_LT(j["surface_volume"].get<double>(), 4.0 / 3.0 * std::numbers::pi * 8.0);
    EXPECT_GT(j["surface_volume"].get<double>(), 0.97 * 4.0 / 3.0 * std::numbers::pi * 8.0);
    ASSERT_TRUE(j["stages"].is_array());
    EXPECT_EQ(j["stages"][0]["name"], "diagnose");
    // The file: a valid hex mesh with as many cells, and the two cell arrays.
    EXPECT_EQ(run("check " + out.string()).status, 0);
    CommandResult info = run("info " + out.string() + " --json");
    ASSERT_EQ(info.status, 0);
    auto ij = nlohmann::json::parse(info.out, nullptr, false);
    EXPECT_EQ(ij["cells"].get<int>(), j["hexes"].get<int>());
    std::ifstream vtu(out);
    const std::string text((std::istreambuf_iterator<char>(vtu)), std::istreambuf_iterator<char>());
    EXPECT_NE(text.find("Name=\"material\""), std::string::npos);
    EXPECT_NE(text.find("Name=\"scaled_jacobian\""), std::string::npos);
}

// `hexsheet mesh SURFACE --cells 1500 --json` with `options`: the loosened nodes it reports (-1
// if none), after checking that it ran and left no hex inverted.
int loosened_nodes(const std::filesystem::path& surface, const std::string& options) {
    const auto out = std::filesystem::path(surface).replace_extension(".vtu");
    CommandResult r = run("mesh " + surface.string() + " -o " + out.string() + " --cells 1500 --json " + options);
    EXPECT_EQ(r.status, 0) << r.out;
    auto j = nlohmann::json::parse(r.out, nullptr, false);
    EXPECT_FALSE(j.is_discarded()) << r.out;
    EXPECT_EQ(j.value("inverted", -1), 0);
    return j.value("loosened_nodes", -1);
}

TEST(HexsheetMeshCli, QualityFloorReachesTheLibrary) {
    const auto dir = temp_dir();
    write_sphere_off(dir / "sphere.off", 2.0);
    const auto surface = dir / "sphere.off";
    EXPECT_EQ(loosened_nodes(surface, "--loosen-reach 0 --quality-floor 0"), 0);
    EXPECT_GT(loosened_nodes(surface, "--loosen-reach 0 --quality-floor 0.95"), 0);  // every hex of a sphere is below 0.95
    EXPECT_NE(run("mesh " + (dir / "sphere.off").string() + " -o " + (dir / "x.vtu").string() + " --quality-floor -1").status, 0);
    EXPECT_NE(run("mesh " + (dir / "sphere.off").string() + " -o " + (dir / "x.vtu").string() + " --loosen-reach -1").status, 0);
}

TEST(HexsheetMeshCli, LoosenReachReachesTheLibrary) {
    // A sphere with a spike narrower than a cell: the mesh ends about 0.8 cells short of its tip,
    // so with a loosen reach of half a cell (and no quality floor) surface nodes are let off there;
    // with none, none.
    const auto dir = temp_dir();
    write_sphere_off(dir / "spike.off", 2.0, false, 1.6);
    EXPECT_EQ(loosened_nodes(dir / "spike.off", "--threads 1 --quality-floor 0 --loosen-reach 0"), 0);
    EXPECT_GT(loosened_nodes(dir / "spike.off", "--threads 1 --quality-floor 0 --loosen-reach 0.5"), 0);
}

TEST(HexsheetMeshCli, RefineThinReachesTheLibrary) {
    // A lens 0.12 thick and 4 wide, thinner than the cells of 1,500 hexes: --refine-thin 1
    // refines the grid (reported in the JSON), unless --refine-budget 0.25 forbids it (all of the
    // lens is thin: refining it costs more than a quarter of the hexes); 0, the default, does not;
    // negative values are refused.
    const auto dir = temp_dir();
    write_sphere_off(dir / "lens.off", 2.0, false, 1.0, 0.03);
    auto refined_cells = [&](const std::string& options) {
        CommandResult r = run("mesh " + (dir / "lens.off").string() + " -o " + (dir / "lens.vtu").string() + " --cells 1500 --json " + options);
        EXPECT_EQ(r.status, 0) << r.out;
        auto j = nlohmann::json::parse(r.out, nullptr, false);
        EXPECT_FALSE(j.is_discarded()) << r.out;
        EXPECT_EQ(j.value("inverted", -1), 0);
        return j.is_discarded() ? -1 : j["refinement"].value("refined_cells", -1);
    };
    EXPECT_EQ(refined_cells(""), 0);
    EXPECT_GT(refined_cells("--refine-thin 1"), 0);
    EXPECT_EQ(refined_cells("--refine-thin 1 --refine-budget 0.25"), 0);
    EXPECT_NE(run("mesh " + (dir / "lens.off").string() + " -o " + (dir / "x.vtu").string() + " --refine-thin -1").status, 0);
    EXPECT_NE(run("mesh " + (dir / "lens.off").string() + " -o " + (dir / "x.vtu").string() + " --refine-thin 1 --refine-budget -1").status, 0);
}

TEST(HexsheetMeshCli, LiftReachesTheLibrary) {
    // The lift is a stage of its own by default; --lift 0 leaves it out; negative values are refused.
    const auto dir = temp_dir();
    write_sphere_off(dir / "ball.off", 1.0, false);
    auto has_lift = [&](const std::string& options) {
        CommandResult r = run("mesh " + (dir / "ball.off").string() + " -o " + (dir / "ball.vtu").string() + " --cells 1500 --json " + options);
        EXPECT_EQ(r.status, 0) << r.out;
        auto j = nlohmann::json::parse(r.out, nullptr, false);
        EXPECT_FALSE(j.is_discarded()) << r.out;
        if (j.is_discarded()) return false;
        for (const auto& stage : j["stages"])
            if (stage.value("name", "") == "lift") return true;
        return false;
    };
    EXPECT_TRUE(has_lift(""));
    EXPECT_FALSE(has_lift("--lift 0"));
    EXPECT_NE(run("mesh " + (dir / "ball.off").string() + " -o " + (dir / "x.vtu").string() + " --lift -1").status, 0);
}

// A unit ball (UV, as write_sphere_off) and a needle 0.16 thick along z from inside it to z = 2,
// its axis on the line x = y = 0.1: with --size 0.2 the grid's nodes lie on that line (the box
// is [-1, 1] across, 11 cells of 0.2 from -1.1), so no cell centre lies in the needle (the nearest
// sit 0.14 from its axis) and a uniform grid holds none of it beyond the ball.
void write_ball_and_needle_off(const std::filesystem::path& path) {
    const int rings = 24, segments = 48, points = 2 + (rings - 1) * segments, triangles = 2 * segments * (rings - 1);
    std::ofstream off(path);
    off << "OFF\n" << 2 * points << " " << 2 * triangles << " 0\n";
    const std::array<std::array<double, 6>, 2> parts{{{0, 0, 0, 1, 1, 1}, {0.1, 0.1, 1.45, 0.08, 0.08, 0.55}}};  // centre, radii
    for (const auto& e : parts) {
        off << e[0] << " " << e[1] << " " << e[2] + e[5] << "\n";
        for (int i = 1; i < rings; ++i)
            for (int j = 0; j < segments; ++j) {
                const double t = std::numbers::pi * i / rings, p = 2 * std::numbers::pi * j / segments;
                off << e[0] + e[3] * std::sin(t) * std::cos(p) << " " << e[1] + e[4] * std::sin(t) * std::sin(p) << " " << e[2] + e[5] * std::cos(t) << "\n";
            }
        off << e[0] << " " << e[1] << " " << e[2] - e[5] << "\n";
    }
    for (int part = 0; part < 2; ++part) {
        const int o = part * points;
        auto ring = [&](int i, int j) { return o + 1 + (i - 1) * segments + (j % segments); };
        auto tri = [&](int a, int b, int c) { off << "3 " << a << " " << b << " " << c << "\n"; };
        for (int j = 0; j < segments; ++j) tri(o, ring(1, j), ring(1, j + 1));
        for (int i = 1; i < rings - 1; ++i)
            for (int j = 0; j < segments; ++j) {
                tri(ring(i, j), ring(i + 1, j), ring(i + 1, j + 1));
                tri(ring(i, j), ring(i + 1, j + 1), ring(i, j + 1));
            }
        for (int j = 0; j < segments; ++j) tri(o + points - 1, ring(rings - 1, j + 1), ring(rings - 1, j));
    }
}

TEST(HexsheetMeshCli, RefineMissedBringsTheMeshToWhatTheGridMisses) {
    // On a uniform grid (no refined retry) the mesh stops at the ball, about 1 short of the
    // needle's tip; with --refine-missed the grid is refined there (reported in the JSON) and the
    // mesh reaches the needle. By default the uniform grid's run is retried so (--retry-missed).
    // The wall fill is off: it would hold the needle on the uniform grid.
    const auto dir = temp_dir();
    write_ball_and_needle_off(dir / "needle.off");
    auto mesh = [&](const std::string& options) {
        CommandResult r = run("mesh " + (dir / "needle.off").string() + " -o " + (dir / "needle.vtu").string() + " --size 0.2 --threads 1 --fill-walls 0 --json " + options);
        EXPECT_EQ(r.status, 0) << r.out;
        auto j = nlohmann::json::parse(r.out, nullptr, false);
        EXPECT_FALSE(j.is_discarded()) << r.out;
        EXPECT_EQ(j.value("inverted", -1), 0);
        return j;
    };
    const auto uniform = mesh("--retry-missed 0"), refined = mesh("--refine-missed 1"), retried = mesh("");
    ASSERT_FALSE(uniform.is_discarded() || refined.is_discarded() || retried.is_discarded());
    EXPECT_EQ(uniform["refinement"].value("refined_cells", -1), 0);
    EXPECT_EQ(uniform["refinement"].value("missed_triangles", -1), 0);
    EXPECT_GT(refined["refinement"].value("refined_cells", -1), 0);
    ASSERT_GT(uniform.value("surface_to_mesh", 0.0), 0.5) << "the case needs a needle the uniform grid loses";
    EXPECT_LT(refined.value("surface_to_mesh", 1.0), 0.5 * uniform.value("surface_to_mesh", 0.0));
    EXPECT_GT(retried["refinement"].value("missed_triangles", -1), 0);
    EXPECT_GT(retried["refinement"].value("refined_cells", -1), 0);
    EXPECT_LT(retried.value("surface_to_mesh", 1.0), 0.5 * uniform.value("surface_to_mesh", 0.0));
    EXPECT_NE(retried["notes"].dump().find("the refined grid's mesh is kept"), std::string::npos) << retried["notes"].dump();
    // By default the wall fill holds the needle's axis on the uniform grid; the JSON says how.
    CommandResult walled = run("mesh " + (dir / "needle.off").string() + " -o " + (dir / "needle.vtu").string() + " --size 0.2 --threads 1 --retry-missed 0 --json");
    ASSERT_EQ(walled.status, 0) << walled.out;
    const auto w = nlohmann::json::parse(walled.out, nullptr, false);
    ASSERT_FALSE(w.is_discarded()) << walled.out;
    EXPECT_GT(w.value("wall_hexes", -1), 0);
    EXPECT_FALSE(w.value("walls_against_topology", true));  // they hold the axis and add no handle
    EXPECT_EQ(uniform.value("wall_hexes", -1), 0);
    EXPECT_LT(w.value("surface_to_mesh", 1.0), 0.5 * uniform.value("surface_to_mesh", 0.0));
    for (const char* bad : {" --refine-missed -1", " --retry-missed -1", " --fill-walls -1"})
        EXPECT_NE(run("mesh " + (dir / "needle.off").string() + " -o " + (dir / "x.vtu").string() + bad).status, 0) << bad;
}

// A torus around the z axis (tube radius r around the circle of radius R), outward.
void write_torus_off(const std::filesystem::path& path, double big_r, double small_r) {
    const int nu = 96, nv = 48;
    std::ofstream off(path);
    off << "OFF\n" << nu * nv << " " << 2 * nu * nv << " 0\n";
    for (int i = 0; i < nu; ++i)
        for (int j = 0; j < nv; ++j) {
            const double u = 2 * std::numbers::pi * i / nu, v = 2 * std::numbers::pi * j / nv;
            off << (big_r + small_r * std::cos(v)) * std::cos(u) << " " << (big_r + small_r * std::cos(v)) * std::sin(u) << " "
                << small_r * std::sin(v) << "\n";
        }
    auto id = [&](int i, int j) { return (i % nu) * nv + (j % nv); };
    for (int i = 0; i < nu; ++i)
        for (int j = 0; j < nv; ++j) {
            off << "3 " << id(i, j) << " " << id(i + 1, j) << " " << id(i + 1, j + 1) << "\n";
            off << "3 " << id(i, j) << " " << id(i + 1, j + 1) << " " << id(i, j + 1) << "\n";
        }
}

TEST(HexsheetMeshCli, OpenGapsKeepsATunnelNarrowerThanACell) {
    // The torus' hole is 0.2 across, the cells 0.4: the hexes around it have their centres in the
    // tube, so without --open-gaps the mesh closes over it.
    const auto dir = temp_dir();
    write_torus_off(dir / "torus.off", 1.0, 0.9);
    auto genus = [&](const std::string& options) {
        CommandResult r = run("mesh " + (dir / "torus.off").string() + " -o " + (dir / "torus.vtu").string() + " --size 0.4 --threads 1 --json " + options);
        EXPECT_EQ(r.status, 0) << r.out;
        auto j = nlohmann::json::parse(r.out, nullptr, false);
        EXPECT_FALSE(j.is_discarded()) << r.out;
        EXPECT_EQ(j.value("inverted", -1), 0);
        EXPECT_EQ(j["surface"].value("genus", -1), 1);
        return std::pair{j.value("boundary_genus", -1), j.value("gap_hexes", -1)};
    };
    EXPECT_EQ(genus("--open-gaps 0"), std::pair(0, 0));
    const auto [open_genus, gap_hexes] = genus("");  // the default
    EXPECT_EQ(open_genus, 1);
    EXPECT_GT(gap_hexes, 0);
    EXPECT_NE(run("mesh " + (dir / "torus.off").string() + " -o " + (dir / "x.vtu").string() + " --open-gaps -1").status, 0);
    EXPECT_NE(run("mesh " + (dir / "torus.off").string() + " -o " + (dir / "x.vtu").string() + " --gap-walls -1").status, 0);
}

TEST(HexsheetMeshCli, PrintsASummaryAndDrawsTheHistogram) {
    const auto dir = temp_dir();
    write_sphere_off(dir / "sphere.off", 1.0);
    CommandResult r = run("mesh " + (dir / "sphere.off").string() + " -o " + (dir / "s.vtk").string() + " --cells 1500 --histogram " +
                          (dir / "sj.svg").string());
    ASSERT_EQ(r.status, 0) << r.out;
    for (const char* word : {"surface", "grid", "result", "quality", "volume", "hausdorff", "total"})
        EXPECT_NE(r.out.find(word), std::string::npos) << word << " missing from:\n" << r.out;
    std::ifstream svg(dir / "sj.svg");
    const std::string text((std::istreambuf_iterator<char>(svg)), std::istreambuf_iterator<char>());
    EXPECT_NE(text.find("<svg"), std::string::npos);
    EXPECT_NE(text.find("</svg>"), std::string::npos);
    EXPECT_TRUE(std::filesystem::exists(dir / "s.vtk"));
}

TEST(HexsheetMeshCli, TheUntanglerIsPassedToTheOptimiser) {
    // A plate 1.3 cells thick, slanted to the grid: placed, its sheets have inverted hexes; each
    // untangler ends in a valid mesh of its own.
    const auto dir = temp_dir();
    {
        std::ofstream off(dir / "plate.off");
        off << "OFF\n8 12 0\n";
        const double ca = std::cos(0.5), sa = std::sin(0.5), cb = std::cos(0.3), sb = std::sin(0.3);
        for (double x : {-0.5, 0.5})
            for (double y : {-0.5, 0.5})
                for (double z : {-0.065, 0.065}) {
                    const double y1 = y * ca - z * sa, z1 = y * sa + z * ca;
                    off << x * cb + z1 * sb << " " << y1 << " " << -x * sb + z1 * cb << "\n";
                }
        // Corner 4x + 2y + z; each side as two triangles, outward.
        for (const std::array<int, 4>& q : {std::array<int, 4>{0, 1, 3, 2}, {4, 6, 7, 5}, {0, 4, 5, 1}, {2, 3, 7, 6}, {0, 2, 6, 4}, {1, 5, 7, 3}})
            off << "3 " << q[0] << " " << q[1] << " " << q[2] << "\n3 " << q[0] << " " << q[2] << " " << q[3] << "\n";
    }
    std::vector<std::string> meshes;
    for (const std::string untangler : {"regularized", "own-size"}) {
        const auto out = dir / (untangler + ".vtk");
        CommandResult r = run("mesh " + (dir / "plate.off").string() + " -o " + out.string() + " --size 0.1 --threads 1 --json --untangler " + untangler);
        ASSERT_EQ(r.status, 0) << untangler << ": " << r.out;
        const auto j = nlohmann::json::parse(r.out);
        EXPECT_GT(j["placed_inverted"].get<int>(), 0) << untangler;
        EXPECT_EQ(j["inverted"].get<int>(), 0) << untangler;
        std::ifstream file(out);
        meshes.emplace_back((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
    }
    EXPECT_TRUE(meshes[0] != meshes[1]) << "--untangler changed nothing";
    EXPECT_EQ(run("mesh " + (dir / "plate.off").string() + " -o " + (dir / "x.vtk").string() + " --untangler knupp").status, 2);
}

TEST(HexsheetMeshCli, FlipsAnInsideOutSurfaceWithANote) {
    const auto dir = temp_dir();
    write_sphere_off(dir / "inv.off", 1.0, true);
    CommandResult r = run("mesh " + (dir / "inv.off").string() + " -o " + (dir / "inv.vtu").string() + " --cells 1500 --json");
    ASSERT_EQ(r.status, 0) << r.out;
    auto j = nlohmann::json::parse(r.out, nullptr, false);
    EXPECT_TRUE(j["surface"]["flipped"].get<bool>());
    EXPECT_EQ(j["inverted"].get<int>(), 0);
    EXPECT_GT(j["mesh_volume"].get<double>(), 0.0);
}

TEST(HexsheetMeshCli, ABowlIsMeshedAcrossItsOpening) {
    // A sphere open above 45 degrees from the pole: a hole about ten cells across. The mesh spans
    // it, valid, says so, and does not correct its volume to the bowl's (undefined) one.
    const auto dir = temp_dir();
    write_sphere_off(dir / "bowl.off", 1.0, false, 1.0, 1.0, 6);
    CommandResult r = run("mesh " + (dir / "bowl.off").string() + " -o " + (dir / "bowl.vtu").string() + " --cells 1500 --json");
    ASSERT_EQ(r.status, 0) << r.out;
    auto j = nlohmann::json::parse(r.out, nullptr, false);
    ASSERT_FALSE(j.is_discarded()) << r.out;
    EXPECT_FALSE(j["surface"]["closed"].get<bool>());
    EXPECT_EQ(j["surface"]["holes"].get<int>(), 1);
    EXPECT_EQ(j["inverted"].get<int>(), 0);
    EXPECT_GT(j["hole_nodes"].get<int>(), 0);
    EXPECT_EQ(j["volume_correction"]["scale"].get<double>(), 0.0);
    const std::string notes = j["notes"].dump();
    EXPECT_NE(notes.find("span holes"), std::string::npos) << notes;
    EXPECT_NE(notes.find("volume is not corrected"), std::string::npos) << notes;
    ASSERT_EQ(run("check " + (dir / "bowl.vtu").string()).status, 0);
}

TEST(HexsheetMeshCli, AMeshLeftInvertedNamesWhatIsWrongWithTheSurface) {
    // libcgal-demo's negative.off: six triangles of an open fan. Its winding number makes a thin
    // lens; placed and not optimised, its hexes are left inverted, and the error says the surface
    // is open. (Optimised, they are untangled: a valid mesh of a sliver of the lens.)
    const char* dir = std::getenv("HEXSHEET_DATA_DIR");
    const char* home = std::getenv("HOME");
    const std::filesystem::path base = dir ? dir : (home ? std::filesystem::path(home) / ".cache/hexsheet/data" : std::filesystem::path());
    const auto path = base / "data" / "meshes" / "negative.off";
    if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " is absent: run scripts/fetch-data.sh";
    const auto out = temp_dir() / "negative.vtu";
    CommandResult r = run_stderr("mesh " + path.string() + " -o " + out.string() + " --cells 3000 --no-optimize");
    ASSERT_EQ(r.status, 1) << r.out;
    EXPECT_NE(r.out.find("are inverted"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("is not ready to mesh (open)"), std::string::npos) << r.out;
}

TEST(HexsheetMeshCli, BadInputIsRefusedAndWritesNothing) {
    const auto dir = temp_dir();
    const auto out = dir / "never.vtu";
    CommandResult missing = run_stderr("mesh " + (dir / "absent.off").string() + " -o " + out.string());
    EXPECT_EQ(missing.status, 2);
    EXPECT_NE(missing.out.find("absent.off"), std::string::npos) << missing.out;
    {
        std::ofstream garbage(dir / "garbage.off");
        garbage << "OFF\n3 1 0\n0 0 0\n1 0\n";
    }
    CommandResult bad = run_stderr("mesh " + (dir / "garbage.off").string() + " -o " + out.string());
    EXPECT_EQ(bad.status, 2) << bad.out;
    EXPECT_FALSE(bad.out.empty());
    write_sphere_off(dir / "sphere.off", 1.0);
    CommandResult both = run_stderr("mesh " + (dir / "sphere.off").string() + " -o " + out.string() + " --size 0.1 --cells 100");
    EXPECT_EQ(both.status, 2);
    EXPECT_NE(both.out.find("excludes"), std::string::npos) << both.out;
    // A pipeline failure (nothing inside at this size) exits 1 and writes nothing either.
    ASSERT_EQ(run("grid --dims 2 2 2 --box 10 10 10 11 11 11 -o " + (dir / "far.vtu").string()).status, 0);
    CommandResult empty = run_stderr("mesh " + (dir / "sphere.off").string() + " -o " + out.string() + " --background " + (dir / "far.vtu").string());
    EXPECT_EQ(empty.status, 1) << empty.out;
    EXPECT_NE(empty.out.find("sphere.off"), std::string::npos) << empty.out;
    EXPECT_FALSE(std::filesystem::exists(out));
    EXPECT_EQ(run("mesh --help").status, 0);
}

}  // namespace
}  // namespace hexsheet_cli_test
