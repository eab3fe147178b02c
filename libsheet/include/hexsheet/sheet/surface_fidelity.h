// How faithfully a hex mesh reproduces a triangle surface: the volumes (exact for trilinear hexes
// and for the closed triangle surface) and the two-sided Hausdorff distance between the mesh's
// boundary and the surface, the numbers the surface -> hex pipeline reports (volume change, and
// the Hausdorff distance as a fraction of the surface's bounding-box diagonal).
//
// The Hausdorff distance is measured by sampling, so the reported value is a lower bound of the
// true one. Each reported maximum comes with a certified upper bound (`*_bound`), the largest over
// the sampling cells (the sub-patches and sub-triangles between neighbouring samples) of the
// smaller of two bounds on the distance over the cell: the largest distance at its corners plus
// how far a point of the cell can be from all its corners (a distance function is 1-Lipschitz),
// and the largest distance of its corners to the closest triangle of one of them (the cell lies in
// the convex hull of its corners, and the distance to one triangle is convex). The distance to the
// mesh also adds how far the triangulated query surface can be from the bilinear quads. The true
// value lies in [value, bound] up to the rounding of the closest-point queries.
#pragma once

#include <span>

#include "hexsheet/hex/mesh.h"
#include "hexsheet/hex/vec3.h"
#include "hexsheet/opt/triangle_surface.h"

namespace hexsheet {

/// The exact signed volume of the trilinear hex c (VTK corner order): the integral of det J over
/// the parameter cube by 2x2x2 Gauss quadrature, which is exact because det J of a trilinear map
/// has degree <= 2 in each parameter. Negative for an inverted (mirrored) hex; a tangled hex gets
/// its positive and negative parts summed.
/// @param[in] c  a live cell (throws std::invalid_argument otherwise). Cost: constant.
double hex_volume(const HexMesh& mesh, Cell c);

/// The sum of hex_volume over `cells` (all live cells when `cells` is empty). Duplicates count
/// as often as they appear. Throws std::invalid_argument for a cell that is not live.
/// Cost: linear in the cells.
double hex_mesh_volume(const HexMesh& mesh, std::span<const Cell> cells = {});

/// The volume enclosed by a closed triangle surface: the sum of the signed tetrahedra of its
/// triangles with a reference point (the centre of the bounding box, which keeps the rounding
/// small far from the origin; a closed surface's sum does not depend on it). Positive when the
/// triangles are counter-clockwise seen from outside, negative if the surface is inside out. For
/// a surface with holes the value depends on the reference point and means little.
/// Cost: linear in the triangles.
double enclosed_volume(const TriangleSurface& surface);

struct SurfaceFidelityOptions {
    /// Sampling density: each edge of a quad or a triangle is split into samples_per_edge + 1
    /// intervals, so a boundary quad gets (samples_per_edge + 2)^2 samples on a regular grid of
    /// its parameter square, and a surface triangle (samples_per_edge + 2)(samples_per_edge + 3)/2
    /// on a regular barycentric grid (corners, samples_per_edge per edge, the rest inside).
    /// >= 0; 3 gives 25 per quad and 15 per triangle.
    int samples_per_edge = 3;
    /// Worker threads (TBB); 0 uses all. The result does not depend on it.
    int threads = 0;
};

struct SurfaceFidelity {
    double surface_volume = 0;  ///< enclosed_volume(surface); negative if the surface is inside out
    double mesh_volume = 0;     ///< hex_mesh_volume of the solid (signed: inverted hexes subtract)
    /// (mesh_volume - surface_volume) / surface_volume, a fraction; NaN if surface_volume is 0.
    double volume_change = 0;

    /// Max over samples of the solid's boundary quads (bilinear patches, sampled exactly) of the
    /// distance to the surface.
    double mesh_to_surface = 0;
    /// Max over samples of the surface's triangles of the distance to the solid's boundary (as
    /// four triangles per quad around its bilinear centre; see `quad_fan_deviation`).
    double surface_to_mesh = 0;
    double hausdorff = 0;  ///< max(mesh_to_surface, surface_to_mesh)
    double diagonal = 0;   ///< the surface's bounding-box diagonal
    double hausdorff_relative() const { return hausdorff / diagonal; }

    /// Certified upper bounds of the true one-sided and two-sided distances (see the file
    /// comment): true mesh_to_surface <= mesh_to_surface_bound, and so on.
    double mesh_to_surface_bound = 0;
    double surface_to_mesh_bound = 0;
    double hausdorff_bound = 0;
    double hausdorff_bound_relative() const { return hausdorff_bound / diagonal; }
    /// How far the four-triangle fans used as the query surface can be from the bilinear quads:
    /// max over quads of |p0 - p1 + p2 - p3| / 16 (0 for planar parallelograms, second order in the
    /// mesh size on a smooth surface). Included in surface_to_mesh_bound.
    double quad_fan_deviation = 0;

    /// Area-weighted means of the sampled distances (trapezoidal weights on each quad's grid,
    /// times the bilinear area element; the linear-element weights on each triangle's grid).
    double mean_mesh_to_surface = 0;
    double mean_surface_to_mesh = 0;

    /// Where the maxima were sampled (on the mesh's boundary, and on the surface).
    Vec3 mesh_to_surface_at;
    Vec3 surface_to_mesh_at;

    std::size_t boundary_quads = 0;   ///< quads of hex_set_boundary(solid)
    std::size_t mesh_samples = 0;     ///< samples on those quads (shared corners counted per quad)
    std::size_t surface_samples = 0;  ///< samples on the surface's triangles (likewise)
};

/// Measures the boundary of `solid` (hex_set_boundary; all live cells when empty) against
/// `surface`: the volumes and the sampled two-sided Hausdorff distance with its upper bound.
/// The boundary may be non-manifold (every boundary quad is measured); it should be closed for
/// the volume comparison to mean anything.
///
/// Mesh -> surface: each boundary quad is sampled as its bilinear patch on a regular grid of its
/// parameter square and each sample queried against `surface`. Surface -> mesh: each triangle is
/// sampled on a regular barycentric grid and queried against the boundary quads, each split along
/// both diagonals into four triangles around its bilinear centre (the mean of its corners), which
/// keeps the error of a warped quad second order (at most |p0 - p1 + p2 - p3| / 16) rather than
/// the first-order error of a split along one diagonal.
///
/// @param[in] mesh     the hex mesh; positions of the solid's boundary must be finite
/// @param[in] solid    live cells (duplicates ignored); empty for all live cells
/// @param[in] surface  the reference surface, ideally closed and outward-oriented
/// Throws std::invalid_argument for a cell that is not live, a solid without boundary quads
/// (an empty mesh), a non-finite boundary position or samples_per_edge < 0.
/// Cost: building a search tree over 4 triangles per boundary quad, then
/// O((Q (k+2)^2 + T (k+2)(k+3)/2) log) closest-point queries for Q boundary quads, T surface
/// triangles and k = samples_per_edge, run in parallel; plus linear in the solid for the volume.
SurfaceFidelity measure_surface_fidelity(const HexMesh& mesh, std::span<const Cell> solid, const TriangleSurface& surface,
                                         const SurfaceFidelityOptions& options = {});

}  // namespace hexsheet
