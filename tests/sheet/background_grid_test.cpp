// Tests of the background grid's band (libsheet/src/background_grid.cpp): which cells of the box a
// solid mesh needs, judged against exact winding numbers and closest points at every cell centre.
#include "hexsheet/sheet/background_grid.h"

#include <gtest/gtest.h>

#include <cmath>

#include "surface_cases.h"

namespace hexsheet {
namespace {

using cases::TriangleArrays;

struct Prepared {
    TriangleSurface surface;
    WindingNumber winding;
    Vec3 lo, hi;
};

Prepared prepare(const TriangleArrays& t) {
    auto s = TriangleSurface::from_triangles(t.points, t.triangles);
    EXPECT_TRUE(static_cast<bool>(s));
    Vec3 lo = t.points[0], hi = t.points[0];
    for (const Vec3& p : t.points) {
        lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
        hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
    }
    return {std::move(*s), WindingNumber(t.points, t.triangles), lo, hi};
}

// Two unit spheres 6 apart along a diagonal: most of their box is far from both.
TriangleArrays two_spheres() {
    TriangleArrays a = cases::icosphere(3, 1.0), b = cases::icosphere(3, 1.0);
    const std::int32_t offset = static_cast<std::int32_t>(a.points.size());
    for (Vec3 p : b.points) a.points.push_back(p + Vec3{3.5, 3.5, 3.5});
    for (auto t : b.triangles) a.triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
    return a;
}

// Checks the band of every cell of the grid: kept when inside (exact winding number of the
// centre above 1/2) or when the centre is within the band of the surface; left out only when
// outside and farther than the band, a block's diagonal and a cell's half-diagonal.
void expect_band(const Prepared& p, double size, double width, const char* what) {
    BackgroundGridOptions options;
    options.size = size;
    const GridBand band{p.surface, p.winding, width};
    auto grid = make_background_grid(p.lo, p.hi, 1.0, 1.0, options, &band);
    ASSERT_TRUE(static_cast<bool>(grid)) << grid.error().message;
    const std::vector<std::uint8_t> keep = band_cells(*grid, band);
    ASSERT_EQ(keep.size(), static_cast<std::size_t>(grid->nx) * grid->ny * grid->nz);
    const double h = grid->size;
    const double far = width * h + 4.0 * std::sqrt(3.0) * h + 0.5 * std::sqrt(3.0) * h;
    std::size_t kept = 0, inside_left_out = 0, near_left_out = 0, far_kept = 0;
    for (int k = 0; k < grid->nz; ++k)
        for (int j = 0; j < grid->ny; ++j)
            for (int i = 0; i < grid->nx; ++i) {
                const std::size_t c = static_cast<std::size_t>(i + grid->nx * (j + grid->ny * k));
                const Vec3 centre = grid->lo + Vec3{(i + 0.5) * h, (j + 0.5) * h, (k + 0.5) * h};
                const double distance = length(p.surface.closest(centre).point - centre);
                const bool inside = p.winding.exact(centre) > 0.5;
                kept += keep[c];
                if (!keep[c] && inside) ++inside_left_out;
                if (!keep[c] && distance <= width * h) ++near_left_out;
                if (keep[c] && !inside && distance > far && p.winding.exact(centre) < 0.01) ++far_kept;
            }
    EXPECT_EQ(inside_left_out, 0u) << what;
    EXPECT_EQ(near_left_out, 0u) << what;
    EXPECT_EQ(far_kept, 0u) << what;
    // The mesh holds exactly the kept cells, each where its grid cell is.
    EXPECT_EQ(grid->mesh.cell_count(), kept) << what;
    EXPECT_LT(kept, keep.size()) << what << ": nothing was left out";
}

TEST(BackgroundGridBand, KeepsTheInsideAndTheBandOfTwoSpheresAndLeavesTheRest) {
    const Prepared p = prepare(two_spheres());
    expect_band(p, 0.2, 3.0, "two spheres, band 3");
    expect_band(p, 0.2, 0.0, "two spheres, band 0");
    // Most of the diagonal box is far from both spheres.
    BackgroundGridOptions options;
    options.size = 0.2;
    const GridBand band{p.surface, p.winding, 3.0};
    auto whole = make_background_grid(p.lo, p.hi, 1.0, 1.0, options);
    auto part = make_background_grid(p.lo, p.hi, 1.0, 1.0, options, &band);
    ASSERT_TRUE(whole && part);
    EXPECT_LT(part->mesh.cell_count(), whole->mesh.cell_count() / 2);
    EXPECT_EQ(part->nx, whole->nx);
    EXPECT_EQ(part->lo, whole->lo);
}

TEST(BackgroundGridBand, KeepsWhereTheWindingNumberOfAnOpenSurfaceRises) {
    // A sphere with a wide cap cut off: the winding number passes 1/2 across the hole, away from
    // every triangle.
    TriangleArrays t = cases::icosphere(3, 1.0);
    std::vector<std::array<std::int32_t, 3>> kept;
    for (const auto& tri : t.triangles) {
        const double z = (t.points[static_cast<std::size_t>(tri[0])].z + t.points[static_cast<std::size_t>(tri[1])].z +
                          t.points[static_cast<std::size_t>(tri[2])].z) / 3.0;
        if (z < 0.5) kept.push_back(tri);
    }
    t.triangles = std::move(kept);
    // And a second, closed sphere far off, so the box has a far part.
    TriangleArrays b = cases::icosphere(2, 0.5);
    const std::int32_t offset = static_cast<std::int32_t>(t.points.size());
    for (Vec3 q : b.points) t.points.push_back(q + Vec3{5.0, 5.0, -4.0});
    for (auto tri : b.triangles) t.triangles.push_back({tri[0] + offset, tri[1] + offset, tri[2] + offset});
    expect_band(prepare(t), 0.15, 1.0, "open sphere, band 1");
}

TEST(BackgroundGridBand, RefusesANegativeBand) {
    const Prepared p = prepare(cases::icosphere(2, 1.0));
    BackgroundGridOptions options;
    options.size = 0.2;
    const GridBand band{p.surface, p.winding, -1.0};
    auto grid = make_background_grid(p.lo, p.hi, 1.0, 1.0, options, &band);
    ASSERT_FALSE(static_cast<bool>(grid));
    EXPECT_NE(grid.error().message.find("band"), std::string::npos);
}

TEST(BackgroundGrid, RefusesToSizeForAHexCountASurfaceFarThinnerThanItsBox) {
    // A sliver 4e10 long and 1 wide (a fuzzed tetrahedron): sized for 100 hexes, its cells need
    // millions of grid cells; the grid is refused with the reason, and --size is still taken.
    BackgroundGridOptions options;
    options.target_hexes = 100;
    auto sized = make_background_grid({0, 0, 0}, {1, 4.3e10, 1}, 7e9, 4.3e10, options);
    ASSERT_FALSE(static_cast<bool>(sized));
    EXPECT_NE(sized.error().message.find("far thinner than its bounding box is long; give --size"), std::string::npos) << sized.error().message;
    // A box that is merely long keeps a few grid cells per hex.
    auto rod = make_background_grid({0, 0, 0}, {1, 1000, 1}, 1000, 4002, options);
    ASSERT_TRUE(static_cast<bool>(rod)) << rod.error().message;
    options.size = 1e9;
    auto given = make_background_grid({0, 0, 0}, {1, 4.3e10, 1}, 7e9, 4.3e10, options);
    EXPECT_TRUE(static_cast<bool>(given)) << given.error().message;
}

}  // namespace
}  // namespace hexsheet
