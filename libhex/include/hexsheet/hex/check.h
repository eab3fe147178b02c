// check(): validates a HexMesh and reports every violation found.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "hexsheet/hex/mesh.h"

namespace hexsheet {

enum class CheckIssueKind {
    broken_adjacency,      ///< stored adjacency disagrees with itself (a kernel bug or raw misuse)
    inconsistent_orientation,  ///< two cells use a shared face with the same orientation
    dangling_entity,       ///< a face without cells, an edge without faces, a vertex without cells
    non_manifold_edge,     ///< a boundary edge with other than two boundary faces
    non_manifold_vertex,   ///< a boundary vertex whose boundary faces form more than one fan
    inverted_cell,         ///< Jacobian determinant <= 0 at a corner or the centre
    degenerate_cell,       ///< a corner with coincident vertices (zero-length edge)
    non_finite_position,   ///< NaN or infinite coordinates
};

std::string_view to_string(CheckIssueKind kind);

struct CheckIssue {
    CheckIssueKind kind;
    std::string message;  ///< names the entity and what is wrong
};

struct CheckOptions {
    /// Also check geometry: inverted and degenerate cells, non-finite positions.
    bool geometry = true;
    /// Stop recording messages after this many (counting continues).
    std::size_t max_messages = 1000;
};

struct CheckReport {
    std::vector<CheckIssue> issues;     ///< at most max_messages
    std::size_t issue_count = 0;        ///< all issues found
    std::array<std::size_t, 8> count_by_kind{};
    bool ok() const { return issue_count == 0; }
    std::size_t count(CheckIssueKind kind) const { return count_by_kind[static_cast<std::size_t>(kind)]; }
};

/// Checks everything: adjacency consistency in both directions, orientation of shared faces,
/// dangling entities, manifoldness of the boundary surface (edges and vertices), and, with
/// options.geometry, inverted/degenerate cells and non-finite coordinates.
/// Cost: linear in the mesh.
CheckReport check(const HexMesh& mesh, const CheckOptions& options = {});

}  // namespace hexsheet
