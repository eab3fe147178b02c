// Gaps and tunnels thinner than a cell, opened before the sheets. A per-hex rule at the hex's
// centre closes every gap that passes between centres: the hexes on both sides of a cleft, or all
// around a tunnel, have their centres inside, so the mesh covers it and no placement or
// optimisation can open it again (femur's two tunnels at 30k hexes). Moving the hexes the middle
// of such a gap passes through to the outside opens a channel a cell wide; the sheets and the
// placement then bring its walls onto the gap's walls, which stretches the hexes beside it by a
// fraction of a cell (the way a staircase is brought onto any surface) instead of squeezing them.
#pragma once

#include <cstdint>
#include <vector>

#include "hexsheet/hex/mesh.h"
#include "hexsheet/opt/triangle_surface.h"
#include "hexsheet/sheet/winding_number.h"

namespace hexsheet {

struct GapCells {
    /// Per cell slot: 1 for a hex of the set that the middle of a thin gap passes through.
    std::vector<std::uint8_t> in_gap;
    std::size_t count = 0;
};

/// The hexes of `in_set` (one flag per cell slot) through which the middle of a gap or tunnel of
/// the surface passes, where the gap is at most about `max_width` cells wide (h: the largest
/// bounding-box extent of the set's hexes). The surface is sampled at its triangles' centres, and
/// more densely on triangles longer than h/2. Each sample looks along its outward normal, at an
/// eighth, a quarter, a half and the whole of max_width h, for a wall facing back (normals more
/// than about 145 degrees apart, so a crease where two parts meet is no gap) nearer than 0.9 of
/// the probe's distance. The gap counts only if the solid below both walls is at least
/// `solid_cells` h thick (the same probe inwards, at that depth, a half and a quarter of it, finds
/// no other part of the surface nearer than 0.9 of the depth; 0: any thickness), its middle lies
/// outside the surface (winding number below 1/2), and a hex of the set holds the middle in its
/// bounding box (half-open, so a middle on a face belongs to one hex). Cost: one closest-point
/// query per sample where the farthest probe shows the nearer ones cannot find a wall (flat and
/// convex stretches), up to seven elsewhere, in parallel over `threads` (0: all cores), and a
/// winding number per gap found.
GapCells find_gap_cells(const HexMesh& mesh, const std::vector<std::uint8_t>& in_set, const TriangleSurface& surface, const WindingNumber& winding,
                        double max_width = 1.0, double solid_cells = 1.0, int threads = 0);

struct GapOpening {
    std::size_t groups = 0;         ///< groups of gap hexes (connected through shared nodes)
    std::size_t opened_groups = 0;  ///< of them, moved outside
    std::size_t hexes = 0;          ///< hexes moved outside
};

/// Moves the groups of `gaps` (hexes connected through shared nodes) out of `in_set`, largest
/// first, each only if the set keeps its parts whole and gets no more handles than
/// `max_handles` (the surface's genus; with more already, none are added): a gap the surface
/// detection misjudged (across a self-intersection, between a part and one only touching it)
/// would otherwise cut a part off or bore a tunnel the surface does not have. The set is judged
/// as the union of its closed hexes: parts are its components through shared nodes, and its
/// handles are parts minus Euler characteristic (loops minus cavities; the pipeline fills only
/// small cavities). Cost: a pass over the mesh's cells and nodes per group.
GapOpening open_gaps(const HexMesh& mesh, std::vector<std::uint8_t>& in_set, const GapCells& gaps, long max_handles);

}  // namespace hexsheet
