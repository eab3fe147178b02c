// The optimiser's last phase: a vertex-by-vertex search that lifts the worst hexes' scaled
// Jacobian directly. The smooth objectives weigh a poor hex as one term among thousands, and the
// line search stalls where a near-degenerate corner is stiff; this pass instead moves one vertex
// at a time to raise the minimum scaled Jacobian of the hexes around it (the max-min idea of
// Freitag & Plassmann's local optimisation, done by a compass search: six axis directions,
// halving the step when none helps).
#pragma once

#include <cstddef>
#include <span>

#include "hexsheet/hex/mesh.h"
#include "hexsheet/opt/vertex_constraints.h"

namespace hexsheet::opt_detail {

struct MaxMinResult {
    std::size_t moves = 0;     ///< accepted vertex moves
    std::size_t vertices = 0;  ///< distinct vertices moved
};

/// Moves the free vertices among `movable` that belong to a hex with scaled Jacobian below
/// `threshold`, one at a time in index order, each to a position where the minimum scaled
/// Jacobian over its hexes is higher (a move is kept only then, so no hex around it ends below the
/// minimum it had; the mesh's minimum never drops). Vertices on the surface or a curve, and free
/// ones the constraints keep covering the surface (let off it), stay: sliding them, even
/// projected, uncovers tips (bunny00 at 30k: 41 points of the surface more than 1.25 cells
/// outside the mesh). Up to `rounds` sweeps, each over the vertices near a move of the sweep
/// before. Deterministic: no threads.
MaxMinResult lift_worst_hexes(HexMesh& mesh, const VertexConstraints& constraints, std::span<const Vertex> movable, double threshold, int rounds);

}  // namespace hexsheet::opt_detail
