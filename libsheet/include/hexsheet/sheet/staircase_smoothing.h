// Smoothing the staircase of a hex set before sheets are inserted along its boundary. A hex of
// the set with five faces exposed (a one-cell bump on the staircase) puts four boundary nodes of
// valence 3 around one quad, ringed by nodes of valence 5; no placement on a smooth surface
// makes the pillow hexes there good (they set the minimum scaled Jacobian of most models). The
// same holds for a one-cell dent. Moving such hexes across, where the surface passes close to
// their centres anyway, removes the bump at the cost of a fraction of a cell of staircase.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "hexsheet/hex/mesh.h"

namespace hexsheet {

struct StaircaseSmoothingReport {
    std::size_t added = 0;    ///< dents filled: hexes moved into the set
    std::size_t removed = 0;  ///< bumps removed: hexes moved out of the set
};

/// One pass over `in_set` (one flag per cell slot, nonzero = in the set), decided on the set as
/// it was, each move only where `may_move(c)` agrees (e.g. where the surface passes within a
/// fraction of a cell of the hex's centre):
/// - a bump — a hex of the set with exactly one face neighbour in the set, which has its four
///   neighbours across the bump's axis in the set too — leaves the set. A hex standing on a
///   narrower support is the tip of a part one or two cells thin and stays: removing it would
///   lose the tip;
/// - a dent — a hex outside with exactly one face neighbour outside — joins the set (filling it
///   costs at most a cell of a gap's bottom), unless it lies on the mesh's boundary.
/// A face on the mesh's boundary counts as outside. Cost: linear in the number of cells.
StaircaseSmoothingReport smooth_staircase(const HexMesh& mesh, std::vector<std::uint8_t>& in_set,
                                          const std::function<bool(Cell)>& may_move);

}  // namespace hexsheet
