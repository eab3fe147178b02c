// Smoothers that need no solver: Laplacian, smart Laplacian and centroidal-area smoothing of the
// boundary quads within the surface.
#pragma once

#include <cstddef>
#include <string>

#include "hexsheet/hex/mesh.h"
#include "hexsheet/hex/result.h"
#include "hexsheet/opt/hex_quality_measures.h"
#include "hexsheet/opt/vertex_constraints.h"

namespace hexsheet {

enum class SmoothMethod {
    /// Every movable vertex to the mean of its edge neighbours (interior vertices over all edges,
    /// surface and curve vertices over boundary / feature edges, then projected), Jacobi sweeps.
    laplacian,
    /// Gauss-Seidel Laplacian where a move is kept only if no incident hex gets a lower scaled
    /// Jacobian; otherwise half the move is tried, then a quarter, then none.
    smart_laplacian,
    /// Boundary vertices only: to the area-weighted mean of the centroids of their boundary quads,
    /// projected on the surface (curve vertices along their curve). Interior vertices stay.
    centroidal_area,
};

struct SmoothOptions {
    SmoothMethod method = SmoothMethod::smart_laplacian;
    int max_iterations = 100;
    /// Stop when no vertex moved more than this fraction of the mean edge length in a sweep.
    double tolerance = 1e-4;
    /// Relaxation factor of each move (1: all the way to the target).
    double relaxation = 1.0;
};

struct SmoothSummary {
    HexQualityMeasures before;
    HexQualityMeasures after;
    int iterations = 0;
    std::size_t moved_vertices = 0;  ///< vertices that moved at all
    double seconds = 0.0;
    std::string termination;         ///< "converged", "iteration limit", "nothing to do"
    std::string brief_report() const;
};

/// Smooths in place. Cost O(iterations x (V + C)).
/// Errors (ErrorCode::invalid): constraints built for another mesh.
Result<SmoothSummary> smooth(HexMesh& mesh, const VertexConstraints& constraints, const SmoothOptions& options = {});

}  // namespace hexsheet
