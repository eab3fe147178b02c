// Vertex merging: the one mechanism under sheet extraction and chord collapse.
//
// Given pairs of vertices to merge and the hexes that vanish with them, a plan groups the
// vertices (transitively), places each group, rebuilds every other hex touching a merged vertex,
// and verifies the result before anything changes: no hex with two equal vertices, no face of
// three hexes, no two hexes on one side of a face, no two fixed vertices or two features merged.
#pragma once

#include <map>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "hexsheet/hex/mesh.h"
#include "hexsheet/hex/result.h"

namespace hexsheet {

struct MergeOptions {
    /// A vertex property (std::uint8_t or int, nonzero = held) whose vertices must not move.
    std::string fixed_property = "fixed";
    /// A vertex property (int, 0 = none) naming the geometric feature a vertex lies on; two
    /// vertices on different features are never merged.
    std::string feature_property = "feature";
};

struct MergePlan {
    /// Each group (keyed by its representative, the lowest vertex index) and its members.
    std::map<std::int32_t, std::vector<Vertex>> groups;
    std::map<std::int32_t, Vec3> targets;              ///< where each representative goes
    std::vector<Cell> removed;                         ///< hexes that vanish
    std::vector<Cell> affected;                        ///< hexes rebuilt on the representatives
    std::vector<std::array<Vertex, 8>> rebuilt;        ///< their new vertices
};

struct MergeReport {
    std::size_t removed_hexes = 0;
    std::size_t merged_vertices = 0;  ///< vertices that disappeared into a representative
    std::vector<Cell> rebuilt;        ///< new handles of the rebuilt hexes (user properties kept)
};

/// Plans the merge; errors (ErrorCode::invalid) say which hex or vertex stands in the way.
/// Positions: a group goes to its fixed vertex, else to its only boundary vertex when it has
/// one boundary vertex and others inside, else to its mean. Cost: the groups' neighbourhood.
Result<MergePlan> plan_vertex_merge(const HexMesh& mesh, std::span<const std::pair<Vertex, Vertex>> pairs,
                                    std::span<const Cell> removed, const MergeOptions& options = {});

/// The minimum Verdict scaled Jacobian of the rebuilt hexes at their planned positions
/// (+1 if none are rebuilt), to choose between alternative plans.
double planned_min_scaled_jacobian(const HexMesh& mesh, const MergePlan& plan);

/// Carries out a plan made on this mesh, unchanged since.
MergeReport apply_vertex_merge(HexMesh& mesh, const MergePlan& plan);

}  // namespace hexsheet
