// Internal to libsheet: the topology of a set of hexes, judged as the union of its closed hexes,
// for the moves that must not change it beyond what the surface has (thin_gaps.cpp, thin_walls.cpp).
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

#include "hexsheet/hex/mesh.h"

namespace hexsheet::detail {

/// Euler characteristic and parts (components through shared nodes) of the union of the closed
/// hexes of a set. Its handles are parts minus Euler characteristic: loops minus cavities (each
/// cavity adds one to the Euler characteristic; the pipeline fills only small ones).
struct SetTopology {
    long euler = 0;
    long parts = 0;
    long handles() const { return parts - euler; }
};

/// The topology of the hexes where `in` (one flag per cell slot) is set. Cost: a pass over the
/// mesh's cells and nodes.
SetTopology set_topology(const HexMesh& mesh, const std::vector<std::uint8_t>& in);

/// The hexes where `flags` is set, in groups connected through shared nodes, in the order of
/// their first hex.
std::vector<std::vector<Cell>> node_connected_groups(const HexMesh& mesh, const std::vector<std::uint8_t>& flags);

/// What move_groups did.
struct GroupMoves {
    std::size_t groups = 0;  ///< groups of flagged hexes
    std::size_t moved = 0;   ///< of them, moved
    std::size_t hexes = 0;   ///< hexes moved
};

/// Sets `in` to `value` on the hexes of each group of `flags` (node_connected_groups), largest
/// first, keeping a move only if `keep(before, after)` accepts the set's topology after it; a move
/// not kept is undone. Cost: one set_topology per group.
GroupMoves move_groups(const HexMesh& mesh, std::vector<std::uint8_t>& in, const std::vector<std::uint8_t>& flags, std::uint8_t value,
                       const std::function<bool(const SetTopology& before, const SetTopology& after)>& keep);

}  // namespace hexsheet::detail
