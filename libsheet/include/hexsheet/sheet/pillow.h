// Pillow: insert one sheet of hexes around a set of hexes (the shrink set).
//
// Every boundary quad of the set gets a new hex between it and a shrunken copy of the set: each
// vertex on the set's boundary is duplicated, the copy moved into the set, and the set's hexes are
// rebuilt on the copies. Afterwards each hex of the set touches the set's old boundary through at
// most one face (Mitchell & Tautges 1995), which is how pillowing removes doublets.
#pragma once

#include <span>
#include <utility>
#include <vector>

#include "hexsheet/hex/mesh.h"
#include "hexsheet/hex/result.h"

namespace hexsheet {

struct PillowOptions {
    /// Where a duplicated vertex goes: this fraction of the way from the old vertex to the
    /// average centre of the set hexes around it (so about fraction/2 of the local edge length).
    double fraction = 0.5;
};

struct PillowReport {
    std::vector<Cell> new_hexes;      ///< the inserted sheet, one hex per boundary quad of the set
    std::vector<Vertex> new_vertices; ///< one per vertex of the set's boundary
    std::vector<Vertex> copied_from;  ///< copied_from[i]: the boundary vertex new_vertices[i] copies
    /// The set's hexes, rebuilt on the new vertices: (old handle, now deleted; new handle).
    std::vector<std::pair<Cell, Cell>> rebuilt;
    /// An edge of the new sheet (old boundary vertex → its copy), e.g. for extract_sheet.
    Edge sheet_edge;
};

/// Pillows `set`. Refuses (ErrorCode::invalid, mesh unchanged) an empty set or one whose
/// boundary is not a manifold quad surface, naming the non-manifold edges and vertices.
/// New hexes take the user properties (material, ...) of the set hex they grew from; rebuilt
/// hexes keep theirs. Cost: linear in the set.
Result<PillowReport> pillow(HexMesh& mesh, std::span<const Cell> set, const PillowOptions& options = {});

}  // namespace hexsheet
