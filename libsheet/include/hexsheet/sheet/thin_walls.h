// Walls thinner than a cell or two, held before the sheets. A per-hex rule at the hex's centre
// keeps a wall only where its centres happen to fall inside it: a wall thinner than a cell, or
// thinner than the cell's diagonal at an angle to the grid, loses the hexes between them, and the
// mesh gets holes through it (a hollow rotor at 30k hexes: a boundary of genus 12 to 17 against the
// surface's 1). The hexes the middle of such a wall passes through are moved inside, so the wall
// is held by a layer of hexes wherever it is; the sheets and the placement then bring that
// layer's faces onto the wall's two sides. The dual of thin_gaps.h.
#pragma once

#include <cstdint>
#include <vector>

#include "hexsheet/hex/mesh.h"
#include "hexsheet/opt/triangle_surface.h"
#include "hexsheet/sheet/winding_number.h"

namespace hexsheet {

struct WallCells {
    /// Per cell slot: 1 for a hex not in the set that the middle of a thin wall passes through.
    std::vector<std::uint8_t> in_wall;
    std::size_t count = 0;
};

/// The hexes outside `in_set` (one flag per cell slot) through which the middle of a wall or rod
/// of the solid passes, where it is at most about `max_width` cells thick (h: the largest
/// bounding-box extent of the hexes outside the set). The surface is sampled at its triangles'
/// centres, and more densely on triangles longer than h/3. Each sample looks along its inward
/// normal, at an eighth, a quarter, a half and the whole of max_width h, for the other side of
/// the wall (normals more than about 145 degrees apart, so an edge where two faces meet is no
/// wall) nearer than 0.9 of the probe's distance; the middle between the two sides counts if it
/// lies inside the surface (winding number above 1/2) and a hex outside the set holds it in its
/// bounding box (half-open). Cost: one closest-point query per sample where the farthest probe
/// shows the nearer ones cannot find a wall (flat and concave stretches), up to four elsewhere, in
/// parallel over `threads` (0: all cores), and a winding number per middle found.
WallCells find_wall_cells(const HexMesh& mesh, const std::vector<std::uint8_t>& in_set, const TriangleSurface& surface, const WindingNumber& winding,
                          double max_width = 1.5, int threads = 0);

struct WallFilling {
    std::size_t groups = 0;         ///< groups of wall hexes (connected through shared nodes)
    std::size_t filled_groups = 0;  ///< of them, moved inside
    std::size_t hexes = 0;          ///< hexes moved inside
};

/// Moves the groups of `walls` (hexes outside `in_set` connected through shared nodes; flags on
/// hexes already in the set are cleared) into `in_set`, largest first, each only if the set gets
/// no more handles than `max_handles` (the surface's genus; with more already, none are added): a
/// middle found across a self-intersection, or a layer a repair would thread, could otherwise
/// bridge a loop the surface does not have. The set is judged as open_gaps judges it (thin_gaps.h;
/// a cavity counts as minus one handle, so a group that closes a shell passes). Only that way: a
/// group that closes a hole of the surface, or joins two parts, passes too (the pipeline judges
/// the settled solid as a whole). Clears the flags of the groups left out and sets walls.count to
/// the hexes moved. Cost: a pass over the mesh's cells and nodes per group.
WallFilling fill_walls(const HexMesh& mesh, std::vector<std::uint8_t>& in_set, WallCells& walls, long max_handles);

}  // namespace hexsheet
