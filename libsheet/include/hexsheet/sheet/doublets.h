// Doublets: two faces of one hex where a mesh should have one (Mitchell & Tautges 1995).
//
// - Interior doublet: two hexes that share two faces, i.e. an interior edge with only two hexes.
// - Boundary doublet: a hex with two boundary faces meeting at a dihedral angle near 180°, i.e.
//   lying on one smooth piece of the surface.
// Both appear where sheets meet nearly tangentially; analysis codes reject them.
#pragma once

#include <vector>

#include "hexsheet/hex/mesh.h"
#include "hexsheet/hex/result.h"

namespace hexsheet {

struct DoubletOptions {
    /// A hex with two boundary faces whose interior dihedral angle exceeds this is a boundary
    /// doublet (degrees).
    double min_dihedral_degrees = 150.0;
};

struct Doublet {
    bool interior = false;
    Edge edge;                 ///< the shared edge (interior: of valence 2; boundary: between the two faces)
    std::array<Cell, 2> hexes; ///< interior: the two hexes; boundary: the hex and an invalid handle
    double dihedral_degrees = 0;  ///< boundary doublets: the hex's angle at the edge
};

/// Finds every doublet. Cost: linear in the mesh.
std::vector<Doublet> find_doublets(const HexMesh& mesh, const DoubletOptions& options = {});

enum class DoubletFix {
    /// Boundary doublets: collapse the column of hexes along the flat edge through the diagonal
    /// at that edge (the paper's boundary face collapse). Interior doublets are pillowed.
    collapse,
    /// Pillow: boundary doublets by one layer under the whole boundary, interior doublets by a
    /// pillow around one hex of each pair.
    pillow,
};

struct DoubletFixReport {
    std::size_t found = 0;      ///< before
    std::size_t remaining = 0;  ///< after
    std::size_t operations = 0; ///< collapses or pillows carried out
    std::vector<std::string> refused;  ///< operations that could not be done, and why
};

/// Removes doublets, re-detecting after each operation until none are left or none of the
/// remaining ones can be removed. Cost: the operations' sizes times their number.
DoubletFixReport fix_doublets(HexMesh& mesh, DoubletFix method, const DoubletOptions& options = {});

}  // namespace hexsheet
