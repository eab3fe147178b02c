// The ties that keep a mesh's surface quads covering the triangle surface they slide on (see
// VertexConstraints::cover_surface): one per sample of the surface, to the closest point of the
// quads that faces it.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "hexsheet/hex/mesh.h"
#include "hexsheet/opt/vertex_constraints.h"

namespace hexsheet::opt_detail {

/// A sample s of the surface with normal n, tied to the point sum_k weights[k] x(slots[k]) of a
/// quad's triangle.
struct PlaneTie {
    std::array<std::int32_t, 3> slots{};
    std::array<double, 3> weights{};
    Vec3 point;         ///< the sample
    Vec3 normal;        ///< the surface's unit normal at the sample
    double area = 0.0;  ///< the sample's share of the surface's area
    /// The sample lay outside the quads when tied (in front of the triangle holding its closest
    /// point): the mesh receded from it. Only such ties pull point to point (a sample inside the
    /// mesh lies on a part the hexes closed over, a gap or a tunnel, which pulling would only
    /// squeeze).
    bool outside = false;
};

/// An edge of the surface is sharp where its two triangles' normals bend by more than this (the
/// default feature angle of ConstraintOptions).
inline constexpr double sharp_edge_degrees = 35.0;

/// The samples of a surface, degenerate triangles left out: its triangle centres, its vertices
/// (area-weighted normals; a sixth of each of their triangles' areas; left out where those normals
/// cancel), and points along its sharp edges. A sharp edge is one shared by exactly two triangles
/// (by vertex index) whose normals bend by more than sharp_edge_degrees but are not folded flat
/// onto each other; along each one longer than `spacing` (not positive or not finite: none), points
/// at most `spacing` apart (at most 9,999 per edge) face out along the edge's bisector and share a
/// sixth of each of its two triangles' areas. A triangle's centre has the half of its area left: a
/// sixth less for each of its sharp edges sampled (no centre where all three are). So the areas
/// add up to the surface's but for the vertices left out. Sampling the edges keeps a CAD model's
/// flat faces from meeting the mesh only at their corners and centres (3torus at 30k:
/// docs/benchmarks.md).
struct SurfaceSamples {
    std::vector<Vec3> points, normals;
    std::vector<double> areas;
};
SurfaceSamples surface_samples(const TriangleSurface& surface, double spacing);

/// The ties of constraints.coverage_quads() at the mesh's current positions: every sample
/// (surface_samples) is tied to its closest point on the quads, if that point lies within `reach`
/// and on a triangle
/// whose normal faces the sample's (a sample on one side of a thin part is not tied to the other
/// side) and has no free vertex (one let off the surface to untangle is not pulled back to it)
/// unless that vertex keeps covering (VertexConstraints::keep_covering). Such a vertex, if on a
/// coverage quad, is also tied itself to its closest point of the surface (slots all its own,
/// weights 1, 0, 0; a quarter of its quads' areas), so it stays near the surface's tangent plane.
/// Empty when there are no coverage quads.
std::vector<PlaneTie> coverage_ties(const HexMesh& mesh, const VertexConstraints& constraints, const SurfaceSamples& samples, double reach,
                                    int threads);
/// The same with the samples of constraints.surface() at spacing 0 (empty without one).
std::vector<PlaneTie> coverage_ties(const HexMesh& mesh, const VertexConstraints& constraints, double reach, int threads);

}  // namespace hexsheet::opt_detail
