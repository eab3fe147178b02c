// Non-manifold repair of a hex set's boundary: move hexes into or out of the set until the quad
// surface between the set and the rest is a 2-manifold (no edge with four boundary quads, no
// vertex whose boundary quads form two fans). The overlay-grid method needs this before it
// inserts sheets; Shepherd & Johnson's brain mesh kept 150 non-manifold nodes, the cause of
// nearly all its inverted elements.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "hexsheet/hex/mesh.h"
#include "hexsheet/hex/result.h"

namespace hexsheet {

struct ManifoldRepairOptions {
    /// Rounds of detection; each round moves one hex per problem found.
    int max_rounds = 200;
};

struct ManifoldRepairReport {
    std::size_t added = 0;      ///< hexes moved into the set
    std::size_t removed = 0;    ///< hexes moved out of the set
    int rounds = 0;
    std::size_t remaining_edges = 0;     ///< non-manifold edges left (0 on success)
    std::size_t remaining_vertices = 0;  ///< non-manifold vertices left
    bool manifold() const { return remaining_edges == 0 && remaining_vertices == 0; }
};

/// Repairs `in_set` (one flag per cell slot, nonzero = in the set). At each problem, the hex
/// around it whose move the caller's `score` favours most is moved: a positive score asks for a
/// hex to be in the set, a negative one for it to be out (e.g. the signed inside fraction of a
/// surface), so adding hex c gains score(c) and removing it gains -score(c). Each hex moves at
/// most once that way; if problems remain, the set then only grows (best score first), which
/// ends with a manifold set whenever the mesh's own boundary is manifold. Cost: the set's size
/// per round.
ManifoldRepairReport repair_manifold(const HexMesh& mesh, std::vector<std::uint8_t>& in_set, const std::function<double(Cell)>& score,
                                     const ManifoldRepairOptions& options = {});

}  // namespace hexsheet
