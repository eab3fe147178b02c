// Step 1 and 2 of the overlay-grid method: which hexes of a background mesh lie inside a triangle
// surface. Shepherd & Johnson put every hex the surface crosses on one side; here each hex is
// decided by itself, from the generalised winding number (robust to holes and soups).
#pragma once

#include <cstdint>
#include <vector>

#include "hexsheet/hex/mesh.h"
#include "hexsheet/opt/triangle_surface.h"
#include "hexsheet/sheet/winding_number.h"

namespace hexsheet {

enum class GroupRule {
    winding,      ///< inside when the winding number at the hex centre is above 1/2 (the default)
    fraction,     ///< inside when the mean of the clamped winding numbers at the 8 corners and the centre is above 1/2
    all_inside,   ///< the paper's first mode: every crossed hex is inside (keeps convex detail)
    all_outside,  ///< the paper's second mode: every crossed hex is outside (keeps concave detail)
};

struct CellClassification {
    /// Per cell slot: the rule's value in [0, 1] (1 inside): the clamped winding number of the
    /// centre, the 9-sample mean, or 0/1 for the paper's modes. 0 for deleted slots.
    std::vector<double> value;
    /// Per cell slot: 1 for a hex on the inside side.
    std::vector<std::uint8_t> inside;
    /// Per cell slot: 1 where the surface passes through the hex, as far as the test can tell: its
    /// 9 samples disagree, or (in the paper's two modes only) the surface point closest to its
    /// centre lies in its bounding box.
    std::vector<std::uint8_t> crossed;
    std::size_t inside_count = 0;
    std::size_t crossed_count = 0;
    /// Per cell slot: the clamped winding number of the centre (what the paper's modes repair by).
    std::vector<double> centre_winding;
    /// The score for repair_manifold, positive asking a hex to be inside: value - 1/2, or for the
    /// paper's modes (whose values are all 0 or 1) the centre's winding number - 1/2.
    double score(Cell c) const {
        const std::size_t i = static_cast<std::size_t>(c.idx());
        return (paper_mode ? centre_winding[i] : value[i]) - 0.5;
    }
    bool paper_mode = false;
};

/// Classifies every live cell. Cost: winding numbers at every vertex and cell centre (plus one
/// closest-point query per cell in the paper's modes), in parallel over `threads` (0: all cores).
CellClassification classify_cells(const HexMesh& mesh, const TriangleSurface& surface, const WindingNumber& winding, GroupRule rule,
                                  int threads = 0);

const char* to_string(GroupRule rule);

}  // namespace hexsheet
