// Collapse a chord (column collapse): in every quad of a column of hexes, merge one diagonal
// pair of vertices, consistently along the column. The column's hexes disappear and the two
// sheets crossing in it are reconnected.
#pragma once

#include "hexsheet/hex/mesh.h"
#include "hexsheet/hex/result.h"
#include "hexsheet/sheet/vertex_merge.h"

namespace hexsheet {

struct CollapseOptions : MergeOptions {
    /// In the starting face (vertices face_vertices(f)): 0 merges vertices 0 and 2, 1 merges
    /// 1 and 3; -1 tries both and keeps the one whose rebuilt hexes have the better minimum
    /// scaled Jacobian.
    int diagonal = -1;
};

struct CollapseReport : MergeReport {
    int diagonal = 0;                 ///< the diagonal used, in the starting face's numbering
    double min_scaled_jacobian = 1;   ///< of the rebuilt hexes
};

/// Collapses the chord through face `face`. Refuses (ErrorCode::invalid, mesh unchanged) a
/// self-intersecting chord, a closed chord whose diagonal does not come back to itself, and
/// every case vertex_merge refuses, naming the hex or vertex. Cost: the chord and its neighbours.
Result<CollapseReport> collapse_chord(HexMesh& mesh, Face face, const CollapseOptions& options = {});

}  // namespace hexsheet
