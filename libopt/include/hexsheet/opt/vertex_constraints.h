// Which vertices an optimiser or smoother may move, and where: free in space, held fixed, sliding
// on a triangle surface, or sliding along a feature curve of the boundary.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <span>
#include <vector>

#include "hexsheet/hex/mesh.h"
#include "hexsheet/hex/result.h"
#include "hexsheet/opt/triangle_surface.h"

namespace hexsheet {

enum class VertexRole : std::uint8_t {
    free,     ///< moves in space (interior vertices)
    fixed,    ///< never moves
    surface,  ///< moves on the surface (closest-point projection after each move)
    curve,    ///< moves along its feature curve (a polyline of boundary edges)
};

/// How boundary vertices are treated.
enum class BoundaryMode {
    fixed,    ///< every boundary vertex is held (Mesquite's usual setting)
    surface,  ///< boundary vertices slide on a surface: the given one, or the mesh's own boundary
    free,     ///< boundary vertices move like interior ones (only sensible with targets or tests)
};

struct ConstraintOptions {
    BoundaryMode boundary = BoundaryMode::fixed;
    /// With BoundaryMode::surface: the surface to slide on; nullptr means the mesh's own boundary
    /// quads as they are now (TriangleSurface::from_boundary). Must outlive the constraints.
    const TriangleSurface* surface = nullptr;
    /// With BoundaryMode::surface: boundary edges whose two boundary faces meet at a dihedral
    /// angle sharper than this (degrees away from flat) are feature edges. A vertex on exactly
    /// two feature edges slides along them; on one or more than two it is a fixed corner.
    /// 0 disables features (every boundary vertex slides on the surface).
    double feature_angle_degrees = 35.0;
    /// Vertices to hold, in addition to the boundary rule. Out-of-range or deleted handles are an
    /// error.
    std::vector<Vertex> fixed;
    /// Also hold vertices whose vertex property of this name is nonzero (uint8, int or double), as
    /// Mesquite's VTK reader does with the point data `fixed`. Empty disables.
    std::string fixed_property = "fixed";
};

/// Roles for every vertex slot of a mesh, plus what surface and curve vertices project onto.
class VertexConstraints {
public:
    VertexRole role(Vertex v) const { return roles_[static_cast<std::size_t>(v.idx())]; }
    std::span<const VertexRole> roles() const { return roles_; }
    /// Counts by role (live vertices only).
    std::size_t count(VertexRole r) const;

    /// The position nearest to p that vertex v may take: p itself when free, its place when
    /// make_constraints ran when fixed (fixed vertices never move, so that is its current place;
    /// also for a vertex made fixed later by set_role), the closest surface point, or the closest
    /// point of its curve. `tangent_normal` receives the unit surface normal (surface; zero on a
    /// degenerate triangle), the unit curve tangent (curve, either sign) or zero (free, fixed).
    /// Throws std::invalid_argument for a slot out of range. Cost O(1) (free, fixed), one
    /// closest-point query (surface), or linear in the vertex's few segments (curve). A surface
    /// vertex's query starts from the triangle of its last one (TriangleSurface::closest with a
    /// hint): an optimiser's steps move a vertex little, and the search then visits a few tree
    /// nodes. Safe to call from several threads for different vertices (and for the same one:
    /// the hint is only a hint, though which of two equally close triangles names the normal may
    /// then depend on the order).
    Vec3 project(Vertex v, const Vec3& p, Vec3* tangent_normal = nullptr) const;

    const TriangleSurface* surface() const { return surface_; }

    /// Overrides one vertex's role (for tests and callers with their own rules). A curve role
    /// needs segments: pass them; they are copied (and ignored for other roles). Throws
    /// std::invalid_argument for a vertex that was not live when the constraints were made, a
    /// curve role without segments, or a surface role when surface() is nullptr.
    void set_role(Vertex v, VertexRole r, std::span<const std::array<Vec3, 2>> curve_segments = {});
    /// Tethers every surface vertex to where it is now by a spring that starts to pull once the
    /// vertex has moved more than `free_radius` h from there: the L-BFGS optimiser adds
    /// weight (|x - anchor| / h - free_radius)^2 per such vertex to its objective (h the mean edge
    /// length; a term of the mean counts 1), so sliding improves shapes without letting whole
    /// regions drift along the surface, off tips and thin protrusions. Weight 0 removes the
    /// tether; free_radius 0 makes it an ordinary spring. The trust-region solver ignores it.
    /// Throws std::invalid_argument for a negative weight or radius or a mesh of another size.
    void tether_surface_vertices(const HexMesh& mesh, double weight, double free_radius = 0.0);
    /// The tether: its weight (0: none), free radius (in mean edge lengths) and a vertex's anchor.
    double tether_weight() const { return tether_weight_; }
    double tether_free_radius() const { return tether_free_radius_; }

    /// Keeps `quads` covering the surface while sliding: the faces of the mesh that stand for the
    /// surface (its boundary, or the interface of two materials), oriented with their right-hand
    /// normal pointing out of the solid. When the L-BFGS optimiser starts, every sample of the
    /// surface (its vertices, its triangle centres, and points at most the mean edge length h apart
    /// along its sharp edges, where the triangles' normals bend by more than 35 degrees, facing out
    /// along the edge's bisector) is tied to the closest point of these quads that faces it, and a
    /// term weight * (a / h^2) * (|n . (p - s)| / h - tolerance)^2 joins the objective once that
    /// point p leaves the sample's tangent plane by more than `tolerance` h (s the sample, n the
    /// surface normal there, a its share of the surface's area, h the mean edge
    /// length). Sliding along flat parts costs nothing up to the reach below; sliding off a tip, an
    /// ear or the crest of a thin part — what a closest-point projection lets drift — does. A second
    /// term of the same weight, weight * (a / h^2) * (|p - s| / h - reach)^2, joins once p is
    /// farther than `reach` h from the sample itself, if the sample lay outside the quads when tied
    /// (in front of the triangle holding p: the mesh receded from it): at a tip the quads can
    /// slide sideways in the tip's tangent plane for free and leave the tip uncovered (the
    /// two-sided Hausdorff distance is point to point); a sample inside lies on a gap or tunnel the
    /// hexes closed over, which pulling would only squeeze. The ties are made afresh at each start
    /// from the positions then. Weight 0 turns it off. The trust-region solver ignores it. Throws
    /// std::invalid_argument for a negative weight or tolerance, a reach <= 0 (+infinity: no
    /// second term), a quad vertex that is not live, or no surface.
    void cover_surface(const HexMesh& mesh, std::vector<std::array<Vertex, 4>> quads, double weight, double tolerance,
                       double reach = std::numeric_limits<double>::infinity());
    const std::vector<std::array<Vertex, 4>>& coverage_quads() const { return coverage_quads_; }
    double coverage_weight() const { return coverage_weight_; }
    double coverage_tolerance() const { return coverage_tolerance_; }
    double coverage_reach() const { return coverage_reach_; }
    /// Keeps the coverage ties on a free vertex: a surface vertex let off the surface to untangle,
    /// for quality or to reach a tip stays tied to the samples its quads cover, and is tied itself
    /// to its closest surface point by the same plane term (other free vertices are never tied).
    /// set_role clears it. The trust-region solver ignores ties, so there
    /// such a vertex is simply free. Throws std::invalid_argument for a vertex that was not live.
    void keep_covering(Vertex v);
    bool keeps_covering(Vertex v) const {
        return v.is_valid() && static_cast<std::size_t>(v.idx()) < keep_covering_.size() && keep_covering_[static_cast<std::size_t>(v.idx())] != 0;
    }
    const Vec3& anchor(Vertex v) const { return anchors_[static_cast<std::size_t>(v.idx())]; }

private:
    friend Result<VertexConstraints> make_constraints(const HexMesh&, const ConstraintOptions&);
    std::vector<VertexRole> roles_;
    const TriangleSurface* surface_ = nullptr;
    std::shared_ptr<const TriangleSurface> own_surface_;  // the mesh's boundary when none is given
    // Curve vertices: segments of their feature curve near them (CSR by vertex slot).
    std::vector<std::int32_t> curve_start_;
    std::vector<std::array<Vec3, 2>> curve_segments_;
    std::vector<std::int32_t> curve_of_vertex_;  // slot -> row in curve_start_, or -1
    std::vector<std::uint8_t> live_;             // slot -> 1 if the vertex was live
    std::array<std::size_t, 4> counts_{};        // live vertices by role
    std::vector<Vec3> fixed_positions_;          // slot -> position when the constraints were made
    std::vector<Vec3> anchors_;                  // slot -> tether point of a surface vertex
    double tether_weight_ = 0.0;
    double tether_free_radius_ = 0.0;
    std::vector<std::array<Vertex, 4>> coverage_quads_;
    double coverage_weight_ = 0.0;
    double coverage_tolerance_ = 0.0;
    double coverage_reach_ = std::numeric_limits<double>::infinity();
    std::vector<std::uint8_t> keep_covering_;  // slot -> 1: tied by the coverage terms even when free
    mutable std::vector<std::int32_t> hints_;  // slot -> triangle of its last surface projection, or -1 (atomic_ref access)
};

/// Roles from the options: interior vertices free; boundary vertices by `options.boundary`;
/// fixed lists and the fixed property on top. Cost O(V + F).
/// Errors (ErrorCode::invalid): a fixed vertex that is not live; BoundaryMode::surface when the
/// mesh has no boundary and no surface is given.
Result<VertexConstraints> make_constraints(const HexMesh& mesh, const ConstraintOptions& options = {});

}  // namespace hexsheet
