// Closed triangle surfaces for the tests and benchmarks, one definition each (header-only):
//
//   TriangleArrays                points + triangles, ready for TriangleSurface::from_triangles,
//                                 WindingNumber or diagnose_surface.
//   icosphere(s, r)               a subdivided icosahedron on the sphere of radius r about the origin.
//   torus(R, r, nu, nv)           a torus around the z axis, tube radius r around the circle of radius R.
//
// Orientation, for both: outward, i.e. every triangle (a, b, c) is counter-clockwise seen from
// outside and its normal (b−a)×(c−a) points out of the solid. Every edge is in exactly two
// triangles. Cost: linear in the output.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <map>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "hexsheet/hex/vec3.h"

namespace hexsheet::cases {

/// A closed triangle surface as arrays, ready for TriangleSurface::from_triangles.
struct TriangleArrays {
    std::vector<Vec3> points;
    std::vector<std::array<std::int32_t, 3>> triangles;  ///< indices into points, counter-clockwise seen from outside
};

/// A subdivided icosahedron on the sphere of radius `radius` about the origin: 20·4^s triangles,
/// 10·4^s + 2 points, every edge in exactly two triangles, outward (counter-clockwise seen from
/// outside, normals (b−a)×(c−a) pointing out). The 12 icosahedron vertices come first (in the
/// order (∓1, φ, 0), (∓1, −φ, 0), (0, ∓1, φ), (0, ∓1, −φ), (φ, 0, ∓1), (−φ, 0, ∓1), normalised),
/// then each subdivision's midpoints in order of first use. Each subdivision splits every
/// triangle into four at its edge midpoints, projected onto the sphere; the points are scaled by
/// `radius` at the end. @param[in] subdivisions  0..10; @param[in] radius  > 0, finite.
inline TriangleArrays icosphere(int subdivisions, double radius) {
    if (subdivisions < 0 || subdivisions > 10)
        throw std::invalid_argument("icosphere: subdivisions must be in 0..10, got " + std::to_string(subdivisions));
    if (!(radius > 0.0) || !std::isfinite(radius))
        throw std::invalid_argument("icosphere: radius must be finite and > 0, got " + std::to_string(radius));
    const double t = (1.0 + std::sqrt(5.0)) / 2.0;
    TriangleArrays out;
    out.points = {{-1, t, 0},  {1, t, 0},  {-1, -t, 0}, {1, -t, 0}, {0, -1, t},  {0, 1, t},
                  {0, -1, -t}, {0, 1, -t}, {t, 0, -1},  {t, 0, 1},  {-t, 0, -1}, {-t, 0, 1}};
    out.triangles = {{0, 11, 5}, {0, 5, 1}, {0, 1, 7}, {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                     {3, 9, 4},  {3, 4, 2}, {3, 2, 6}, {3, 6, 8},  {3, 8, 9},   {4, 9, 5}, {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
    for (Vec3& p : out.points) p = p / length(p);
    for (int s = 0; s < subdivisions; ++s) {
        std::map<std::pair<std::int32_t, std::int32_t>, std::int32_t> midpoint_of;
        auto midpoint = [&](std::int32_t a, std::int32_t b) {
            auto key = a < b ? std::pair{a, b} : std::pair{b, a};
            auto it = midpoint_of.find(key);
            if (it != midpoint_of.end()) return it->second;
            Vec3 m = out.points[static_cast<std::size_t>(a)] + out.points[static_cast<std::size_t>(b)];
            out.points.push_back(m / length(m));
            auto index = static_cast<std::int32_t>(out.points.size() - 1);
            midpoint_of.emplace(key, index);
            return index;
        };
        std::vector<std::array<std::int32_t, 3>> finer;
        finer.reserve(out.triangles.size() * 4);
        for (const auto& [a, b, c] : out.triangles) {
            std::int32_t ab = midpoint(a, b), bc = midpoint(b, c), ca = midpoint(c, a);
            finer.push_back({a, ab, ca});
            finer.push_back({b, bc, ab});
            finer.push_back({c, ca, bc});
            finer.push_back({ab, bc, ca});
        }
        out.triangles = std::move(finer);
    }
    for (Vec3& p : out.points) p *= radius;
    return out;
}

/// A torus around the z axis: the tube of radius `small_r` around the circle of radius `big_r`
/// in the z = 0 plane, sampled at u = 2π i / nu (around z), v = 2π j / nv (around the tube) as
/// the point ((R + r cos v) cos u, (R + r cos v) sin u, r sin v), point index i·nv + j. Each of
/// the nu × nv quads is split in two along its (i, j)–(i+1, j+1) diagonal: 2·nu·nv triangles,
/// nu·nv points, outward (counter-clockwise seen from outside: ∂/∂u × ∂/∂v points out).
/// @param[in] big_r, small_r  0 < small_r < big_r; @param[in] nu, nv  >= 3.
inline TriangleArrays torus(double big_r, double small_r, int nu, int nv) {
    if (nu < 3 || nv < 3)
        throw std::invalid_argument("torus: nu and nv must be at least 3, got " + std::to_string(nu) + " and " + std::to_string(nv));
    if (!(small_r > 0.0) || !(big_r > small_r) || !std::isfinite(big_r))
        throw std::invalid_argument("torus: need 0 < small_r < big_r, finite, got " + std::to_string(small_r) + " and " +
                                    std::to_string(big_r));
    TriangleArrays out;
    out.points.reserve(static_cast<std::size_t>(nu) * static_cast<std::size_t>(nv));
    for (int i = 0; i < nu; ++i)
        for (int j = 0; j < nv; ++j) {
            const double u = 2 * std::numbers::pi * i / nu, v = 2 * std::numbers::pi * j / nv;
            out.points.push_back(
                {(big_r + small_r * std::cos(v)) * std::cos(u), (big_r + small_r * std::cos(v)) * std::sin(u), small_r * std::sin(v)});
        }
    auto id = [&](int i, int j) { return static_cast<std::int32_t>((i % nu) * nv + (j % nv)); };
    out.triangles.reserve(2 * out.points.size());
    for (int i = 0; i < nu; ++i)
        for (int j = 0; j < nv; ++j) {
            out.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
            out.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
        }
    return out;
}

}  // namespace hexsheet::cases
