// Tests of opening gaps and tunnels thinner than a cell (libsheet/src/thin_gaps.cpp) and of the
// pipeline with open_gaps.
#include "hexsheet/sheet/thin_gaps.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "hexsheet/hex/grid.h"
#include "hexsheet/hex/quality_hex.h"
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

std::vector<std::uint8_t> all_cells(const HexMesh& mesh) { return std::vector<std::uint8_t>(mesh.cell_slots(), 1); }

// Two unit balls `gap` apart along x, the gap centred on x = 0.
TriangleArrays two_balls(double gap) {
    TriangleArrays t = cases::icosphere(4, 1.0), right = cases::icosphere(4, 1.0);
    for (Vec3& p : t.points) p.x -= 1.0 + 0.5 * gap;
    const std::int32_t offset = static_cast<std::int32_t>(t.points.size());
    for (const Vec3& p : right.points) t.points.push_back({p.x + 1.0 + 0.5 * gap, p.y, p.z});
    for (const auto& tri : right.triangles) t.triangles.push_back({tri[0] + offset, tri[1] + offset, tri[2] + offset});
    return t;
}

TEST(ThinGaps, TheHexesTheMiddleOfANarrowGapPassesThroughAreFound) {
    const TriangleArrays model = two_balls(0.06);
    const TriangleSurface surface = surface_of(model);
    const WindingNumber winding(surface.points(), surface.triangles());
    const BackgroundGrid g = grid_around(model, 0.2);
    const GapCells gaps = find_gap_cells(g.mesh, all_cells(g.mesh), surface, winding, 1.0, 1.0, 1);
    ASSERT_GT(gaps.count, 0u);
    std::size_t flagged = 0;
    for (Cell c : g.mesh.cells()) {
        if (!gaps.in_gap[static_cast<std::size_t>(c.idx())]) continue;
        ++flagged;
        // The gap's middle is the plane x = 0, where the balls come within 0.2 of each other
        // (their walls face each other within a radius of about 0.45 around the x axis).
        double lo = 1e9, hi = -1e9, far = 0.0;
        for (const Vec3& p : g.mesh.cell_points(c)) {
            lo = std::min(lo, p.x);
            hi = std::max(hi, p.x);
        }
        const Vec3 centre = g.mesh.cell_centre(c);
        far = std::hypot(centre.y, centre.z);
        // x = 0 may be a plane of the grid: the middle is then on either side by rounding.
        EXPECT_LE(lo, 1e-9);
        EXPECT_GE(hi, -1e-9);
        EXPECT_LT(far, 0.75) << "a hex flagged far from the gap";
    }
    EXPECT_EQ(flagged, gaps.count);
    // A gap wider than the probes reach is left to the classification.
    const TriangleArrays wide = two_balls(0.5);
    const TriangleSurface wide_surface = surface_of(wide);
    const WindingNumber wide_winding(wide_surface.points(), wide_surface.triangles());
    const BackgroundGrid wg = grid_around(wide, 0.2);
    EXPECT_EQ(find_gap_cells(wg.mesh, all_cells(wg.mesh), wide_surface, wide_winding, 1.0, 1.0, 1).count, 0u);
}

TEST(ThinGaps, AThinSolidAndABallHaveNoGap) {
    TriangleArrays disc = cases::icosphere(4, 1.0);
    for (Vec3& p : disc.points) p.z *= 0.05;  // 0.1 thick: its two faces face away from each other
    for (const TriangleArrays& model : {disc, cases::icosphere(4, 1.0)}) {
        const TriangleSurface surface = surface_of(model);
        const WindingNumber winding(surface.points(), surface.triangles());
        const BackgroundGrid g = grid_around(model, 0.2);
        EXPECT_EQ(find_gap_cells(g.mesh, all_cells(g.mesh), surface, winding, 1.0, 1.0, 1).count, 0u);
    }
}

TEST(ThinGaps, AGapBetweenPartsThinnerThanTheWallsAskIsLeftClosed) {
    // Two discs 0.1 thick, 0.06 apart: opening the gap would leave each half a cell thick.
    TriangleArrays two = cases::icosphere(4, 1.0), upper = cases::icosphere(4, 1.0);
    for (Vec3& p : two.points) p = {p.x, p.y, 0.05 * p.z - 0.08};
    const std::int32_t offset = static_cast<std::int32_t>(two.points.size());
    for (const Vec3& p : upper.points) two.points.push_back({p.x, p.y, 0.05 * p.z + 0.08});
    for (const auto& tri : upper.triangles) two.triangles.push_back({tri[0] + offset, tri[1] + offset, tri[2] + offset});
    const TriangleSurface surface = surface_of(two);
    const WindingNumber winding(surface.points(), surface.triangles());
    const BackgroundGrid g = grid_around(two, 0.2);
    EXPECT_EQ(find_gap_cells(g.mesh, all_cells(g.mesh), surface, winding, 1.0, 1.0, 1).count, 0u);
    EXPECT_GT(find_gap_cells(g.mesh, all_cells(g.mesh), surface, winding, 1.0, 0.0, 1).count, 0u);  // walls of any thickness
}

TEST(ThinGaps, OnlyHexesOfTheSetAreFlagged) {
    const TriangleArrays model = two_balls(0.06);
    const TriangleSurface surface = surface_of(model);
    const WindingNumber winding(surface.points(), surface.triangles());
    const BackgroundGrid g = grid_around(model, 0.2);
    const std::vector<std::uint8_t> none(g.mesh.cell_slots(), 0);
    EXPECT_EQ(find_gap_cells(g.mesh, none, surface, winding, 1.0, 1.0, 1).count, 0u);
}

// A 3 x 3 x 1 block of hexes (cell i + 3 j) with the gap flags given.
struct Block {
    HexMesh mesh = make_grid(3, 3, 1);
    std::vector<std::uint8_t> in_set = std::vector<std::uint8_t>(9, 1);
    GapCells gaps;
    explicit Block(std::initializer_list<int> flagged) {
        gaps.in_gap.assign(9, 0);
        for (int c : flagged) gaps.in_gap[static_cast<std::size_t>(c)] = 1;
        gaps.count = flagged.size();
    }
};

TEST(ThinGaps, AGapIsOpenedOnlyIfItSplitsNoPartAndAddsNoHandleBeyondTheSurfaces) {
    {
        // The middle hex: taking it out leaves a ring, one handle.
        Block b({4});
        const GapOpening none = open_gaps(b.mesh, b.in_set, b.gaps, 0);
        EXPECT_EQ(none.groups, 1u);
        EXPECT_EQ(none.opened_groups, 0u);
        EXPECT_EQ(b.in_set[4], 1);
        const GapOpening one = open_gaps(b.mesh, b.in_set, b.gaps, 1);
        EXPECT_EQ(one.opened_groups, 1u);
        EXPECT_EQ(one.hexes, 1u);
        EXPECT_EQ(b.in_set[4], 0);
    }
    {
        // The middle row: taking it out splits the block in two, whatever the handles allowed.
        Block b({3, 4, 5});
        const GapOpening split = open_gaps(b.mesh, b.in_set, b.gaps, 5);
        EXPECT_EQ(split.groups, 1u);
        EXPECT_EQ(split.opened_groups, 0u);
        for (std::uint8_t f : b.in_set) EXPECT_EQ(f, 1);
    }
    {
        // A corner and an edge's middle, apart: two groups, each a dent, both opened.
        Block b({0, 5});
        const GapOpening dents = open_gaps(b.mesh, b.in_set, b.gaps, 0);
        EXPECT_EQ(dents.groups, 2u);
        EXPECT_EQ(dents.opened_groups, 2u);
        EXPECT_EQ(b.in_set[0], 0);
        EXPECT_EQ(b.in_set[5], 0);
    }
    {
        // A corner and the middle, sharing an edge: one group. Without them the ring around the
        // middle is still closed, at that edge (hexes 1 and 3 share it): a handle all the same.
        Block b({0, 4});
        const GapOpening g = open_gaps(b.mesh, b.in_set, b.gaps, 0);
        EXPECT_EQ(g.groups, 1u);
        EXPECT_EQ(g.opened_groups, 0u);
        EXPECT_EQ(open_gaps(b.mesh, b.in_set, b.gaps, 1).opened_groups, 1u);
    }
}

TEST(SurfaceToHex, ATunnelNarrowerThanACellIsKeptOpen) {
    // A torus whose hole is 0.2 across, meshed with cells of 0.4: the hexes around the hole all
    // have their centres in the tube, so the classification alone closes it.
    const TriangleSurface surface = surface_of(cases::torus(1.0, 0.9, 96, 48));
    SurfaceToHexOptions options;
    options.size = 0.4;
    options.threads = 1;
    options.open_gaps = 0.0;
    auto closed = surface_to_hex(surface, options);
    ASSERT_TRUE(static_cast<bool>(closed)) << closed.error().message;
    EXPECT_EQ(closed->report.boundary_genus, 0);  // the case holds
    EXPECT_EQ(closed->report.gap_hexes, 0u);
    options.open_gaps = 1.0;  // the default
    auto open = surface_to_hex(surface, options);
    ASSERT_TRUE(static_cast<bool>(open)) << open.error().message;
    test::expect_valid(open->mesh, "torus with a narrow hole");
    EXPECT_GT(open->report.gap_hexes, 0u);
    EXPECT_EQ(open->report.boundary_genus, 1);
    EXPECT_EQ(open->report.quality.inverted, 0u);
    EXPECT_LT(open->report.fidelity.surface_to_mesh, closed->report.fidelity.surface_to_mesh);
}

}  // namespace
}  // namespace hexsheet
