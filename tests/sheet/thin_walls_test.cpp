// Tests of holding walls thinner than a cell (libsheet/src/thin_walls.cpp) and of the pipeline
// with fill_walls.
#include "hexsheet/sheet/thin_walls.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <tuple>

#include "hexsheet/hex/grid.h"
#include "hexsheet/sheet/background_grid.h"
#include "hexsheet/sheet/surface_to_hex.h"
#include "sheet/sheet_test_support.h"
#include "sheet/surface_grid_support.h"
#include "surface_cases.h"

namespace hexsheet {
namespace {

using cases::TriangleArrays;

using test::grid_around;
using test::surface_of;

// A unit disc 0.1 thick at its centre (a flattened sphere), tilted by 30 degrees about x, so its
// middle crosses the grid's layers of centres at an angle.
TriangleArrays tilted_disc() {
    TriangleArrays t = cases::icosphere(4, 1.0);
    const double c = std::cos(std::numbers::pi / 6.0), s = std::sin(std::numbers::pi / 6.0);
    for (Vec3& p : t.points) {
        const Vec3 q{p.x, p.y, 0.05 * p.z};
        p = {q.x, c * q.y - s * q.z, s * q.y + c * q.z};
    }
    return t;
}

// The centre rule: one flag per cell slot, set where the winding number at the centre is above 1/2.
std::vector<std::uint8_t> centres_inside(const HexMesh& mesh, const WindingNumber& winding) {
    std::vector<Vec3> centres;
    std::vector<std::size_t> slots;
    for (Cell c : mesh.cells()) {
        centres.push_back(mesh.cell_centre(c));
        slots.push_back(static_cast<std::size_t>(c.idx()));
    }
    const std::vector<double> w = winding.at(centres, 1);
    std::vector<std::uint8_t> in(mesh.cell_slots(), 0);
    for (std::size_t i = 0; i < slots.size(); ++i) in[slots[i]] = w[i] > 0.5;
    return in;
}

// Points of the disc's middle (the tilted z = 0 plane) within `radius` of its centre, 0.05 apart.
std::vector<Vec3> middle_points(double radius) {
    const double c = std::cos(std::numbers::pi / 6.0), s = std::sin(std::numbers::pi / 6.0);
    std::vector<Vec3> out;
    for (double x = -radius; x <= radius; x += 0.05)
        for (double y = -radius; y <= radius; y += 0.05)
            if (x * x + y * y <= radius * radius) out.push_back({x, c * y, s * y});
    return out;
}

// How many of `points` no hex of the set holds in its bounding box.
std::size_t points_not_held(const HexMesh& mesh, const std::vector<std::uint8_t>& in_set, const std::vector<Vec3>& points) {
    std::size_t missed = 0;
    for (const Vec3& p : points) {
        bool held = false;
        for (Cell c : mesh.cells()) {
            if (!in_set[static_cast<std::size_t>(c.idx())]) continue;
            Vec3 lo = mesh.cell_points(c)[0], hi = lo;
            for (const Vec3& q : mesh.cell_points(c)) {
                lo = {std::min(lo.x, q.x), std::min(lo.y, q.y), std::min(lo.z, q.z)};
                hi = {std::max(hi.x, q.x), std::max(hi.y, q.y), std::max(hi.z, q.z)};
            }
            if (p.x >= lo.x && p.x <= hi.x && p.y >= lo.y && p.y <= hi.y && p.z >= lo.z && p.z <= hi.z) {
                held = true;
                break;
            }
        }
        missed += !held;
    }
    return missed;
}

TEST(ThinWalls, TheHexesTheMiddleOfAThinWallPassesThroughAreMovedInside) {
    const TriangleArrays model = tilted_disc();
    const TriangleSurface surface = surface_of(model);
    const WindingNumber winding(surface.points(), surface.triangles());
    const BackgroundGrid g = grid_around(model, 0.2);
    std::vector<std::uint8_t> in_set = centres_inside(g.mesh, winding);
    // Half a cell thick at the centre, thinner outwards: the centres miss most of the middle.
    const std::vector<Vec3> middle = middle_points(0.8);
    const std::size_t missed_before = points_not_held(g.mesh, in_set, middle);
    ASSERT_GT(missed_before, middle.size() / 4) << "the case: the centre rule leaves holes in the wall";

    const WallCells walls = find_wall_cells(g.mesh, in_set, surface, winding, 1.5, 1);
    ASSERT_GT(walls.count, 0u);
    std::size_t flagged = 0;
    const double c = std::cos(std::numbers::pi / 6.0), s = std::sin(std::numbers::pi / 6.0);
    for (Cell cell : g.mesh.cells()) {
        const std::size_t i = static_cast<std::size_t>(cell.idx());
        if (!walls.in_wall[i]) continue;
        ++flagged;
        EXPECT_FALSE(in_set[i]) << "only hexes outside the set are flagged";
        // Within a cell's half-diagonal of the middle plane, whose normal is (0, -s, c).
        const Vec3 centre = g.mesh.cell_centre(cell);
        EXPECT_LT(std::abs(-s * centre.y + c * centre.z), 0.5 * std::sqrt(3.0) * 0.2 + 1e-9);
        in_set[i] = 1;
    }
    EXPECT_EQ(flagged, walls.count);
    // Every point of the middle away from the thin rim is held now.
    EXPECT_EQ(points_not_held(g.mesh, in_set, middle), 0u) << "of " << middle.size() << ", " << missed_before << " missed before";
}

TEST(ThinWalls, ABallAndAFullSetHaveNoWallToFill) {
    // A ball of radius 1: its walls are far thicker than the probes reach (1.5 cells of 0.2).
    const TriangleArrays ball = cases::icosphere(4, 1.0);
    const TriangleSurface ball_surface = surface_of(ball);
    const WindingNumber ball_winding(ball_surface.points(), ball_surface.triangles());
    const BackgroundGrid bg = grid_around(ball, 0.2);
    EXPECT_EQ(find_wall_cells(bg.mesh, centres_inside(bg.mesh, ball_winding), ball_surface, ball_winding, 1.5, 1).count, 0u);
    // The disc, with every hex already in the set, or with no probe.
    const TriangleArrays disc = tilted_disc();
    const TriangleSurface disc_surface = surface_of(disc);
    const WindingNumber disc_winding(disc_surface.points(), disc_surface.triangles());
    const BackgroundGrid dg = grid_around(disc, 0.2);
    EXPECT_EQ(find_wall_cells(dg.mesh, std::vector<std::uint8_t>(dg.mesh.cell_slots(), 1), disc_surface, disc_winding, 1.5, 1).count, 0u);
    EXPECT_EQ(find_wall_cells(dg.mesh, centres_inside(dg.mesh, disc_winding), disc_surface, disc_winding, 0.0, 1).count, 0u);
    EXPECT_GT(find_wall_cells(dg.mesh, centres_inside(dg.mesh, disc_winding), disc_surface, disc_winding, 1.5, 1).count, 0u);
}

TEST(ThinWalls, AWallIsFilledOnlyIfItAddsNoHandleBeyondTheSurfaces) {
    // A 3 x 3 x 1 block (cell i + 3 j): the set is a U (0, 1, 2, 3, 5), the wall closes it over
    // the middle hex into a ring.
    const HexMesh mesh = make_grid(3, 3, 1);
    auto run = [&](long max_handles) {
        std::vector<std::uint8_t> in_set(9, 0);
        for (int c : {0, 1, 2, 3, 5}) in_set[static_cast<std::size_t>(c)] = 1;
        WallCells walls;
        walls.in_wall.assign(9, 0);
        for (int c : {6, 7, 8}) walls.in_wall[static_cast<std::size_t>(c)] = 1;
        walls.in_wall[0] = 1;  // already in the set: not a wall hex to move
        walls.count = 4;
        const WallFilling filled = fill_walls(mesh, in_set, walls, max_handles);
        EXPECT_EQ(filled.groups, 1u);
        return std::tuple{filled, in_set, walls};
    };
    {
        const auto [filled, in_set, walls] = run(0);
        EXPECT_EQ(filled.filled_groups, 0u);
        EXPECT_EQ(filled.hexes, 0u);
        EXPECT_EQ(in_set[7], 0);
        EXPECT_EQ(walls.count, 0u);  // the flags left out are cleared
        EXPECT_EQ(walls.in_wall[7], 0);
    }
    {
        const auto [filled, in_set, walls] = run(1);  // a surface with a handle
        EXPECT_EQ(filled.filled_groups, 1u);
        EXPECT_EQ(filled.hexes, 3u);
        EXPECT_EQ(in_set[7], 1);
        EXPECT_EQ(in_set[0], 1);
        EXPECT_EQ(walls.count, 3u);
        EXPECT_EQ(walls.in_wall[0], 0);
    }
}

// A hollow ball: the unit sphere outside, a sphere of radius 0.9 inside it facing inwards.
TriangleArrays hollow_ball() {
    TriangleArrays t = cases::icosphere(4, 1.0), inner = cases::icosphere(4, 0.9);
    const std::int32_t offset = static_cast<std::int32_t>(t.points.size());
    for (const Vec3& p : inner.points) t.points.push_back(p);
    for (const auto& tri : inner.triangles) t.triangles.push_back({tri[0] + offset, tri[2] + offset, tri[1] + offset});
    return t;
}

TEST(SurfaceToHex, AShellThinnerThanACellHasNoHolesThroughIt) {
    // A shell 0.1 thick meshed with cells of 0.2: by the centre rule alone its hexes are scattered
    // over it and the mesh has holes through it (its boundary is not the two spheres).
    const TriangleSurface surface = surface_of(hollow_ball());
    SurfaceToHexOptions options;
    options.size = 0.2;
    options.threads = 1;
    options.fill_walls = 0.0;
    auto holed = surface_to_hex(surface, options);
    ASSERT_TRUE(static_cast<bool>(holed)) << holed.error().message;
    ASSERT_FALSE(holed->report.boundary_components == 2u && holed->report.boundary_genus == 0)
        << "the case: the centre rule leaves holes through the shell";
    EXPECT_EQ(holed->report.wall_hexes, 0u);
    options.fill_walls = SurfaceToHexOptions{}.fill_walls;  // the default
    auto held = surface_to_hex(surface, options);
    ASSERT_TRUE(static_cast<bool>(held)) << held.error().message;
    test::expect_valid(held->mesh, "hollow ball");
    EXPECT_GT(held->report.wall_hexes, 0u);
    EXPECT_EQ(held->report.boundary_components, 2u) << "holed: " << holed->report.boundary_components << " boundaries, genus " << holed->report.boundary_genus
                                                    << ", " << holed->report.fidelity.surface_to_mesh << " from the surface";
    EXPECT_EQ(held->report.boundary_genus, 0);
    EXPECT_EQ(held->report.quality.inverted, 0u);
    EXPECT_LT(held->report.fidelity.surface_to_mesh, holed->report.fidelity.surface_to_mesh);
}

}  // namespace
}  // namespace hexsheet
