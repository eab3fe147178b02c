// Tests of opening gaps and tunnels thinner than a cell (libsheet/src/thin_gaps.cpp) and of the
// pipeline with open_gaps.
#include "hexsheet/sheet/thin_gaps.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <functional>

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
        EXPECT_EQ(none.opened.size(), 0u);
        EXPECT_EQ(b.in_set[4], 1);
        const GapOpening one = open_gaps(b.mesh, b.in_set, b.gaps, 1);
        EXPECT_EQ(one.opened.size(), 1u);
        EXPECT_EQ(one.hexes, 1u);
        EXPECT_EQ(b.in_set[4], 0);
    }
    {
        // The middle row: taking it out splits the block in two, whatever the handles allowed.
        Block b({3, 4, 5});
        const GapOpening split = open_gaps(b.mesh, b.in_set, b.gaps, 5);
        EXPECT_EQ(split.groups, 1u);
        EXPECT_EQ(split.opened.size(), 0u);
        for (std::uint8_t f : b.in_set) EXPECT_EQ(f, 1);
    }
    {
        // A corner and an edge's middle, apart: two groups, each a dent, both opened.
        Block b({0, 5});
        const GapOpening dents = open_gaps(b.mesh, b.in_set, b.gaps, 0);
        EXPECT_EQ(dents.groups, 2u);
        EXPECT_EQ(dents.opened.size(), 2u);
        EXPECT_EQ(b.in_set[0], 0);
        EXPECT_EQ(b.in_set[5], 0);
    }
    {
        // A corner and the middle, sharing an edge: one group. Without them the ring around the
        // middle is still closed, at that edge (hexes 1 and 3 share it): a handle all the same.
        Block b({0, 4});
        const GapOpening g = open_gaps(b.mesh, b.in_set, b.gaps, 0);
        EXPECT_EQ(g.groups, 1u);
        EXPECT_EQ(g.opened.size(), 0u);
        EXPECT_EQ(open_gaps(b.mesh, b.in_set, b.gaps, 1).opened.size(), 1u);
    }
}

// A 7 x 7 x 1 slab of hexes (cell i + 7 j) with three groups opened, as open_gaps leaves them
// (largest first): a tunnel through the middle (24, 25) and two corner dents (0, then 6).
struct Slab {
    HexMesh mesh = make_grid(7, 7, 1);
    std::vector<std::uint8_t> in_set = std::vector<std::uint8_t>(49, 1), in_gap = std::vector<std::uint8_t>(49, 0);
    GapOpening opened;
    explicit Slab(std::vector<std::vector<Cell>> groups = {{Cell(24), Cell(25)}, {Cell(0)}, {Cell(6)}}) {
        opened.opened = std::move(groups);
        for (const auto& group : opened.opened)
            for (Cell c : group) {
                in_set[static_cast<std::size_t>(c.idx())] = 0;
                in_gap[static_cast<std::size_t>(c.idx())] = 1;
            }
    }
};

// A repair that, while hex `trigger` is out of the set (always, for -1), also takes out hex 36
// (well inside the slab, away from the other holes): it bores a handle, as the manifold repair can
// next to a channel.
std::function<bool(std::vector<std::uint8_t>&)> boring_repair(int trigger, int& calls) {
    return [trigger, &calls](std::vector<std::uint8_t>& set) {
        ++calls;
        if (trigger < 0 || !set[static_cast<std::size_t>(trigger)]) set[36] = 0;
        return true;
    };
}

TEST(ThinGaps, TheGroupWhoseRepairBoresAHandleIsClosedAgainAndTheSurfacesTunnelKept) {
    Slab s;
    int calls = 0;
    const GapRepair r = repair_within_genus(s.mesh, s.in_set, s.in_gap, s.opened, 1, 1, boring_repair(0, calls));
    // Repaired with every group open: the tunnel and hex 36, genus 2; with every group closed, 0.
    // Closing the last group (6) leaves it at 2 and is undone; closing the dent at 0 stops the
    // boring: genus 1, the tunnel's.
    EXPECT_TRUE(r.repaired);
    EXPECT_EQ(r.genus_before, 2);
    EXPECT_EQ(r.genus, 1);
    EXPECT_EQ(r.closed_groups, 1u);
    EXPECT_EQ(r.closed_hexes, 1u);
    EXPECT_EQ(r.repairs, 4u);
    EXPECT_EQ(calls, 4);
    EXPECT_EQ(r.kept_repair, 3u);
    EXPECT_EQ(s.in_set[0], 1);
    EXPECT_EQ(s.in_set[36], 1);
    EXPECT_EQ(s.in_set[6], 0);
    EXPECT_EQ(s.in_set[24], 0);
    EXPECT_EQ(s.in_set[25], 0);
    EXPECT_EQ(s.in_gap[0], 0);
    EXPECT_EQ(s.in_gap[6], 1);
    EXPECT_EQ(s.in_gap[24], 1);
}

TEST(ThinGaps, WithNoClosingThatKeepsTheSurfacesGenusAllGroupsAreClosedInTurn) {
    // Here the repair bores while the tunnel is open: closing a dent changes nothing, closing the
    // tunnel would go below the surface's genus 1, so the first pass keeps nothing and the second
    // closes the groups in the same order until the genus is at most 1.
    Slab s;
    int calls = 0;
    const GapRepair r = repair_within_genus(s.mesh, s.in_set, s.in_gap, s.opened, 1, 1, boring_repair(24, calls));
    EXPECT_EQ(r.genus_before, 2);
    EXPECT_EQ(r.genus, 0);
    EXPECT_EQ(r.closed_groups, 3u);
    EXPECT_EQ(r.closed_hexes, 4u);
    EXPECT_EQ(r.repairs, 8u);
    EXPECT_EQ(r.kept_repair, 7u);
    for (std::uint8_t f : s.in_set) EXPECT_EQ(f, 1);
    for (std::uint8_t f : s.in_gap) EXPECT_EQ(f, 0);
}

TEST(ThinGaps, ARepairedSetWithinTheGenusOrWithHandlesNotTheGapsDoingIsLeftAsTheRepairMadeIt) {
    Slab s;
    int calls = 0;
    const GapRepair r = repair_within_genus(s.mesh, s.in_set, s.in_gap, s.opened, 1, 2, boring_repair(0, calls));
    EXPECT_EQ(r.genus_before, 2);
    EXPECT_EQ(r.genus, 2);
    EXPECT_EQ(r.closed_groups, 0u);
    EXPECT_EQ(r.repairs, 1u);
    EXPECT_EQ(s.in_set[36], 0);
    EXPECT_EQ(s.in_set[0], 0);
    // A handle the repair bores whatever the gaps (the classification's own): the set with every
    // group closed has it too, so the dents stay open.
    Slab d({{Cell(0)}, {Cell(6)}});
    const GapRepair own = repair_within_genus(d.mesh, d.in_set, d.in_gap, d.opened, 0, 0, boring_repair(-1, calls));
    EXPECT_EQ(own.genus_before, 1);
    EXPECT_EQ(own.genus, 1);
    EXPECT_EQ(own.closed_groups, 0u);
    EXPECT_EQ(own.repairs, 2u);
    EXPECT_EQ(own.kept_repair, 0u);
    EXPECT_EQ(d.in_set[0], 0);
    EXPECT_EQ(d.in_set[6], 0);
    EXPECT_EQ(d.in_gap[0], 1);
    EXPECT_EQ(d.in_gap[6], 1);
    // A repair that fails: nothing is tried after it.
    Slab t;
    const GapRepair failed = repair_within_genus(t.mesh, t.in_set, t.in_gap, t.opened, 1, 1, [](std::vector<std::uint8_t>&) { return false; });
    EXPECT_FALSE(failed.repaired);
    EXPECT_EQ(failed.repairs, 1u);
    EXPECT_EQ(failed.closed_groups, 0u);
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
