// Conformal 3-refinement of a regular background grid around marked grid nodes: the adaptive
// background of the overlay-grid method, for parts of a model thinner than a cell.
//
// Node-based templates (the scheme of Schneiders' 3-refinement): a cell with all 8 nodes marked
// becomes 27 cubes of a third; a cell with one marked node, two along an edge or four on a face
// becomes a transition template of 4, 11 or 22 hexes that is fine at the marked side and keeps the
// cell's unmarked faces whole; a cell with no marked node stays. Each face is split by the marks of
// its own four nodes alone, so neighbouring templates always agree and the result is conformal.
// Any other set of marks in a cell (two diagonal nodes, three, ...) has no template: closing the
// marks marks all eight nodes of such a cell, until none is left.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "hexsheet/hex/mesh.h"
#include "hexsheet/sheet/background_grid.h"

namespace hexsheet {

/// The template each of the 256 sets of marked corners (bit i: VTK corner i) takes.
enum class RefinementTemplate : std::uint8_t {
    none,       ///< no node marked: the cell stays
    node,       ///< one node: a cube of a third at it and 3 hexes around (4 hexes)
    edge,       ///< the two nodes of an edge: 3 cubes along it and 8 hexes grading away (11)
    face,       ///< the four nodes of a face: 9 cubes on it and 13 hexes grading away (22)
    full,       ///< all eight: 27 cubes
    unsupported ///< any other set: the closure marks all eight
};

RefinementTemplate refinement_template(std::uint8_t marked_corners);

/// Marks every node of each cell of an nx × ny × nz grid whose marks take no template, until every
/// cell's take one. `marks` has one entry per grid node, node (i, j, k) at i + (nx+1)(j + (ny+1)k)
/// (make_grid's order); nonzero is marked. Returns the number of nodes it marked.
/// Precondition: marks.size() == (nx+1)(ny+1)(nz+1). Cost: linear in the cells it visits.
std::size_t close_refinement_marks(int nx, int ny, int nz, std::vector<std::uint8_t>& marks);

struct RefinedGrid {
    HexMesh mesh;                    ///< conformal, all hexahedra, positive Jacobians
    std::size_t refined_cells = 0;   ///< grid cells split into 27
    std::size_t transition_cells = 0;///< grid cells replaced by a node, edge or face template
    std::size_t closure_marked = 0;  ///< nodes the closure marked beyond the given ones
    /// Per hex of `mesh` (by cell index): the grid cell it came from if that cell took a node,
    /// edge or face template, else -1. A transition template's inner faces are slanted; a surface
    /// through them is better met by its cell's faces (see surface_to_hex's classification).
    std::vector<std::int32_t> transition_of;
};

/// The grid with every cell replaced by the template of its marked nodes (see above), after
/// closing the marks. The new nodes lie on a lattice of 1/36 of a cell, so templates that share a
/// face share its nodes exactly. Only grid.nx, ny, nz, size, lo and built are read (make_grid's
/// cubes): a cell the grid did not build (a band's, see GridBand) is left out, and the rest is
/// the whole refined grid less that cell's hexes (each face is split by its own marks only).
/// Precondition: marks as for close_refinement_marks. Cost: linear in the result.
RefinedGrid refine_grid(const BackgroundGrid& grid, std::vector<std::uint8_t> marks);

/// The vertex centroids of the hexes refine_grid(grid, marks) makes, in its cell order, without
/// making them: what sizing a refined grid needs (make_adaptive_grid) at a fraction of the memory.
std::vector<Vec3> refined_hex_centres(const BackgroundGrid& grid, std::vector<std::uint8_t> marks);

}  // namespace hexsheet
