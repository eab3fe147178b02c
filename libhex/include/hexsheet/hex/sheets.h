// Sheets: the dual surfaces of a hex mesh.
//
// A sheet is a class of topologically parallel edges: across each quad, an edge is parallel to
// the opposite edge; across each hex, the four edges of one direction are parallel. The sheet's
// hexes are the hexes that hold its edges. A hex belongs to at most three sheets, one per edge
// direction — to one sheet twice (or three times) where the sheet intersects itself.
//
// Ids are deterministic: sheets are numbered in the order of the lowest edge index they hold.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "hexsheet/hex/handle_vector.h"
#include "hexsheet/hex/mesh.h"

namespace hexsheet {

struct Sheet {
    std::int32_t id = -1;            ///< -1 for a sheet found by sheet_of_edge (no enumeration)
    std::vector<Edge> edges;         ///< increasing index
    std::vector<Cell> hexes;         ///< increasing index, each once
    bool boundary = false;           ///< some edge lies on the boundary: the sheet meets it
    bool self_intersecting = false;  ///< some hex has two of its edge directions in this sheet
    bool closed() const { return !boundary; }
};

struct SheetSet {
    std::vector<Sheet> sheets;
    /// Sheet id of every edge slot (-1 for deleted edges).
    HandleVector<Edge, std::int32_t> edge_sheet;
    /// The sheet of each local edge direction (hex_tables::edge_direction) of every cell slot;
    /// {-1, -1, -1} for deleted cells.
    HandleVector<Cell, std::array<std::int32_t, 3>> cell_sheets;
};

/// Enumerates every sheet. Cost: linear in the mesh.
SheetSet compute_sheets(const HexMesh& mesh);

/// The sheet holding edge `e`, found by a walk across the quads of that sheet only.
/// Cost: the size of the sheet, not of the mesh. Throws std::invalid_argument if e is not live.
Sheet sheet_of_edge(const HexMesh& mesh, Edge e);

/// Stores the sheet id of every edge as an `int` edge property named `name` (created or
/// overwritten), for algorithms and output.
Property<Edge, int> store_sheet_ids(HexMesh& mesh, const SheetSet& sheets, const std::string& name = "sheet");

}  // namespace hexsheet
