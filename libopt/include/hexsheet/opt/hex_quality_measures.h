// The few numbers the optimiser and smoothers report before and after: inverted hexes, scaled
// Jacobian and condition number (Verdict's definitions, from libhex's quality code).
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "hexsheet/hex/mesh.h"

namespace hexsheet {

struct HexQualityMeasures {
    std::size_t cells = 0;
    /// Unusable hexes: a non-positive Jacobian at a corner or the centre (hex_jacobian <= 0), or
    /// so degenerate (an edge of almost zero length) that Verdict's scaled Jacobian is its 1e30
    /// sentinel rather than a value in [-1, 1].
    std::size_t inverted = 0;
    /// Over all hexes, a degenerate one counting as 0.
    double min_scaled_jacobian = 0.0;
    double mean_scaled_jacobian = 0.0;
    /// Verdict's hex condition (1 is a cube; larger is worse; huge for inverted hexes).
    double max_condition = 0.0;
    double mean_condition = 0.0;
};

/// Measures over the live cells (all of them, or those listed). Cost O(cells), threaded.
HexQualityMeasures measure_hex_quality(const HexMesh& mesh);
HexQualityMeasures measure_hex_quality(const HexMesh& mesh, std::span<const Cell> cells);

/// The live cells counted in HexQualityMeasures::inverted, in index order.
std::vector<Cell> inverted_cells(const HexMesh& mesh);

}  // namespace hexsheet
