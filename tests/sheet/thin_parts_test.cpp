// Tests of finding thin parts and sizing the refined background around them
// (libsheet/src/thin_parts.cpp, adaptive_grid.cpp) and of the pipeline with --refine-thin.
#include "hexsheet/sheet/thin_parts.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "hexsheet/hex/quality_hex.h"
#include "hexsheet/sheet/surface_to_hex.h"
#include "sheet/sheet_test_support.h"
#include "sheet/surface_grid_support.h"
#include "surface_cases.h"

namespace hexsheet {
namespace {

using cases::TriangleArrays;

// An icosphere squashed along z: a disc `thickness` thick and 2 wide.
TriangleArrays disc(double thickness) {
    TriangleArrays t = cases::icosphere(4, 1.0);
    for (Vec3& p : t.points) p.z *= 0.5 * thickness;
    return t;
}

using test::grid_around;
using test::surface_of;

TEST(ThinParts, ADiscThinnerThanTheCellsIsFoundAndABallIsNot) {
    const TriangleArrays thin = disc(0.1), ball = cases::icosphere(4, 1.0);
    const ThinPartMarks a = mark_thin_parts(grid_around(thin, 0.2), surface_of(thin), 0.2);
    // Away from its rim the disc is 0.1 thick everywhere: most triangles are in a thin part.
    EXPECT_GT(a.thin_samples, thin.triangles.size() / 2);
    EXPECT_GT(a.marked_cells, 0u);
    EXPECT_EQ(a.boxes, 1u);  // one part, one box
    const ThinPartMarks b = mark_thin_parts(grid_around(ball, 0.2), surface_of(ball), 0.2);
    EXPECT_EQ(b.thin_samples, 0u);
    EXPECT_EQ(b.marked_cells, 0u);
    for (std::uint8_t m : b.marks) EXPECT_EQ(m, 0);
}

TEST(ThinParts, ANarrowGapIsFoundWhereItsWallsFaceEachOther) {
    // Two balls 0.06 apart along x: only near the gap are walls facing each other that close.
    TriangleArrays two = cases::icosphere(4, 1.0), right = cases::icosphere(4, 1.0);
    for (Vec3& p : two.points) p.x -= 1.03;
    const std::int32_t offset = static_cast<std::int32_t>(two.points.size());
    for (Vec3& p : right.points) two.points.push_back({p.x + 1.03, p.y, p.z});
    for (const auto& t : right.triangles) two.triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
    const BackgroundGrid g = grid_around(two, 0.2);
    const ThinPartMarks m = mark_thin_parts(g, surface_of(two), 0.2);
    EXPECT_GT(m.thin_samples, 0u);
    EXPECT_LT(m.thin_samples, two.triangles.size() / 20);
    for (int k = 0; k <= g.nz; ++k)
        for (int j = 0; j <= g.ny; ++j)
            for (int i = 0; i <= g.nx; ++i)
                if (m.marks[static_cast<std::size_t>(i + (g.nx + 1) * (j + (g.ny + 1) * k))]) {
                    EXPECT_LT(std::abs(g.lo.x + i * g.size), 0.6) << "a node marked far from the gap, at x = " << g.lo.x + i * g.size;
                }
}

// Moves the points of `t` from `first` on in y and z so that the x axis through them lies on a
// line of grid nodes of the cells of 0.2 around `t` (they stay within its extent in y and z, so
// the grid stays as it is).
void onto_a_node_line(TriangleArrays& t, std::size_t first) {
    const BackgroundGrid g = test::grid_around(t, 0.2);
    const double y = g.lo.y + std::round(-g.lo.y / g.size) * g.size, z = g.lo.z + std::round(-g.lo.z / g.size) * g.size;
    for (std::size_t i = first; i < t.points.size(); ++i) t.points[i] += Vec3{0.0, y, z};
}

// A unit ball with a needle 0.16 thick along x from inside it to x = 2, its axis on a line of
// grid nodes of the cells of 0.2 around it: no cell centre lies in the needle (the nearest sit
// 0.1 off its axis in y and in z, 0.14 from it), so a uniform grid holds none of it beyond the
// ball; refined in 27, centres 0.047 off its axis lie in it from x = 1 to 1.9.
TriangleArrays ball_with_a_needle() {
    TriangleArrays t = cases::icosphere(4, 1.0), needle = cases::icosphere(4, 1.0);
    const std::int32_t offset = static_cast<std::int32_t>(t.points.size());
    for (const Vec3& p : needle.points) t.points.push_back({1.45 + 0.55 * p.x, 0.08 * p.y, 0.08 * p.z});
    for (const auto& tri : needle.triangles) t.triangles.push_back({tri[0] + offset, tri[1] + offset, tri[2] + offset});
    // The needle stays within the ball's extent in y and z: moving it there leaves the grid as is.
    onto_a_node_line(t, static_cast<std::size_t>(offset));
    return t;
}

TEST(ThinParts, WhatAUniformGridMissesIsFoundAndWhatItHoldsIsNot) {
    const TriangleArrays model = ball_with_a_needle();
    const TriangleSurface surface = surface_of(model);
    const WindingNumber winding(surface.points(), surface.triangles());
    const BackgroundGrid g = grid_around(model, 0.2);
    std::size_t centres_in_needle = 0;
    for (Cell c : g.mesh.cells()) {
        const Vec3 p = g.mesh.cell_centre(c);
        centres_in_needle += p.x > 1.0 && winding.at(p) > 0.5;
    }
    ASSERT_EQ(centres_in_needle, 0u) << "the case needs a needle the grid misses";
    const ThinPartMarks m = mark_missed_parts(g, surface, winding, 1.5 * g.size, 1);
    // The needle's part beyond 1.5 cells of the ball's cells, and nothing of the ball.
    EXPECT_GT(m.thin_samples, 0u);
    EXPECT_LT(m.thin_samples, model.triangles.size() / 2);
    EXPECT_EQ(m.boxes, 1u);
    std::size_t marked = 0;
    double lowest = 1e9;
    for (int k = 0; k <= g.nz; ++k)
        for (int j = 0; j <= g.ny; ++j)
            for (int i = 0; i <= g.nx; ++i)
                if (m.marks[static_cast<std::size_t>(i + (g.nx + 1) * (j + (g.ny + 1) * k))]) {
                    ++marked;
                    const Vec3 node = g.lo + Vec3{double(i), double(j), double(k)} * g.size;
                    lowest = std::min(lowest, node.x);
                    EXPECT_LT(std::max(std::abs(node.y), std::abs(node.z)), 0.6) << "a node marked far from the needle";
                }
    EXPECT_GT(marked, 0u);
    // The grid's nodes lie at x = ..., 0.5, 0.7, 0.9, ...: the ball's cells on the needle's axis
    // end at 0.9 (the next one's centre, x = 1, lies outside). The box reaches into the cells the
    // grid holds by one cell and its margin, down to 0.5, and not further onto the ball.
    EXPECT_LT(lowest, 0.71) << "the box stops short of the cells the grid holds";
    EXPECT_GT(lowest, 0.49) << "the box reaches far onto the ball";
    std::vector<std::uint8_t> closed = m.marks;
    EXPECT_EQ(close_refinement_marks(g.nx, g.ny, g.nz, closed), 0u);
    // A disc thinner than the cells that the grid's centres still hold is thin but not missed.
    const TriangleArrays held = disc(0.1);
    const TriangleSurface held_surface = surface_of(held);
    const WindingNumber held_winding(held_surface.points(), held_surface.triangles());
    const BackgroundGrid hg = grid_around(held, 0.2);
    EXPECT_GT(mark_thin_parts(hg, held_surface, 0.2).thin_samples, 0u);
    EXPECT_EQ(mark_missed_parts(hg, held_surface, held_winding, 1.5 * hg.size, 1).thin_samples, 0u);
}

// A unit ball with a spike of four long triangles: a pyramid on a small triangle inside the ball
// at x = 0.8 (radius 0.16) to an apex at x = 2, its axis on a line of grid nodes of the cells of
// 0.2 around it (as the needle's), so no cell centre lies in it beyond the ball. The side
// triangles' centres (x about 1.2) lie within reach of the ball's cells: only samples nearer the
// apex show the part missed.
TriangleArrays ball_with_a_spike() {
    TriangleArrays t = cases::icosphere(4, 1.0);
    const std::int32_t o = static_cast<std::int32_t>(t.points.size());
    for (int k = 0; k < 3; ++k) {
        const double a = 2.0 * 3.14159265358979 * k / 3.0;
        t.points.push_back({0.8, 0.16 * std::cos(a), 0.16 * std::sin(a)});
    }
    t.points.push_back({2.0, 0.0, 0.0});
    // Outward: the base faces -x, the sides away from the axis.
    t.triangles.push_back({o, o + 2, o + 1});
    for (int k = 0; k < 3; ++k) t.triangles.push_back({o + k, o + (k + 1) % 3, o + 3});
    // The spike stays within the ball's extent in y and z: moving it there leaves the grid as is.
    onto_a_node_line(t, static_cast<std::size_t>(o));
    return t;
}

TEST(ThinParts, TheApexOfASpikeOfLongTrianglesIsFoundAndItsBoxReachesWhatTheGridHolds) {
    const TriangleArrays model = ball_with_a_spike();
    const TriangleSurface surface = surface_of(model);
    const WindingNumber winding(surface.points(), surface.triangles());
    ASSERT_GT(winding.at(model.points.back() - Vec3{0.05, 0.0, 0.0}), 0.5) << "the spike faces out";
    const BackgroundGrid g = grid_around(model, 0.2);
    const ThinPartMarks m = mark_missed_parts(g, surface, winding, 1.25 * g.size, 1);
    EXPECT_EQ(m.boxes, 1u);
    EXPECT_GE(m.thin_samples, 3u);  // the three sides
    double lowest = 1e9, highest = -1e9;
    for (int k = 0; k <= g.nz; ++k)
        for (int j = 0; j <= g.ny; ++j)
            for (int i = 0; i <= g.nx; ++i)
                if (m.marks[static_cast<std::size_t>(i + (g.nx + 1) * (j + (g.ny + 1) * k))]) {
                    const double x = g.lo.x + i * g.size;
                    lowest = std::min(lowest, x);
                    highest = std::max(highest, x);
                }
    EXPECT_GE(highest, 2.0) << "the apex's cell";
    // Down the spike into the ball's cells that the grid holds (they end at x = 0.9, as the
    // needle's), by a cell and the box's margin, and not further.
    EXPECT_LT(lowest, 0.71) << "the box stops short of the cells the grid holds";
    EXPECT_GT(lowest, 0.49) << "the box reaches far onto the ball";
}

TEST(SurfaceToHex, TheRefinedRetryBringsTheMeshToTheApexOfASpike) {
    const TriangleSurface surface = surface_of(ball_with_a_spike());
    SurfaceToHexOptions options;
    options.size = 0.2;
    options.threads = 1;
    options.retry_missed = 0.0;
    auto uniform = surface_to_hex(surface, options);
    ASSERT_TRUE(static_cast<bool>(uniform)) << uniform.error().message;
    ASSERT_GT(uniform->report.fidelity.surface_to_mesh, 0.4) << "the case needs an apex the uniform grid loses";
    options.retry_missed = 1.25;
    auto retried = surface_to_hex(surface, options);
    ASSERT_TRUE(static_cast<bool>(retried)) << retried.error().message;
    ASSERT_FALSE(retried->report.notes.empty());
    EXPECT_GT(retried->report.refined_cells, 0u) << retried->report.notes.back();
    EXPECT_EQ(retried->report.quality.inverted, 0u);
    test::expect_valid(retried->mesh, "ball with a spike, retried on a refined grid");
    EXPECT_LT(retried->report.fidelity.surface_to_mesh, 0.6 * uniform->report.fidelity.surface_to_mesh);
}

// A square plate 1 wide and 0.13 thick, turned 0.5 about x and then 0.3 about y: at cells of 0.1
// a wall about a cell thick at an angle to the grid, which leaves a hex inverted (one thread).
TriangleArrays slanted_plate() {
    TriangleArrays t;
    const double ca = std::cos(0.5), sa = std::sin(0.5), cb = std::cos(0.3), sb = std::sin(0.3);
    for (double x : {-0.5, 0.5})
        for (double y : {-0.5, 0.5})
            for (double z : {-0.065, 0.065}) {
                const double y1 = y * ca - z * sa, z1 = y * sa + z * ca;
                t.points.push_back({x * cb + z1 * sb, y1, -x * sb + z1 * cb});
            }
    // Corner 4x + 2y + z; each side as two triangles, outward.
    for (const std::array<std::int32_t, 4>& q : std::vector<std::array<std::int32_t, 4>>{
             {0, 1, 3, 2}, {4, 6, 7, 5}, {0, 4, 5, 1}, {2, 3, 7, 6}, {0, 2, 6, 4}, {1, 5, 7, 3}}) {
        t.triangles.push_back({q[0], q[1], q[2]});
        t.triangles.push_back({q[0], q[2], q[3]});
    }
    return t;
}

// The slanted plate at a cell size that makes it 1.3 cells thick, one thread, no retry, no
// own-size untangling of what the release leaves inverted, and no wall fill (with it no hex is
// left inverted: below).
SurfaceToHexOptions plate_options() {
    SurfaceToHexOptions options;
    options.size = 0.1;
    options.threads = 1;
    options.retry_missed = 0.0;
    options.untangle_in_own_size = false;
    options.fill_walls = 0.0;
    return options;
}

TEST(SurfaceToHex, TheSlantedPlatesWallHeldByItsMiddlesHexesLeavesNoHexInverted) {
    const TriangleSurface surface = surface_of(slanted_plate());
    SurfaceToHexOptions options = plate_options();
    auto left = surface_to_hex(surface, options);
    ASSERT_TRUE(static_cast<bool>(left)) << left.error().message;
    ASSERT_GT(left->report.quality.inverted, 0u) << "the case needs hexes left inverted without the wall fill";
    options.fill_walls = SurfaceToHexOptions{}.fill_walls;
    auto held = surface_to_hex(surface, options);
    ASSERT_TRUE(static_cast<bool>(held)) << held.error().message;
    test::expect_valid(held->mesh, "slanted plate, its wall held");
    EXPECT_GT(held->report.wall_hexes, 0u);
    EXPECT_EQ(held->report.quality.inverted, 0u);
}

TEST(SurfaceToHex, HexesLeftInvertedAreUntangledInTheirOwnSize) {
    // After the release some hexes of the plate's sheets stay inverted; untangled once more in
    // their own size, none does.
    const TriangleSurface surface = surface_of(slanted_plate());
    SurfaceToHexOptions options = plate_options();
    auto left = surface_to_hex(surface, options);
    ASSERT_TRUE(static_cast<bool>(left)) << left.error().message;
    ASSERT_GT(left->report.quality.inverted, 0u) << "the case needs hexes left inverted after the release";
    options.untangle_in_own_size = true;
    auto untangled = surface_to_hex(surface, options);
    ASSERT_TRUE(static_cast<bool>(untangled)) << untangled.error().message;
    EXPECT_EQ(untangled->report.quality.inverted, 0u);
    EXPECT_EQ(untangled->report.hexes, left->report.hexes);
}

TEST(SurfaceToHex, TheRefinedRetryRunsWhereTheUniformGridLeftHexesInverted) {
    // The plate, its hexes left inverted by the release alone.
    const TriangleSurface surface = surface_of(slanted_plate());
    SurfaceToHexOptions options = plate_options();
    auto uniform = surface_to_hex(surface, options);
    ASSERT_TRUE(static_cast<bool>(uniform)) << uniform.error().message;
    ASSERT_GT(uniform->report.quality.inverted, 0u) << "the case needs a mesh left inverted";
    options.retry_missed = 1.25;
    auto retried = surface_to_hex(surface, options);
    ASSERT_TRUE(static_cast<bool>(retried)) << retried.error().message;
    const auto& notes = retried->report.notes;
    EXPECT_TRUE(std::any_of(notes.begin(), notes.end(), [](const std::string& n) {
        return n.find("hexes inverted: the grid refined around them gave") != std::string::npos;
    })) << (notes.empty() ? std::string() : notes.back());
    // Whichever run is kept leaves no more inverted than the uniform grid's.
    EXPECT_LE(retried->report.quality.inverted, uniform->report.quality.inverted) << notes.back();
}

TEST(SurfaceToHex, AMeshNotOptimisedIsNotRetriedForItsInvertedHexes) {
    // Placed but not optimised, a mesh is tangled by design: no second run for that.
    const TriangleSurface surface = surface_of(slanted_plate());
    SurfaceToHexOptions options;
    options.size = 0.1;
    options.threads = 1;
    options.optimize = false;
    auto placed = surface_to_hex(surface, options);
    ASSERT_TRUE(static_cast<bool>(placed)) << placed.error().message;
    ASSERT_GT(placed->report.quality.inverted, 0u) << "the case needs a placement with hexes inverted";
    EXPECT_EQ(placed->report.refined_cells, 0u);
    for (const std::string& n : placed->report.notes) EXPECT_EQ(n.find("hexes inverted:"), std::string::npos) << n;
}

TEST(SurfaceToHex, TheRefinedRetrySharesTheOptimisersTimeLimit) {
    const TriangleSurface surface = surface_of(ball_with_a_spike());
    SurfaceToHexOptions options;
    options.size = 0.2;
    options.threads = 1;
    options.retry_missed = 1.25;
    // A limit the first run's optimisation spends at once: nothing is left for a second run.
    options.optimizer.time_limit_seconds = 1e-9;
    auto spent = surface_to_hex(surface, options);
    ASSERT_TRUE(static_cast<bool>(spent)) << spent.error().message;
    EXPECT_EQ(spent->report.refined_cells, 0u);
    EXPECT_GT(spent->report.missed_triangles, 0u);
    const auto& notes = spent->report.notes;
    EXPECT_TRUE(std::any_of(notes.begin(), notes.end(), [](const std::string& n) { return n.find("time limit was spent") != std::string::npos; }));
    test::expect_valid(spent->mesh, "ball with a spike, the time limit spent");
    // A limit with room left: the retry runs within what the first run left of it.
    options.optimizer.time_limit_seconds = 600.0;
    auto roomy = surface_to_hex(surface, options);
    ASSERT_TRUE(static_cast<bool>(roomy)) << roomy.error().message;
    EXPECT_GT(roomy->report.refined_cells, 0u);
    EXPECT_FALSE(std::any_of(roomy->report.notes.begin(), roomy->report.notes.end(),
                             [](const std::string& n) { return n.find("time limit was spent") != std::string::npos; }));
}

// A thin disc above two balls with a narrow gap between them: two boxes to refine. The disc's box
// is nearly all thin surface and holds few cells inside; the gap's box holds a few thin triangles
// and the balls' cells around them.
TriangleArrays disc_over_a_gap() {
    TriangleArrays t = cases::icosphere(4, 1.0), right = cases::icosphere(4, 1.0), top = disc(0.05);
    for (Vec3& p : t.points) p.x -= 1.03;
    auto append = [&t](const TriangleArrays& more, Vec3 shift) {
        const std::int32_t offset = static_cast<std::int32_t>(t.points.size());
        for (const Vec3& p : more.points) t.points.push_back(p + shift);
        for (const auto& tri : more.triangles) t.triangles.push_back({tri[0] + offset, tri[1] + offset, tri[2] + offset});
    };
    append(right, {1.03, 0, 0});
    append(top, {0, 0, 2.0});
    return t;
}

TEST(ThinParts, WhatTheSolidMissesCountsTheCellsItDropped) {
    // A ball the grid holds: its solid, as the winding number gives it, misses nothing; the same
    // solid without its cells beyond x = 0.5 (as if an island there had been dropped) misses the
    // ball's cap beyond about 0.75, and the cells to refine around reach back into the solid.
    const TriangleArrays model = cases::icosphere(3, 1.0);
    const TriangleSurface surface = surface_of(model);
    const WindingNumber winding(surface.points(), surface.triangles());
    const BackgroundGrid g = grid_around(model, 0.2);
    std::vector<Vec3> held, cut;
    for (int k = 0; k < g.nz; ++k)
        for (int j = 0; j < g.ny; ++j)
            for (int i = 0; i < g.nx; ++i) {
                const Vec3 centre = g.lo + Vec3{i + 0.5, j + 0.5, k + 0.5} * g.size;
                if (winding.at(centre) <= 0.5) continue;
                held.push_back(centre);
                if (centre.x < 0.5) cut.push_back(centre);
            }
    const MissedParts whole = missed_parts_of_solid(g, surface, held, 1.25 * g.size, 1);
    EXPECT_EQ(whole.triangles, 0u);
    EXPECT_TRUE(whole.points.empty());
    const MissedParts part = missed_parts_of_solid(g, surface, cut, 1.25 * g.size, 1);
    ASSERT_GT(part.triangles, 0u);
    EXPECT_LT(part.triangles, model.triangles.size() / 4);
    double lowest = 1e9;
    for (const Vec3& p : part.points) {
        EXPECT_GT(p.x, 0.2) << "a cell to refine far from the part cut away";
        lowest = std::min(lowest, p.x);
    }
    EXPECT_LT(lowest, 0.5) << "the cells to refine do not reach back into the solid";
}

// A ball the grid (cells of 0.2) holds well, and a refinement around the parts it misses and the
// points given, with nothing thin sought.
struct BallWithNothingToRefine {
    TriangleArrays model = cases::icosphere(3, 1.0);
    TriangleSurface surface = surface_of(model);
    WindingNumber winding{surface.points(), surface.triangles()};
    BackgroundGrid g = grid_around(model, 0.2);
    ThinRefinement refinement{.thin_cells = 0.0, .budget = 0.0, .missed_cells = 1.25, .points = {}};
};

TEST(ThinParts, GivenPointsAreRefinedAroundInABoxOfTheirOwn) {
    // Nothing thin, nothing missed; a point given inside the ball gets the cells around its own
    // cell refined, and only those.
    BallWithNothingToRefine ball;
    auto& [model, surface, winding, g, refinement] = ball;
    ASSERT_EQ(mark_parts_to_refine(g, surface, winding, refinement, 1).boxes, 0u) << "the case needs a ball with nothing to refine";
    const Vec3 point{0.35, -0.25, 0.1};
    refinement.points = {point};
    const ThinPartMarks m = mark_parts_to_refine(g, surface, winding, refinement, 1);
    EXPECT_EQ(m.boxes, 1u);
    EXPECT_EQ(m.thin_samples, 0u);
    // The point's cell and one more on each side: 3 x 3 x 3 cells, their 4 x 4 x 4 nodes.
    EXPECT_EQ(m.marked_cells, 27u);
    std::size_t marked = 0;
    for (int k = 0; k <= g.nz; ++k)
        for (int j = 0; j <= g.ny; ++j)
            for (int i = 0; i <= g.nx; ++i)
                if (m.marks[static_cast<std::size_t>(i + (g.nx + 1) * (j + (g.ny + 1) * k))]) {
                    ++marked;
                    const Vec3 node = g.lo + Vec3{double(i), double(j), double(k)} * g.size;
                    const Vec3 d = node - point;
                    EXPECT_LE(std::max({std::abs(d.x), std::abs(d.y), std::abs(d.z)}), 2.0 * g.size + 1e-9) << "a node marked far from the point";
                }
    EXPECT_EQ(marked, 64u);
    // A point outside the grid adds nothing.
    refinement.points = {Vec3{50.0, 0.0, 0.0}};
    EXPECT_EQ(mark_parts_to_refine(g, surface, winding, refinement, 1).boxes, 0u);
}

TEST(ThinParts, ABoxOneCellShortOfTheGridsBorderReachesIt) {
    // Points whose boxes (their cell and one more on each side) would end one cell short of the
    // grid's border along x, on either side: the box takes in that last layer too, so no graded
    // layer holds the surface's far side there; the other axes keep their 3 cells.
    BallWithNothingToRefine ball;
    auto& [model, surface, winding, g, refinement] = ball;
    for (const double x : {0.55, -0.55}) {
        const Vec3 point{x, -0.25, 0.1};
        const int i = static_cast<int>(std::floor((point.x - g.lo.x) / g.size));
        const bool high = x > 0.0;
        ASSERT_EQ(high ? i + 1 : i - 1, high ? g.nx - 2 : 1) << "the case needs the box one cell short of the border";
        refinement.points = {point};
        const ThinPartMarks m = mark_parts_to_refine(g, surface, winding, refinement, 1);
        ASSERT_EQ(m.box_list.size(), 1u);
        const ThinBox& box = m.box_list.front();
        EXPECT_EQ(box.lo[0], high ? i - 1 : 0);
        EXPECT_EQ(box.hi[0], high ? g.nx - 1 : i + 1);
        EXPECT_EQ(box.hi[1] - box.lo[1], 2);
        EXPECT_EQ(box.hi[2] - box.lo[2], 2);
        EXPECT_EQ(m.marked_cells, 36u);
    }
}

TEST(SurfaceToHex, TheGridIsRefinedAroundGivenPoints) {
    const TriangleSurface surface = surface_of(cases::icosphere(3, 1.0));
    SurfaceToHexOptions options;
    options.size = 0.2;
    options.threads = 1;
    options.refine_at = {Vec3{0.35, -0.25, 0.1}};
    auto result = surface_to_hex(surface, options);
    ASSERT_TRUE(static_cast<bool>(result)) << result.error().message;
    EXPECT_EQ(result->report.refined_cells, 27u);
    EXPECT_GT(result->report.transition_cells, 0u);
    EXPECT_EQ(result->report.quality.inverted, 0u);
    test::expect_valid(result->mesh, "ball refined around a point");
}

TEST(ThinParts, TheBudgetKeepsTheBoxesWorthMostPerHex) {
    const TriangleArrays model = disc_over_a_gap();
    const TriangleSurface surface = surface_of(model);
    const WindingNumber winding(surface.points(), surface.triangles());
    const BackgroundGrid g = grid_around(model, 0.2);
    const ThinPartMarks all = mark_thin_parts(g, surface, 0.2);
    ASSERT_EQ(all.boxes, 2u) << "the case needs the disc's box and the gap's";
    auto marked_below = [&](const ThinPartMarks& m, double z, bool below) {
        std::size_t n = 0;
        for (int k = 0; k <= g.nz; ++k)
            for (int j = 0; j <= g.ny; ++j)
                for (int i = 0; i <= g.nx; ++i)
                    n += m.marks[static_cast<std::size_t>(i + (g.nx + 1) * (j + (g.ny + 1) * k))] && ((g.lo.z + k * g.size < z) == below);
        return n;
    };
    ASSERT_GT(marked_below(all, 1.5, true), 0u);   // the gap's
    ASSERT_GT(marked_below(all, 1.5, false), 0u);  // the disc's

    // No limit, or room for everything: nothing dropped, the same marks.
    ThinPartMarks unlimited = all;
    const double total = fit_refinement_budget(unlimited, g, winding, 0.0, 1);
    EXPECT_GT(total, 0.0);
    EXPECT_EQ(unlimited.marks, all.marks);
    ThinPartMarks roomy = all;
    EXPECT_EQ(fit_refinement_budget(roomy, g, winding, total, 1), total);
    EXPECT_EQ(roomy.marks, all.marks);

    // Room for all but a little: the gap's box goes, the disc's stays, and no more is spent.
    ThinPartMarks tight = all;
    const double spent = fit_refinement_budget(tight, g, winding, 0.999 * total, 1);
    EXPECT_LE(spent, 0.999 * total);
    EXPECT_EQ(tight.boxes, 1u);
    EXPECT_EQ(tight.dropped_boxes, 1u);
    EXPECT_EQ(marked_below(tight, 1.5, true), 0u);
    EXPECT_EQ(marked_below(tight, 1.5, false), marked_below(all, 1.5, false));
    EXPECT_LT(tight.marked_cells, all.marked_cells);
    EXPECT_LT(tight.boxed_area, all.boxed_area);
    // What is kept needs no closure: the templates take every cell as it is.
    std::vector<std::uint8_t> closed = tight.marks;
    EXPECT_EQ(close_refinement_marks(g.nx, g.ny, g.nz, closed), 0u);

    // Room for nothing: nothing refined.
    ThinPartMarks none = all;
    EXPECT_EQ(fit_refinement_budget(none, g, winding, 1.0, 1), 0.0);
    EXPECT_EQ(none.boxes, 0u);
    EXPECT_EQ(none.marked_cells, 0u);
    for (std::uint8_t m : none.marks) EXPECT_EQ(m, 0);
}

TEST(AdaptiveGrid, TheRefinedGridIsSizedToTheTargetCount) {
    const TriangleArrays thin = disc(0.12);
    const TriangleSurface surface = surface_of(thin);
    const WindingNumber winding(surface.points(), surface.triangles());
    BackgroundGridOptions options;
    options.target_hexes = 4000;
    Vec3 lo{-1, -1, -0.06}, hi{1, 1, 0.06};
    double volume = 0;
    for (const auto& t : thin.triangles) volume += triple_product(thin.points[t[0]], thin.points[t[1]], thin.points[t[2]]) / 6.0;
    auto a = make_adaptive_grid(lo, hi, volume, surface.area(), surface, winding, options, ThinRefinement{}, 1, [](const std::string&) {});
    ASSERT_TRUE(static_cast<bool>(a)) << a.error().message;
    ASSERT_TRUE(a->refined.has_value());
    EXPECT_GT(a->refined->refined_cells, 0u);
    EXPECT_NEAR(a->estimated_hexes / 4000.0, 1.0, 0.1);
    // The refined parts cost hexes: the cells are coarser than a uniform grid's for the same count.
    EXPECT_GT(a->grid.size, size_for_target_hexes(volume, surface.area(), 4000));
    // A given size is kept.
    options.size = 0.1;
    auto fixed = make_adaptive_grid(lo, hi, volume, surface.area(), surface, winding, options, ThinRefinement{}, 1, [](const std::string&) {});
    ASSERT_TRUE(static_cast<bool>(fixed));
    EXPECT_EQ(fixed->grid.size, 0.1);
    EXPECT_EQ(fixed->rounds, 1);
}

// What the refinement gives today: a valid mesh of about the target count on the refined grid.
// Not yet a closer one: on this disc the Hausdorff distance grows (0.065 -> 0.083), the cells
// elsewhere being coarser to pay for the refined ones (docs/benchmarks.md).
TEST(SurfaceToHex, RefiningAThinDiscGivesAValidMeshOfAboutTheTargetCount) {
    // A disc 0.05 thick at about 3,000 hexes: uniform cells are thicker than the disc.
    const TriangleSurface surface = surface_of(disc(0.05));
    SurfaceToHexOptions options;
    options.target_hexes = 3000;
    options.threads = 1;
    auto uniform = surface_to_hex(surface, options);
    ASSERT_TRUE(static_cast<bool>(uniform)) << uniform.error().message;
    EXPECT_EQ(uniform->report.refined_cells, 0u);
    ASSERT_GT(uniform->report.size, 0.05);  // the case holds
    options.refine_thin = 1.0;
    // The disc is all thin: refining it costs more than a quarter of the hexes, so with that budget
    // it is not refined, and the report says why.
    options.refine_budget = 0.25;
    auto within_budget = surface_to_hex(surface, options);
    ASSERT_TRUE(static_cast<bool>(within_budget)) << within_budget.error().message;
    EXPECT_EQ(within_budget->report.refined_cells, 0u);
    bool noted = false;
    for (const std::string& n : within_budget->report.notes) noted = noted || n.find("more hexes than the budget") != std::string::npos;
    EXPECT_TRUE(noted);
    options.refine_budget = 0.0;  // no limit, the default
    auto refined = surface_to_hex(surface, options);
    ASSERT_TRUE(static_cast<bool>(refined)) << refined.error().message;
    test::expect_valid(refined->mesh, "refined disc");
    EXPECT_GT(refined->report.refined_cells, 0u);
    std::size_t inverted = 0;
    for (Cell c : refined->mesh.cells()) inverted += hex_scaled_jacobian(refined->mesh.cell_points(c)) <= 0.0;
    EXPECT_EQ(inverted, 0u);
    EXPECT_NEAR(static_cast<double>(refined->report.hexes) / 3000.0, 1.0, 0.25);
    EXPECT_GT(refined->report.size, uniform->report.size);  // coarser where not refined
}

TEST(SurfaceToHex, RefineThinIsNotAppliedWithBothSidesKeptAndSaysSo) {
    SurfaceToHexOptions options;
    options.target_hexes = 2000;
    options.threads = 1;
    options.keep = KeepSides::both;
    options.refine_thin = 1.0;
    options.optimize = false;
    auto r = surface_to_hex(surface_of(disc(0.05)), options);
    ASSERT_TRUE(static_cast<bool>(r)) << r.error().message;
    EXPECT_EQ(r->report.refined_cells, 0u);
    bool noted = false;
    for (const std::string& n : r->report.notes) noted = noted || n.find("not refined around thin parts") != std::string::npos;
    EXPECT_TRUE(noted);
}

TEST(SurfaceToHex, ANeedleThinnerThanACellIsHeldByTheWallFill) {
    // The needle's axis runs along a line of grid nodes: no cell centre lies in it, and without
    // the wall fill the mesh stops at the ball.
    const TriangleSurface surface = surface_of(ball_with_a_needle());
    SurfaceToHexOptions options;
    options.size = 0.2;
    options.threads = 1;
    options.retry_missed = 0.0;
    options.fill_walls = 0.0;
    auto lost = surface_to_hex(surface, options);
    ASSERT_TRUE(static_cast<bool>(lost)) << lost.error().message;
    ASSERT_GT(lost->report.fidelity.surface_to_mesh, 0.5) << "the case needs a needle the centre rule loses";
    options.fill_walls = SurfaceToHexOptions{}.fill_walls;
    auto held = surface_to_hex(surface, options);
    ASSERT_TRUE(static_cast<bool>(held)) << held.error().message;
    test::expect_valid(held->mesh, "ball with a needle, its axis held");
    EXPECT_GT(held->report.wall_hexes, 0u);
    EXPECT_EQ(held->report.quality.inverted, 0u);
    EXPECT_EQ(held->report.boundary_genus, 0);
    EXPECT_LT(held->report.fidelity.surface_to_mesh, 0.5 * lost->report.fidelity.surface_to_mesh);
}

// The needle's cases of the refinement, with the wall fill off: it would hold the needle on the
// uniform grid (above).
TEST(SurfaceToHex, RefiningWhereTheGridMissesTheSurfaceBringsTheMeshToANeedle) {
    const TriangleSurface surface = surface_of(ball_with_a_needle());
    SurfaceToHexOptions options;
    options.size = 0.2;
    options.threads = 1;
    options.retry_missed = 0.0;
    options.fill_walls = 0.0;
    auto uniform = surface_to_hex(surface, options);
    ASSERT_TRUE(static_cast<bool>(uniform)) << uniform.error().message;
    EXPECT_EQ(uniform->report.refined_cells, 0u);
    EXPECT_EQ(uniform->report.missed_triangles, 0u);  // not sought
    ASSERT_GT(uniform->report.fidelity.surface_to_mesh, 0.5) << "the case needs a needle the uniform grid loses";
    options.refine_missed = 1.5;
    auto refined = surface_to_hex(surface, options);
    ASSERT_TRUE(static_cast<bool>(refined)) << refined.error().message;
    test::expect_valid(refined->mesh, "ball with a needle, refined where missed");
    EXPECT_GT(refined->report.refined_cells, 0u);
    std::size_t inverted = 0;
    for (Cell c : refined->mesh.cells()) inverted += hex_scaled_jacobian(refined->mesh.cell_points(c)) <= 0.0;
    EXPECT_EQ(inverted, 0u);
    EXPECT_LT(refined->report.fidelity.surface_to_mesh, 0.5 * uniform->report.fidelity.surface_to_mesh);
    EXPECT_EQ(refined->report.size, uniform->report.size);  // a given size is kept
}

TEST(SurfaceToHex, WhereTheUniformGridMissesPartsTheRefinedGridsMeshIsKeptWhenBetter) {
    const TriangleSurface surface = surface_of(ball_with_a_needle());
    SurfaceToHexOptions options;
    options.size = 0.2;
    options.threads = 1;
    options.retry_missed = 0.0;
    options.fill_walls = 0.0;
    auto uniform = surface_to_hex(surface, options);
    ASSERT_TRUE(static_cast<bool>(uniform)) << uniform.error().message;
    options.retry_missed = 1.5;  // the default's reach and more: the needle's far part is missed by more
    auto retried = surface_to_hex(surface, options);
    ASSERT_TRUE(static_cast<bool>(retried)) << retried.error().message;
    const SurfaceToHexReport& r = retried->report;
    EXPECT_GT(r.missed_triangles, 0u);
    EXPECT_GT(r.short_points, 0u) << "the uniform mesh ends at the ball, short of the needle by more than 1.5 cells";
    EXPECT_GT(r.refined_cells, 0u) << "the refined run is the one kept";
    test::expect_valid(retried->mesh, "ball with a needle, retried on a refined grid");
    EXPECT_EQ(r.quality.inverted, 0u);
    EXPECT_LT(r.fidelity.surface_to_mesh, 0.5 * uniform->report.fidelity.surface_to_mesh);
    ASSERT_FALSE(r.notes.empty());
    EXPECT_NE(r.notes.back().find("the refined grid's mesh is kept"), std::string::npos) << r.notes.back();
    // The uniform run's time is a stage of its own, and counted in the total.
    ASSERT_FALSE(r.stages.empty());
    EXPECT_EQ(r.stages.back().name, "refined retry");
    double sum = 0.0;
    for (const StageReport& s : r.stages) sum += s.seconds;
    EXPECT_LE(sum, r.total_seconds + 1e-9);
    EXPECT_GT(r.stages.back().seconds, 0.0);

    // A ball alone: nothing is missed, one run.
    const TriangleSurface ball = surface_of(cases::icosphere(4, 1.0));
    auto plain = surface_to_hex(ball, options);
    ASSERT_TRUE(static_cast<bool>(plain)) << plain.error().message;
    EXPECT_EQ(plain->report.missed_triangles, 0u);
    EXPECT_EQ(plain->report.short_points, 0u);
    EXPECT_EQ(plain->report.refined_cells, 0u);
    for (const StageReport& s : plain->report.stages) EXPECT_NE(s.name, "refined retry");
}

// The points the retry counts as short of the uniform grid's optimised mesh agree with how far
// the mesh is from the surface: with the wall fill, the uniform grid's mesh holds the needle
// about half a cell short of its tip. A reach below that finds points (and the retry's note
// names them); one above it finds none.
TEST(SurfaceToHex, TheRetryCountsThePointsOfTheSurfaceTheOptimisedMeshFallsShortOf) {
    const TriangleSurface surface = surface_of(ball_with_a_needle());
    SurfaceToHexOptions options;
    options.size = 0.2;
    options.threads = 1;
    options.retry_missed = 0.0;
    auto uniform = surface_to_hex(surface, options);
    ASSERT_TRUE(static_cast<bool>(uniform)) << uniform.error().message;
    const double short_cells = uniform->report.fidelity.surface_to_mesh / uniform->report.size;
    ASSERT_GT(short_cells, 0.3) << "the case needs a mesh that ends short of the needle's tip";
    EXPECT_EQ(uniform->report.short_points, 0u);  // not sought
    options.retry_missed = 0.8 * short_cells;
    auto below = surface_to_hex(surface, options);
    ASSERT_TRUE(static_cast<bool>(below)) << below.error().message;
    EXPECT_GT(below->report.short_points, 0u);
    bool named = false;
    for (const std::string& note : below->report.notes) named = named || note.find("points of the surface lay more than") != std::string::npos;
    EXPECT_TRUE(named);
    // Vertices and triangle centres are no farther than the distance measured on the surface.
    options.retry_missed = 1.25 * short_cells;
    auto above = surface_to_hex(surface, options);
    ASSERT_TRUE(static_cast<bool>(above)) << above.error().message;
    EXPECT_EQ(above->report.short_points, 0u);
}

// A report with only what the keep rules read: inverted hexes, minimum scaled Jacobian, Hausdorff
// distance (on a unit diagonal).
SurfaceToHexReport report(std::size_t inverted, double min_sj, double hausdorff) {
    SurfaceToHexReport r;
    r.quality.inverted = inverted;
    r.quality.min_scaled_jacobian = min_sj;
    r.fidelity.hausdorff = hausdorff;
    r.fidelity.diagonal = 1.0;
    return r;
}

TEST(SurfaceToHex, TheRefinedRetryIsKeptForFewerInvertedOrCloserWithoutLosingQuality) {
    const double floor = 0.3;
    // Fewer inverted wins whatever the rest (rotor_small at 30k: 0 uniform, 163 refined).
    EXPECT_TRUE(missed_retry_is_better(report(3, -0.5, 0.01), report(0, 0.1, 0.05), floor));
    EXPECT_FALSE(missed_retry_is_better(report(0, 0.1, 0.05), report(163, -0.98, 0.02), floor));
    // As many: closer, with the minimum at the uniform's or the floor (camel: 0.403 -> 0.420, 3.12 -> 1.42 %).
    EXPECT_TRUE(missed_retry_is_better(report(0, 0.403, 0.0312), report(0, 0.420, 0.0142), floor));
    EXPECT_TRUE(missed_retry_is_better(report(0, 0.432, 0.0431), report(0, 0.363, 0.0079), floor));  // blob-closed at 120k
    EXPECT_FALSE(missed_retry_is_better(report(0, 0.6, 0.03), report(0, 0.29, 0.02), floor));  // below the floor and the uniform's
    EXPECT_TRUE(missed_retry_is_better(report(0, 0.1, 0.0417), report(0, 0.299, 0.0343), floor));  // boeing: below the floor, above the uniform's
    EXPECT_FALSE(missed_retry_is_better(report(0, 0.25, 0.03), report(0, 0.2, 0.02), floor));
    // Farther from the surface: the uniform's (dino: 1.37 -> 1.75 %).
    EXPECT_FALSE(missed_retry_is_better(report(0, 0.321, 0.0137), report(0, 0.35, 0.0175), floor));
    EXPECT_FALSE(missed_retry_is_better(report(0, 0.5, 0.02), report(0, 0.5, 0.02), floor));  // a tie keeps the first
    // Nearly as close (at most 5 % farther) and lifted to the floor from below it (cow at 120k:
    // 0.239 / 1.42 % -> 0.363 / 1.43 %); not when farther than that, nor when the uniform's
    // minimum was acceptable already, nor when the lift stops short of the floor.
    EXPECT_TRUE(missed_retry_is_better(report(0, 0.239, 0.0142), report(0, 0.363, 0.0143), floor));
    EXPECT_FALSE(missed_retry_is_better(report(0, 0.239, 0.0142), report(0, 0.363, 0.0150), floor));
    EXPECT_FALSE(missed_retry_is_better(report(0, 0.343, 0.0167), report(0, 0.392, 0.0170), floor));  // spool at 30k
    EXPECT_FALSE(missed_retry_is_better(report(0, 0.2, 0.0142), report(0, 0.29, 0.0143), floor));
}

TEST(SurfaceToHex, TheMeshWithWallsKeptAgainstTheTopologyIsKeptOnlyForFewerInvertedOrAFifthCloser) {
    const double floor = 0.3;
    // Fewer inverted wins whatever the rest; more loses.
    EXPECT_TRUE(walls_mesh_is_better(report(0, 0.05, 0.05), report(2, -0.1, 0.01), floor));
    EXPECT_FALSE(walls_mesh_is_better(report(1, 0.4, 0.001), report(0, 0.3, 0.05), floor));
    // As many: a fifth or more closer, the minimum no lower than the other's or the floor
    // (boeing at 30k, uniform grid: 0.234 / 2.81 % with them, 0.101 / 4.61 % without).
    EXPECT_TRUE(walls_mesh_is_better(report(0, 0.234, 0.0281), report(0, 0.101, 0.0461), floor));
    EXPECT_TRUE(walls_mesh_is_better(report(0, 0.31, 0.0080), report(0, 0.5, 0.0100), floor));  // exactly a fifth
    // Closer, but by less than a fifth (elk at 30k: 1.32 against 1.54 %), or not at all.
    EXPECT_FALSE(walls_mesh_is_better(report(0, 0.5, 0.0132), report(0, 0.375, 0.0154), floor));
    EXPECT_FALSE(walls_mesh_is_better(report(0, 0.5, 0.02), report(0, 0.5, 0.02), floor));  // a tie keeps them out
    // A fifth closer, but the minimum below both the other's and the floor (elk's 0.236 against 0.375).
    EXPECT_FALSE(walls_mesh_is_better(report(0, 0.236, 0.0100), report(0, 0.375, 0.0154), floor));
    EXPECT_TRUE(walls_mesh_is_better(report(0, 0.236, 0.0100), report(0, 0.2, 0.0154), floor));  // above the other's
}

}  // namespace
}  // namespace hexsheet
