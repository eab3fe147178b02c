// Shared by the libsheet tests of thin parts and gaps: a test surface as a TriangleSurface, and a
// grid of cubes around it.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>

#include "hexsheet/opt/triangle_surface.h"
#include "hexsheet/sheet/background_grid.h"
#include "surface_cases.h"

namespace hexsheet::test {

inline TriangleSurface surface_of(const cases::TriangleArrays& t) {
    auto s = TriangleSurface::from_triangles(t.points, t.triangles);
    EXPECT_TRUE(static_cast<bool>(s));
    return std::move(*s);
}

/// A grid of cubes of `size` around the points' bounding box (make_background_grid's margin).
inline BackgroundGrid grid_around(const cases::TriangleArrays& t, double size) {
    Vec3 lo = t.points[0], hi = t.points[0];
    for (const Vec3& p : t.points) {
        lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
        hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
    }
    BackgroundGridOptions options;
    options.size = size;
    auto g = make_background_grid(lo, hi, 1.0, 1.0, options);
    EXPECT_TRUE(static_cast<bool>(g));
    return std::move(*g);
}

}  // namespace hexsheet::test
