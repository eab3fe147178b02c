// Cut: remove a set of hexes (for example one side of an inserted sheet) and every face, edge
// and vertex that no remaining hex uses.
#pragma once

#include <optional>
#include <span>

#include "hexsheet/hex/mesh.h"
#include "hexsheet/hex/result.h"

namespace hexsheet {

struct CutOptions {
    /// Compact the mesh afterwards (handles are renumbered; the maps are in the report).
    bool collect_garbage = false;
};

struct CutReport {
    std::size_t removed_hexes = 0;
    std::size_t removed_faces = 0;
    std::size_t removed_edges = 0;
    std::size_t removed_vertices = 0;
    std::optional<GarbageMaps> maps;  ///< when options.collect_garbage
};

/// Removes `cells` (duplicates allowed). Throws std::invalid_argument for a cell that is not
/// live. The result is a valid mesh, though its boundary may be non-manifold where the removed
/// set touched the rest along an edge or a vertex only (check() reports it). Cost: the set.
CutReport cut(HexMesh& mesh, std::span<const Cell> cells, const CutOptions& options = {});

}  // namespace hexsheet
