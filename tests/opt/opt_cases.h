// The optimiser's benchmark cases, seeded and reproducible, shared by tests/opt and bench/.
//
// Three families of hex meshes with inverted hexes to untangle, and (from tests/surface_cases.h,
// included here) a triangle sphere for the sliding-boundary runs:
//
//   perturbed_grid(n, a, seed)    n^3 hexes of [0,1]^3, interior vertices jittered by +-a h.
//   ball_mapped_grid(n, a, seed)  n^3 hexes of [-1,1]^3 mapped onto the unit ball (elliptical map), then
//                                 interior vertices jittered by +-a h.
//   pillowed_ball(n, a, seed)     the hexes of an n^3 grid of [-1,1]^3 inside a ball, one pillow
//                                 layer whose outer nodes lie on the sphere of radius 0.9, then
//                                 interior vertices jittered by +-a h.
//   icosphere(s, r)               a subdivided icosahedron on the sphere of radius r
//                                 (surface_cases.h, with TriangleArrays and torus).
//
// In every hex case the boundary vertices are exactly the ones the optimiser should keep fixed
// (or slide on the surface); `mesh.is_boundary(v)` finds them. `inverted_hex_count` is the
// measure the issue reports: hexes with hex_jacobian <= 0.
//
// Jitter: each coordinate of each interior vertex (in vertex index order, x then y then z) gets
// an independent std::uniform_real_distribution<double>(-a h, a h) draw from std::mt19937(seed).
// The same seed gives the same mesh with the same standard library; std::uniform_real_distribution
// is not bit-specified across libraries (libstdc++ and libc++ may differ). Amplitude 0 draws
// nothing and gives the unperturbed mesh.
//
// All functions throw std::invalid_argument on a bad argument (n < 1, amplitude < 0 or not
// finite, ...). Every returned mesh is compact (no deleted slots). Cost: linear in the mesh.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "hexsheet/hex/grid.h"
#include "hexsheet/hex/mesh.h"
#include "hexsheet/hex/quality_hex.h"
#include "hexsheet/hex/vec3.h"
#include "hexsheet/sheet/pillow.h"
#include "surface_cases.h"

namespace hexsheet::cases {

namespace detail {

inline void require_case_arguments(const char* name, int n, double amplitude) {
    if (n < 1) throw std::invalid_argument(std::string(name) + ": n must be at least 1, got " + std::to_string(n));
    if (!(amplitude >= 0.0) || !std::isfinite(amplitude))
        throw std::invalid_argument(std::string(name) + ": amplitude must be finite and >= 0, got " + std::to_string(amplitude));
}

/// Moves every non-boundary vertex by an independent uniform draw in [-delta, delta] per
/// coordinate, in vertex index order; delta == 0 leaves the mesh alone.
inline void jitter_interior(HexMesh& mesh, double delta, std::uint32_t seed) {
    if (delta == 0.0) return;
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> jitter(-delta, delta);
    for (Vertex v : mesh.vertices()) {
        if (mesh.is_boundary(v)) continue;
        const Vec3& p = mesh.position(v);
        // Braced initialisers are evaluated left to right: x, y, z.
        mesh.set_position(v, Vec3{p.x + jitter(rng), p.y + jitter(rng), p.z + jitter(rng)});
    }
}

/// p scaled radially to length r (the origin stays put).
inline Vec3 radial_to(const Vec3& p, double r) {
    double l = length(p);
    return l == 0.0 ? p : p * (r / l);
}

}  // namespace detail

/// The seed the tests and benchmarks use unless they say otherwise.
inline constexpr std::uint32_t default_seed = 1;

/// Number of hexes with hex_jacobian(cell_points) <= 0 (the "inverted" count).
/// Cost: linear in the cell count.
inline std::size_t inverted_hex_count(const HexMesh& mesh) {
    std::size_t count = 0;
    for (Cell c : mesh.cells())
        if (hex_jacobian(mesh.cell_points(c)) <= 0.0) ++count;
    return count;
}

/// An n × n × n grid of [0,1]^3 (make_grid numbering) with every interior vertex moved by
/// +-amplitude·h per coordinate, h = 1/n; the boundary vertices stay on the cube's grid points.
/// The case: n = 40, amplitude = 0.35.
/// @param[in] n          cells per side, >= 1
/// @param[in] amplitude  jitter as a fraction of the spacing, >= 0 (0.5 and above can tangle
///                       neighbours by more than one cell)
/// @param[in] seed       std::mt19937 seed
inline HexMesh perturbed_grid(int n, double amplitude, std::uint32_t seed = default_seed) {
    detail::require_case_arguments("perturbed_grid", n, amplitude);
    HexMesh mesh = make_grid(n, n, n, {0, 0, 0}, {1, 1, 1});
    detail::jitter_interior(mesh, amplitude / n, seed);
    return mesh;
}

/// An n × n × n grid of [-1,1]^3 mapped to the unit ball by p ↦ p · max(|x|,|y|,|z|) / |p|
/// (each point moved radially, so the cube's surface lands on the unit sphere and each cube shell
/// on a concentric sphere), then interior vertices moved by +-amplitude·h per coordinate,
/// h = 2/n. The boundary vertices lie on the unit sphere. The case: n = 30,
/// amplitude = 0.2.
/// @param[in] n          cells per side, >= 1
/// @param[in] amplitude  jitter as a fraction of the cube spacing, >= 0
/// @param[in] seed       std::mt19937 seed
inline HexMesh ball_mapped_grid(int n, double amplitude, std::uint32_t seed = default_seed) {
    detail::require_case_arguments("ball_mapped_grid", n, amplitude);
    HexMesh mesh = make_grid(n, n, n, {-1, -1, -1}, {1, 1, 1});
    // The elliptical cube-to-ball map x' = x sqrt(1 - y^2/2 - z^2/2 + y^2 z^2/3) (and cyclic): the
    // cube's faces land on the unit sphere. With it, the best minimum scaled Jacobian any
    // fixed-boundary method can reach at n = 30 is 0.026 (704 corners have all four vertices on
    // the boundary), the figure the issue reports for Mesquite; a radial map would cap it at 0.015.
    for (Vertex v : mesh.vertices()) {
        const Vec3& p = mesh.position(v);
        const double x2 = p.x * p.x, y2 = p.y * p.y, z2 = p.z * p.z;
        mesh.set_position(v, {p.x * std::sqrt(std::fmax(0.0, 1 - y2 / 2 - z2 / 2 + y2 * z2 / 3)),
                              p.y * std::sqrt(std::fmax(0.0, 1 - z2 / 2 - x2 / 2 + z2 * x2 / 3)),
                              p.z * std::sqrt(std::fmax(0.0, 1 - x2 / 2 - y2 / 2 + x2 * y2 / 3))});
    }
    detail::jitter_interior(mesh, amplitude * 2.0 / n, seed);
    return mesh;
}

/// Radius of the sphere the pillowed ball's outer nodes lie on.
inline constexpr double pillowed_ball_radius = 0.9;

/// A ball of radius 0.9 meshed the way overlay-grid methods do it: keep the hexes of an
/// n × n × n grid of [-1,1]^3 (h = 2/n) whose centres lie strictly inside radius 0.9 − 0.6h, add
/// one pillow layer around all of them (libsheet's pillow, one new hex per boundary quad), put
/// the layer's outer nodes (the mesh's boundary vertices) on the sphere of radius 0.9 by radial
/// projection, move its inner nodes (the old staircase boundary, now interior) 0.35h towards
/// the centre, and finally move every interior vertex by +-amplitude·h per coordinate. The
/// sphere nodes are not jittered. n = 16 gives 2,048 hexes, n = 30 gives 12,152. The issue's
/// cases: n = 16 with amplitude 0 and 0.3, n = 30 with amplitude 0.35.
/// @param[in] n          cells per side of the background grid, >= 3 (smaller grids keep no hex)
/// @param[in] amplitude  jitter as a fraction of the grid spacing, >= 0
/// @param[in] seed       std::mt19937 seed
inline HexMesh pillowed_ball(int n, double amplitude, std::uint32_t seed = default_seed) {
    detail::require_case_arguments("pillowed_ball", n, amplitude);
    const double h = 2.0 / n;
    const double keep_radius = pillowed_ball_radius - 0.6 * h;
    HexMesh mesh = make_grid(n, n, n, {-1, -1, -1}, {1, 1, 1});
    std::vector<Cell> outside;
    for (Cell c : mesh.cells()) {
        Vec3 centre;
        for (const Vec3& p : mesh.cell_points(c)) centre += p / 8.0;
        if (!(squared_length(centre) < keep_radius * keep_radius)) outside.push_back(c);
    }
    if (outside.size() == mesh.cell_count())
        throw std::invalid_argument("pillowed_ball: no hex centre lies inside the ball for n = " + std::to_string(n));
    mesh.delete_cells(outside);
    mesh.collect_garbage();

    std::vector<Cell> all(mesh.cells().begin(), mesh.cells().end());
    // fraction 0 leaves each copy on its original; the copies are placed below instead, by the
    // radial rule, rather than by pillow's move towards the neighbouring hex centres.
    PillowReport report = pillow(mesh, all, PillowOptions{0.0}).value();
    for (Vertex v : mesh.vertices())
        if (mesh.is_boundary(v)) mesh.set_position(v, detail::radial_to(mesh.position(v), pillowed_ball_radius));
    for (Vertex v : report.new_vertices) {
        const Vec3& p = mesh.position(v);
        mesh.set_position(v, detail::radial_to(p, length(p) - 0.35 * h));
    }
    mesh.collect_garbage();  // drops the set's old hexes, which pillow deleted
    detail::jitter_interior(mesh, amplitude * h, seed);
    return mesh;
}

}  // namespace hexsheet::cases
