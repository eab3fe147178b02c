// The background mesh of the overlay-grid method: a regular grid of cubes around a surface's
// bounding box, sized by an edge length or by the number of hexes the finished mesh should have.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "hexsheet/hex/mesh.h"
#include "hexsheet/hex/result.h"
#include "hexsheet/hex/vec3.h"
#include "hexsheet/opt/triangle_surface.h"
#include "hexsheet/sheet/winding_number.h"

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

/// The part of the grid a solid mesh of a surface can need: the cells inside the surface and
/// those within `cells` cell sizes of it. The rest of the box (outside and far from the surface)
/// is not built: memory and time then follow the solid, not its bounding box (a long diagonal
/// model fills little of its box: dino's 118,000 hexes at 120k come from 1.29M cubes).
struct GridBand {
    const TriangleSurface& surface;
    const WindingNumber& winding;
    double cells = 3.0;
};

struct BackgroundGrid {
    /// The cells of the grid (all of them, or those of the band in the grid's order).
    HexMesh mesh;
    /// With a band: per cell i + nx(j + ny k), 1 where the cell was built (band_cells). Empty:
    /// every cell was.
    std::vector<std::uint8_t> built;
    int nx = 0, ny = 0, nz = 0;
    double size = 0.0;
    Vec3 lo, hi;
};

/// The edge length that gives about `target_hexes` hexes for a solid of this volume and area.
/// Precondition: volume > 0, area > 0, target_hexes > 0.
double size_for_target_hexes(double volume, double area, std::size_t target_hexes);

/// A grid of cubes of the chosen size centred on the box [box_min, box_max] enlarged by the margin,
/// with every cell, or with a band only the cells of the band (see band_cells).
/// Errors (ErrorCode::invalid): a non-positive or non-finite size, a degenerate box, a grid over
/// max_cells (the message gives the count and the size that would fit), a negative band.
Result<BackgroundGrid> make_background_grid(const Vec3& box_min, const Vec3& box_max, double volume, double area,
                                            const BackgroundGridOptions& options = {}, const GridBand* band = nullptr);

/// Per cell i + nx(j + ny k) of the grid: 1 if it may be inside the surface or lies within
/// band.cells cell sizes of it. Decided by blocks of 4^3 cells: a block is left out when the
/// surface is farther from its centre than its half-diagonal plus the band (so no point of it is
/// within the band) and the winding number at its centre and its 8 corners is below 0.05 (no
/// surface crosses it, so the winding number is harmonic there: far outside a closed surface it is
/// 0, and near the hole of an open one its samples show it rising). Every other block is kept
/// whole. Cost: one closest-point and nine winding-number queries per block.
std::vector<std::uint8_t> band_cells(const BackgroundGrid& grid, const GridBand& band);

}  // namespace hexsheet
