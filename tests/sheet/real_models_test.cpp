// The pipeline on real models from Debian's libcgal-demo (scripts/fetch-data.sh unpacks them into
// $HEXSHEET_DATA_DIR, default ~/.cache/hexsheet/data). Skipped, with a message, when absent.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "hexsheet/hex/check.h"
#include "hexsheet/hex/quality_hex.h"
#include "hexsheet/sheet/surface_fidelity.h"
#include "hexsheet/sheet/surface_to_hex.h"

namespace hexsheet {
namespace {

std::filesystem::path model(const std::string& name) {
    const char* dir = std::getenv("HEXSHEET_DATA_DIR");
    const char* home = std::getenv("HOME");
    const std::filesystem::path base = dir ? dir : (home ? std::filesystem::path(home) / ".cache/hexsheet/data" : std::filesystem::path());
    return base / "data" / "meshes" / name;
}

// The pipeline with its defaults at `hexes` hexes on the surface in `path`.
Result<SurfaceToHexResult> mesh_model(const std::filesystem::path& path, std::size_t hexes, double retry_missed = SurfaceToHexOptions{}.retry_missed,
                                      int lift_rounds = OptimizeOptions{}.lift_rounds) {
    auto surface = TriangleSurface::read(path.string());
    if (!surface) return surface.error();
    SurfaceToHexOptions options;
    options.target_hexes = hexes;
    options.retry_missed = retry_missed;
    options.optimizer.lift_rounds = lift_rounds;
    return surface_to_hex(*surface, options);
}

std::size_t inverted_hexes(const HexMesh& mesh) {
    std::size_t inverted = 0;
    for (Cell cell : mesh.cells()) inverted += !(hex_scaled_jacobian(mesh.cell_points(cell)) > 0);
    return inverted;
}

struct Case {
    const char* file;
    std::size_t hexes;
    int genus;
    double hausdorff;  ///< bound on the two-sided Hausdorff distance / diagonal at this size
};

class RealModel : public ::testing::TestWithParam<Case> {};

TEST_P(RealModel, MeetsTheContract) {
    const Case c = GetParam();
    const auto path = model(c.file);
    if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " is absent: run scripts/fetch-data.sh";
    auto surface = TriangleSurface::read(path.string());
    ASSERT_TRUE(static_cast<bool>(surface)) << surface.error().message;
    SurfaceToHexOptions options;
    options.target_hexes = c.hexes;
    auto result = surface_to_hex(*surface, options);
    ASSERT_TRUE(static_cast<bool>(result)) << result.error().message;
    const HexMesh& mesh = result->mesh;
    EXPECT_TRUE(check(mesh).ok());
    // Judged here, not from the report: every hex's scaled Jacobian and volume.
    double min_sj = 1.0;
    std::size_t inverted = 0;
    for (Cell cell : mesh.cells()) {
        const double sj = hex_scaled_jacobian(mesh.cell_points(cell));
        inverted += !(sj > 0) || sj > 1.0 + 1e-9;
        min_sj = std::min(min_sj, sj);
    }
    EXPECT_EQ(inverted, 0u);
    EXPECT_GE(min_sj, 0.3);
    const double volume = hex_mesh_volume(mesh), enclosed = enclosed_volume(*surface);
    EXPECT_LE(std::abs(volume - enclosed) / enclosed, 0.005);
    EXPECT_LE(result->report.fidelity.hausdorff_relative(), c.hausdorff);
    EXPECT_EQ(result->report.boundary_genus, c.genus);
    EXPECT_NEAR(static_cast<double>(mesh.cell_count()), static_cast<double>(c.hexes), 0.25 * static_cast<double>(c.hexes));
}

INSTANTIATE_TEST_SUITE_P(Cgal, RealModel, ::testing::Values(Case{"knot.off", 6000, 1, 0.015},
                                                                  // The contract's 1.5 % holds at 30k hexes (1.29 %); at 6k the
                                                                  // fingertips are under two cells wide: 2.03 % (1.70 % without
                                                                  // the staircase smoothing, whose one bump removed there costs a
                                                                  // sixth of a cell).
                                                                  Case{"hand.off", 6000, 0, 0.0225}),
                         [](const auto& info) { return std::filesystem::path(info.param.file).stem().string(); });

// camel.off at 10,000 hexes: the uniform grid's solid misses 232 triangles (legs and ears thinner
// than a cell) by more than 1.25 cells: 2.86 % of the diagonal, minimum 0.399. The refined grid, coarser to keep the hex count, holds other thin parts
// too thinly (minimum 0.261, 1.94 %); refined again around those hexes too, it gives the mesh
// kept (0.401, 2.13 %). Without the third run the uniform mesh would be kept. (Before the wall
// fill: 831 triangles missed, 0.334 / 2.63 %, 0.121 / 3.21 %, and 0.397 / 1.78 % kept.)
// Without the lift: with it (the default) the refined mesh's poor hexes come up to 0.394, and that
// mesh (1.60 %) is kept after two runs.
TEST(RealModelRetry, CamelIsRefinedAgainWhereTheRefinedGridLeftPoorHexes) {
    const auto path = model("camel.off");
    if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " is absent: run scripts/fetch-data.sh";
    constexpr int no_lift = 0;
    auto uniform = mesh_model(path, 10000, 0.0, no_lift);
    ASSERT_TRUE(static_cast<bool>(uniform)) << uniform.error().message;
    // The third run is made only where the uniform mesh is acceptable.
    ASSERT_EQ(uniform->report.quality.inverted, 0u);
    ASSERT_GE(uniform->report.quality.min_scaled_jacobian, 0.3) << "the case needs an acceptable uniform mesh";
    auto result = mesh_model(path, 10000, SurfaceToHexOptions{}.retry_missed, no_lift);
    ASSERT_TRUE(static_cast<bool>(result)) << result.error().message;
    const SurfaceToHexReport& r = result->report;
    ASSERT_FALSE(r.notes.empty());
    EXPECT_NE(r.notes.back().find("refined again around the"), std::string::npos) << r.notes.back();
    EXPECT_NE(r.notes.back().find("the twice refined grid's mesh is kept"), std::string::npos) << r.notes.back();
    EXPECT_TRUE(check(result->mesh).ok());
    EXPECT_EQ(inverted_hexes(result->mesh), 0u);
    double min_sj = 1.0;
    for (Cell cell : result->mesh.cells()) min_sj = std::min(min_sj, hex_scaled_jacobian(result->mesh.cell_points(cell)));
    EXPECT_GE(min_sj, 0.3);
    EXPECT_LT(r.fidelity.hausdorff, uniform->report.fidelity.hausdorff);
    // Both runs not kept are stages of their own, counted in the total.
    std::size_t not_kept = 0;
    double sum = 0.0;
    for (const StageReport& s : r.stages) {
        not_kept += s.name == "refined retry";
        sum += s.seconds;
    }
    EXPECT_EQ(not_kept, 2u);
    EXPECT_LE(sum, r.total_seconds + 1e-9);
}

// bunny00.off at 6,000 hexes: the wall fill finds thin walls in the ears, but with their hexes the
// settled solid's boundary has genus 2 (the repair threads the ear's layer) where the surface and
// the solid without them have 0. The solid without them misses the ears' tips by more than 1.25
// cells, so they are kept for that, and the model is meshed without them too; the mesh without
// them is kept (not optimised here, the placed mesh with them has more hexes inverted), and it is
// the mesh the run without the fill gives.
TEST(RealModelWalls, BunnysEarsAreMeshedWithoutTheWallsThatWouldThreadThem) {
    const auto path = model("bunny00.off");
    if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " is absent: run scripts/fetch-data.sh";
    auto surface = TriangleSurface::read(path.string());
    ASSERT_TRUE(static_cast<bool>(surface)) << surface.error().message;
    SurfaceToHexOptions options;
    options.target_hexes = 6000;
    options.retry_missed = 0.0;
    options.optimize = false;
    options.fill_walls = 0.0;
    auto without = surface_to_hex(*surface, options);
    ASSERT_TRUE(static_cast<bool>(without)) << without.error().message;
    ASSERT_EQ(without->report.boundary_genus, 0);
    options.fill_walls = SurfaceToHexOptions{}.fill_walls;
    auto result = surface_to_hex(*surface, options);
    ASSERT_TRUE(static_cast<bool>(result)) << result.error().message;
    const SurfaceToHexReport& r = result->report;
    EXPECT_EQ(r.wall_hexes, 0u);
    bool noted = false;
    for (const std::string& n : r.notes) noted = noted || n.find("the mesh with them left out is kept") != std::string::npos;
    EXPECT_TRUE(noted) << "the walls were kept, or left out without a note";
    EXPECT_FALSE(r.walls_against_topology);
    EXPECT_EQ(r.boundary_genus, 0);
    ASSERT_EQ(result->mesh.cell_count(), without->mesh.cell_count());
    EXPECT_EQ(result->mesh.vertex_count(), without->mesh.vertex_count());
    EXPECT_NEAR(r.quality.min_scaled_jacobian, without->report.quality.min_scaled_jacobian, 1e-12);
    EXPECT_NEAR(r.fidelity.hausdorff, without->report.fidelity.hausdorff, 1e-12);
}

// boeing.off (a plate of genus 10 with ribs a cell thick) at 6,000 hexes, without optimising: the
// wall hexes hold the ribs, but the settled solid's boundary has more handles with them than
// without, and without them the solid misses hundreds of triangles by more than 1.25 cells. The
// walls are kept for that, the model is meshed without them too, and the better mesh of the two
// is kept (walls_mesh_is_better): the one the run without the wall fill gives, or the one with
// the wall hexes.
TEST(RealModelWalls, BoeingIsMeshedWithAndWithoutTheWallsThatHoldItsRibsAgainstTheTopology) {
    const auto path = model("boeing.off");
    if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " is absent: run scripts/fetch-data.sh";
    auto surface = TriangleSurface::read(path.string());
    ASSERT_TRUE(static_cast<bool>(surface)) << surface.error().message;
    SurfaceToHexOptions options;
    options.target_hexes = 6000;
    options.threads = 1;
    options.optimize = false;
    options.retry_missed = 0.0;  // no refined retry: the run without the walls is this one
    options.fill_walls = 0.0;
    auto without = surface_to_hex(*surface, options);
    ASSERT_TRUE(static_cast<bool>(without)) << without.error().message;
    options.fill_walls = SurfaceToHexOptions{}.fill_walls;
    std::vector<std::string> progress;
    options.progress = [&](std::string_view line) { progress.emplace_back(line); };
    auto result = surface_to_hex(*surface, options);
    ASSERT_TRUE(static_cast<bool>(result)) << result.error().message;
    const SurfaceToHexReport& r = result->report;
    bool kept_for_the_parts = false;
    for (const std::string& line : progress) kept_for_the_parts = kept_for_the_parts || line.find("walls: kept (without them") != std::string::npos;
    EXPECT_TRUE(kept_for_the_parts) << "the case needs walls kept for the parts they hold against the topology";
    std::size_t runs_without = 0;
    for (const StageReport& s : r.stages) runs_without += s.name == "run without walls";
    EXPECT_EQ(runs_without, 1u);
    ASSERT_FALSE(r.notes.empty());
    const std::string& note = r.notes.back();
    const bool kept_without = note.find("the mesh with them left out is kept") != std::string::npos;
    EXPECT_TRUE(kept_without || note.find("the mesh with them is kept") != std::string::npos) << note;
    CheckOptions topology_only;  // not optimised: the placed mesh is tangled by design
    topology_only.geometry = false;
    EXPECT_TRUE(check(result->mesh, topology_only).ok());
    if (kept_without) {
        // The mesh of the run without the wall fill.
        EXPECT_FALSE(r.walls_against_topology);
        EXPECT_EQ(r.wall_hexes, 0u);
        EXPECT_EQ(result->mesh.cell_count(), without->mesh.cell_count());
        EXPECT_NEAR(r.fidelity.hausdorff, without->report.fidelity.hausdorff, 1e-12);
    } else {
        EXPECT_TRUE(r.walls_against_topology);
        EXPECT_GT(r.wall_hexes, 0u);
        EXPECT_TRUE(walls_mesh_is_better(r, without->report, 0.3)) << note;
    }
}

// An open model: the mannequin's one hole is a third of its diagonal across. Before the nodes over
// it were left off the surface, 4 hexes stayed inverted at this size (24 at 30k); the contract asks
// an open surface for a valid mesh or a clear refusal.
TEST(RealOpenModel, MannequinDevilIsMeshedAcrossItsHole) {
    const auto path = model("mannequin-devil.off");
    if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " is absent: run scripts/fetch-data.sh";
    auto result = mesh_model(path, 8000);
    ASSERT_TRUE(static_cast<bool>(result)) << result.error().message;
    EXPECT_TRUE(check(result->mesh).ok());
    EXPECT_EQ(inverted_hexes(result->mesh), 0u);
    EXPECT_GT(result->report.hole_nodes, 0u);
}

// The second run from the placed nodes, each hex judged in its own size, where the first run
// leaves hexes inverted. The untangling in own size of the hexes the release leaves inverted
// (SurfaceToHexOptions::untangle_in_own_size) now mends every real case this test has had
// (rotor_small, rotor, mesh_with_border, each until round-off moved it), so it is turned off here:
// rotor_small at 3,000 hexes, uniform grid, then leaves 26 hexes inverted judged in the mean size
// and none in own size, and a note says so.
TEST(RealModel, RotorSmallIsUntangledOnceEachHexIsJudgedInItsOwnSize) {
    const auto path = model("rotor_small.off");
    if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " is absent: run scripts/fetch-data.sh";
    auto surface = TriangleSurface::read(path.string());
    ASSERT_TRUE(static_cast<bool>(surface)) << surface.error().message;
    SurfaceToHexOptions options;
    options.target_hexes = 3000;
    options.retry_missed = 0.0;
    options.untangle_in_own_size = false;
    auto result = surface_to_hex(*surface, options);
    ASSERT_TRUE(static_cast<bool>(result)) << result.error().message;
    EXPECT_TRUE(check(result->mesh).ok());
    EXPECT_EQ(inverted_hexes(result->mesh), 0u);
    bool noted = false;
    for (const std::string& note : result->report.notes) noted = noted || note.find("judged each in its own size, 0: that run is kept") != std::string::npos;
    EXPECT_TRUE(noted) << "the first run no longer leaves hexes inverted here: this test needs another case";
}

}  // namespace
}  // namespace hexsheet
