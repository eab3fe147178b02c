// Extract a sheet: collapse every edge of one class of parallel edges at once, so the layer of
// hexes disappears and the hexes on either side are glued (Borden, Benzley & Shepherd 2002).
#pragma once

#include <string>
#include <vector>

#include "hexsheet/hex/mesh.h"
#include "hexsheet/hex/result.h"

namespace hexsheet {

struct ExtractOptions {
    /// A vertex property (std::uint8_t or int, nonzero = held) whose vertices must not move.
    std::string fixed_property = "fixed";
    /// A vertex property (int, 0 = none) naming the geometric feature a vertex lies on
    /// (a curve or surface id); two vertices on different features are never merged.
    std::string feature_property = "feature";
};

struct ExtractReport {
    std::size_t removed_hexes = 0;     ///< the sheet's hexes
    std::size_t merged_vertices = 0;   ///< vertices that disappeared into another
    std::size_t rebuilt_hexes = 0;     ///< neighbours rebuilt on the merged vertices
    std::vector<Cell> rebuilt;         ///< their new handles
};

/// Extracts the sheet holding `edge`. Each group of vertices joined by sheet edges merges into
/// one, placed at the group's mean, or at its fixed vertex, or — when the group has exactly one
/// boundary vertex and others inside — at that boundary vertex. Refuses (ErrorCode::invalid, mesh
/// unchanged) a self-intersecting sheet, and any collapse that would give a hex two equal
/// vertices, a face shared by three hexes, two hexes on the same side of a face, or merge two
/// fixed vertices or vertices of two different features. Rebuilt hexes keep their user
/// properties. Cost: the size of the sheet and its neighbourhood.
Result<ExtractReport> extract_sheet(HexMesh& mesh, Edge edge, const ExtractOptions& options = {});

}  // namespace hexsheet
