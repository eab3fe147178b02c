// Structured grids: the background meshes of the overlay-grid method and the test fixtures.
#pragma once

#include <cstdint>
#include <span>

#include "hexsheet/hex/mesh.h"

namespace hexsheet {

/// Builds an nx × ny × nz grid of hexes filling the box [lo, hi], in VTK order (positive
/// Jacobians when hi > lo componentwise). Vertex (i, j, k) has index i + (nx+1)(j + (ny+1)k);
/// cell (i, j, k) has index i + nx(j + ny k). Throws std::invalid_argument if a dimension is < 1,
/// the vertex count would overflow 32-bit indices, or the box is empty in some direction.
/// Cost: linear in the cell count.
HexMesh make_grid(int nx, int ny, int nz, const Vec3& lo = {0, 0, 0}, const Vec3& hi = {1, 1, 1});

/// Part of that grid: the cells (i, j, k) with keep[i + nx(j + ny k)] != 0 and the vertices they
/// use, with make_grid's coordinates and in its order (so the cells and vertices of a part keep
/// their relative order, and collect_garbage() after deleting the other cells of a whole grid
/// gives the same mesh). Throws std::invalid_argument as make_grid does, and when keep does not
/// hold nx·ny·nz entries. Cost: linear in the grid's vertices, memory in the part's size.
HexMesh make_grid_part(int nx, int ny, int nz, const Vec3& lo, const Vec3& hi, std::span<const std::uint8_t> keep);

}  // namespace hexsheet
