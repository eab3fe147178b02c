// Welding a triangle surface's vertices by position: unwelded files (STL above all) repeat a
// vertex once per triangle, and read by index such a surface is a heap of loose triangles.
// Shared by the diagnosis and the search for holes, so both see the surface the file meant.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "hexsheet/hex/vec3.h"

namespace hexsheet::detail {

/// For each point, the first point at exactly its position (itself when it is the first);
/// `coincident` is set to the number of points that are not their own representative.
std::vector<std::int32_t> weld_map(std::span<const Vec3> points, std::size_t& coincident);

}  // namespace hexsheet::detail
