// Structured grids: the background meshes of the overlay-grid method and the test fixtures.
#pragma once

#include "hexsheet/hex/mesh.h"

namespace hexsheet {

/// Builds an nx × ny × nz grid of hexes filling the box [lo, hi], in VTK order (positive
/// Jacobians when hi > lo componentwise). Vertex (i, j, k) has index i + (nx+1)(j + (ny+1)k);
/// cell (i, j, k) has index i + nx(j + ny k). Throws std::invalid_argument if a dimension is < 1,
/// the vertex count would overflow 32-bit indices, or the box is empty in some direction.
/// Cost: linear in the cell count.
HexMesh make_grid(int nx, int ny, int nz, const Vec3& lo = {0, 0, 0}, const Vec3& hi = {1, 1, 1});

}  // namespace hexsheet
