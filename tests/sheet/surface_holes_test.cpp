// Holes of open surfaces: found as curves of boundary edges after welding, with their extents,
// and closest points on their rims told apart from the rest of the surface.
#include <gtest/gtest.h>

#include <cmath>

#include "hexsheet/sheet/surface_holes.h"
#include "opt/opt_cases.h"

namespace hexsheet {
namespace {

using Triangles = std::vector<std::array<std::int32_t, 3>>;

// The unit cube [0,1]^3, two triangles a face, outward; the top (z = 1) face is the last two.
struct Cube {
    std::vector<Vec3> points{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
    Triangles triangles{{0, 2, 1}, {0, 3, 2}, {0, 1, 5}, {0, 5, 4}, {1, 2, 6}, {1, 6, 5},
                        {2, 3, 7}, {2, 7, 6}, {3, 0, 4}, {3, 4, 7}, {4, 5, 6}, {4, 6, 7}};
};

TEST(SurfaceHoles, AClosedSurfaceHasNone) {
    const Cube cube;
    const SurfaceHoles holes = find_surface_holes(cube.points, cube.triangles);
    EXPECT_TRUE(holes.holes.empty());
    const cases::TriangleArrays sphere = cases::icosphere(2, 1.0);
    EXPECT_TRUE(find_surface_holes(sphere.points, sphere.triangles).holes.empty());
}

TEST(SurfaceHoles, AnUnweldedClosedSurfaceHasNone) {
    // Each triangle with its own three copies of its corners, as an STL file has them.
    const Cube cube;
    std::vector<Vec3> points;
    Triangles triangles;
    for (const auto& t : cube.triangles) {
        const auto base = static_cast<std::int32_t>(points.size());
        for (std::int32_t v : t) points.push_back(cube.points[static_cast<std::size_t>(v)]);
        triangles.push_back({base, base + 1, base + 2});
    }
    EXPECT_TRUE(find_surface_holes(points, triangles).holes.empty());
}

TEST(SurfaceHoles, AnOpenFaceIsOneHoleItsRimAndWidth) {
    Cube cube;
    cube.triangles.resize(10);  // the top face removed
    const SurfaceHoles holes = find_surface_holes(cube.points, cube.triangles);
    ASSERT_EQ(holes.holes.size(), 1u);
    EXPECT_EQ(holes.holes[0].edges, 4u);
    EXPECT_DOUBLE_EQ(holes.holes[0].length, 4.0);
    EXPECT_NEAR(holes.holes[0].width(), std::sqrt(2.0), 1e-12);  // the rim's box is the top square

    const auto surface = TriangleSurface::from_triangles(cube.points, cube.triangles);
    ASSERT_TRUE(static_cast<bool>(surface));
    // Above the missing face the closest point is on its rim; below the bottom, on the bottom.
    EXPECT_EQ(holes.hole_at(surface->closest({0.5, 0.4, 1.5}), cube.points, cube.triangles), 0);
    EXPECT_EQ(holes.hole_at(surface->closest({1.3, 1.3, 1.5}), cube.points, cube.triangles), 0);  // a rim corner
    EXPECT_EQ(holes.hole_at(surface->closest({0.5, 0.4, -0.5}), cube.points, cube.triangles), -1);
    EXPECT_EQ(holes.hole_at(surface->closest({0.5, -0.5, 0.5}), cube.points, cube.triangles), -1);  // beside a side face
    EXPECT_EQ(holes.hole_at(surface->closest({0.5, 0.5, 0.5}), cube.points, cube.triangles), -1);   // inside, nearest a side
}

TEST(SurfaceHoles, TwoHolesAreTwo) {
    Cube cube;
    cube.triangles.erase(cube.triangles.begin(), cube.triangles.begin() + 2);  // the bottom
    cube.triangles.resize(8);                                                    // and the top
    const SurfaceHoles holes = find_surface_holes(cube.points, cube.triangles);
    ASSERT_EQ(holes.holes.size(), 2u);
    EXPECT_EQ(holes.holes[0].edges + holes.holes[1].edges, 8u);
    EXPECT_DOUBLE_EQ(holes.holes[0].box_min.z, holes.holes[0].box_max.z);  // each in its plane
}

}  // namespace
}  // namespace hexsheet
