// Extract a sheet: collapse every edge of one class of parallel edges at once, so the layer of
// hexes disappears and the hexes on either side are glued (Borden, Benzley & Shepherd 2002).
#pragma once

#include <string>
#include <vector>

#include "hexsheet/hex/mesh.h"
#include "hexsheet/hex/result.h"
#include "hexsheet/sheet/vertex_merge.h"

namespace hexsheet {

/// Options: which vertex properties mark fixed vertices and features (vertex_merge.h).
using ExtractOptions = MergeOptions;
/// Removed hexes are the sheet's; rebuilt hexes are its neighbours, on the merged vertices.
using ExtractReport = MergeReport;

/// Extracts the sheet holding `edge`. Each group of vertices joined by sheet edges merges into
/// one, placed at the group's mean, or at its fixed vertex, or — when the group has exactly one
/// boundary vertex and others inside — at that boundary vertex. Refuses (ErrorCode::invalid, mesh
/// unchanged) a self-intersecting sheet, and any collapse that would give a hex two equal
/// vertices, a face shared by three hexes, two hexes on the same side of a face, or merge two
/// fixed vertices or vertices of two different features. Rebuilt hexes keep their user
/// properties. Cost: the size of the sheet and its neighbourhood.
Result<ExtractReport> extract_sheet(HexMesh& mesh, Edge edge, const ExtractOptions& options = {});

}  // namespace hexsheet
