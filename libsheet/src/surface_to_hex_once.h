// One run of the surface -> hex pipeline, grid to measured mesh (surface_to_hex.cpp).
// surface_to_hex (missed_parts_retry.cpp) makes one or two of these.
#pragma once

#include <vector>

#include "hexsheet/sheet/surface_to_hex.h"

namespace hexsheet::detail {

/// The pipeline once, with the options as given; report.missed_triangles counts the triangles
/// the solid of a uniform grid of its own misses by more than options.retry_missed cells, where
/// sought (missed_parts_of_solid, after the repair and the islands' removal), and
/// report.short_points the points of the surface more than that many cells outside the optimised
/// mesh; `missed_points`, if given, gets the centres of the cells to refine around for the
/// former, then the latter points themselves.
Result<SurfaceToHexResult> surface_to_hex_once(const TriangleSurface& surface, const SurfaceToHexOptions& options,
                                               std::vector<Vec3>* missed_points = nullptr);

}  // namespace hexsheet::detail
