// The background mesh of the overlay-grid method: a regular grid of cubes around a surface's
// bounding box, sized by an edge length or by the number of hexes the finished mesh should have.
#pragma once

#include <cstddef>

#include "hexsheet/hex/mesh.h"
#include "hexsheet/hex/result.h"
#include "hexsheet/hex/vec3.h"

namespace hexsheet {

struct BackgroundGridOptions {
    /// Edge length of the cubes. 0: solved from target_hexes.
    double size = 0.0;
    /// With size 0: the number of hexes the finished solid mesh should have, estimated as the cubes
    /// inside (volume / h^3) plus one pillow layer on the voxel surface (1.5 area / h^2: a
    /// staircase has 1.5 times the area of a randomly oriented surface on average).
    std::size_t target_hexes = 30000;
    /// The grid spans the bounding box enlarged by this fraction of its extent (half on each side).
    double margin = 0.05;
    /// Refuse grids above this many cells (a typo in --size should not exhaust memory).
    std::size_t max_cells = 50'000'000;
};

struct BackgroundGrid {
    HexMesh mesh;
    int nx = 0, ny = 0, nz = 0;
    double size = 0.0;
    Vec3 lo, hi;
};

/// The edge length that gives about `target_hexes` hexes for a solid of this volume and area.
/// Precondition: volume > 0, area > 0, target_hexes > 0.
double size_for_target_hexes(double volume, double area, std::size_t target_hexes);

/// A grid of cubes of the chosen size centred on the box [box_min, box_max] enlarged by the margin.
/// Errors (ErrorCode::invalid): a non-positive or non-finite size, a degenerate box, a grid over
/// max_cells (the message gives the count and the size that would fit).
Result<BackgroundGrid> make_background_grid(const Vec3& box_min, const Vec3& box_max, double volume, double area,
                                            const BackgroundGridOptions& options = {});

}  // namespace hexsheet
