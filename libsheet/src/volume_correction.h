// The pipeline's last geometric step: boundary nodes on a curved surface make bilinear faces that
// are chords of it, so a convex solid loses volume (and a concave one gains) by about the mean
// sagitta times the area. Moving each boundary node along its normal by a share of the gap
// between its faces and the surface cancels that drift while staying within the gap.
#pragma once

#include <span>
#include <vector>

#include "hexsheet/hex/mesh.h"
#include "hexsheet/opt/triangle_surface.h"

namespace hexsheet::detail {

struct VolumeCorrection {
    double volume_before = 0.0;
    double volume_after = 0.0;
    double scale = 0.0;         ///< the share of each node's gap it was moved by
    double max_offset = 0.0;    ///< the largest node move
    std::size_t moved = 0;      ///< boundary nodes moved
    bool applied = false;       ///< false: nothing to do, or it would have inverted a hex
};

/// Moves the nodes of the boundary of `solid` so its volume matches `target_volume`, each along
/// its normal by `scale` times the mean signed gap between its boundary quads' centres and the
/// surface (gaps clamped to a tenth of a quad's side; one scale for all, in [0, 3], by secant
/// steps). Nodes of hexes already inverted or degenerate stay, and so does every node one of whose
/// hexes would lose more than 0.05 of scaled Jacobian or fall below min(its scaled Jacobian before,
/// quality_floor) (the others make up for them). Nothing moves if the gaps cannot explain the
/// difference. Cost: one closest-point query per boundary quad plus a few volume sums.
VolumeCorrection correct_volume(HexMesh& mesh, std::span<const Cell> solid, const TriangleSurface& surface, double target_volume,
                                double quality_floor = 0.0);

}  // namespace hexsheet::detail
