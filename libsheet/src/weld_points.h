// Welding a triangle surface's vertices by position: unwelded files (STL above all) repeat a
// vertex once per triangle, and read by index such a surface is a heap of loose triangles. And
// the sides of the welded surface's edges, sorted by edge. Shared by the diagnosis, the
// reorientation and the search for holes, so all see the surface the file meant.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "hexsheet/hex/vec3.h"

namespace hexsheet::detail {

/// For each point, the first point at exactly its position (itself when it is the first);
/// `coincident` is set to the number of points that are not their own representative.
std::vector<std::int32_t> weld_map(std::span<const Vec3> points, std::size_t& coincident);

/// One side of an edge: corner `edge` -> `edge + 1` of `triangle`, which runs along the edge from
/// its smaller vertex index to its larger one when `forward`.
struct EdgeSide {
    std::uint64_t key;  ///< (min << 32) | max of the edge's vertex indices
    std::uint32_t triangle;
    std::uint8_t edge;
    bool forward;
};

/// The key of the edge a-b (either order).
std::uint64_t edge_key(std::int32_t a, std::int32_t b);
/// The two vertex indices of an edge key, smaller first.
std::array<std::int32_t, 2> edge_vertices(std::uint64_t key);

/// The three sides of each triangle whose three vertex indices differ (indices as given: weld
/// first), sorted by key and then by triangle, so the sides of one edge are adjacent.
std::vector<EdgeSide> edge_sides(std::span<const std::array<std::int32_t, 3>> triangles);

}  // namespace hexsheet::detail
