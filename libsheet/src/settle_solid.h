// Internal to libsheet: settling the classified solid of the surface -> hex pipeline into a set
// whose boundary is a manifold the sheets can follow (staircase smoothing, manifold repair, islands
// and pockets), and the topology of its boundary.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>
#include <utility>
#include <vector>

#include "hexsheet/hex/mesh.h"
#include "hexsheet/sheet/manifold_repair.h"
#include "hexsheet/sheet/staircase_smoothing.h"

namespace hexsheet::detail {

/// Removes from `inside` every face-connected component of fewer than max(min_hexes, share x the
/// largest component's) hexes (the largest always stays); with `keep_open`, a component with a
/// hex on the background's boundary stays too. Returns the hexes removed and the islands.
std::pair<std::size_t, std::size_t> remove_islands(const HexMesh& mesh, std::vector<std::uint8_t>& inside, std::size_t min_hexes, double share,
                                                   bool keep_open = false);

/// Components and genus (summed over them) of the boundary of `solid`, a closed quad surface.
std::pair<std::size_t, int> boundary_topology(const HexMesh& mesh, std::span<const Cell> solid);

struct SettledSolid {
    StaircaseSmoothingReport staircase;
    ManifoldRepairReport repair;
    std::size_t island_hexes = 0, islands = 0;  ///< inside hexes dropped in small components
    std::size_t pocket_hexes = 0, pockets = 0;  ///< outside hexes filled in small closed components
    std::size_t components = 0;                 ///< of the settled set's boundary (if the repair made it manifold)
    int genus = 0;
};

/// Settles `inside` (one flag per cell slot): one pass of the staircase smoothing where
/// `may_move` agrees (none if it is empty), the manifold repair by `score`, then the islands and
/// the pockets of fewer than 27 hexes or 0.002 of the largest component are removed, and the
/// boundary's topology measured.
SettledSolid settle_solid(const HexMesh& mesh, std::vector<std::uint8_t>& inside, const std::function<bool(Cell)>& may_move,
                          const std::function<double(Cell)>& score);

}  // namespace hexsheet::detail
