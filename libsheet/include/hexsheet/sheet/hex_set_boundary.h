// The boundary of a set of hexes: the quads between the set and the rest of the mesh (or the
// outside), and where that quad surface fails to be a 2-manifold.
#pragma once

#include <span>
#include <string>
#include <vector>

#include "hexsheet/hex/mesh.h"

namespace hexsheet {

struct HexSetBoundary {
    /// Half-faces of set cells whose other side is not in the set: the boundary quads, each
    /// oriented out of the set.
    std::vector<HalfFace> quads;
    /// Edges with other than two boundary quads (four where two set hexes touch along an edge
    /// only).
    std::vector<Edge> non_manifold_edges;
    /// Vertices whose boundary quads form more than one fan (set hexes touching at a single
    /// vertex, the failure Shepherd & Johnson could not detect in their brain mesh).
    std::vector<Vertex> non_manifold_vertices;

    bool manifold() const { return non_manifold_edges.empty() && non_manifold_vertices.empty(); }
    /// "non-manifold edge 12 (vertices 3, 4); non-manifold vertex 7 at (x, y, z)" for messages.
    std::string describe_problems(const HexMesh& mesh, std::size_t max_items = 5) const;
};

/// A per-cell-slot membership mask for `set`; throws std::invalid_argument for a cell that is
/// not live.
std::vector<std::uint8_t> cell_mask(const HexMesh& mesh, std::span<const Cell> set);

/// The boundary quads of the set and its non-manifold edges and vertices. Cost: linear in the
/// set size (plus a mask over the cell slots).
HexSetBoundary hex_set_boundary(const HexMesh& mesh, std::span<const Cell> set);

}  // namespace hexsheet
