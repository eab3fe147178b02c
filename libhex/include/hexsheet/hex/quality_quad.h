// Quality metrics of a quadrilateral, numerically identical to Verdict 1.4.5
// (sandialabs/verdict, V_QuadMetric.cpp), the library behind CUBIT's and ParaView's numbers.
//
// Corners are in cyclic order 0-1-2-3 and may lie in 3D; edges are e0 = p1-p0, e1 = p2-p1,
// e2 = p3-p2, e3 = p0-p3. Every function is O(1) (a few dozen flops; quad_distortion a few
// hundred) and allocation-free, and none throws: degenerate input gives Verdict's sentinels.
//
// Conventions shared by all functions (they are Verdict's, kept on purpose):
// - Sentinels: +1e30 / -1e30 stand for "infinite" (VERDICT_DBL_MAX); degeneracy is tested
//   against 2.2204460492503131e-15 (VERDICT_DBL_MIN). Most results are clipped to
//   [-1e30, 1e30]; where that clip meets a NaN (0/0) the result is -1e30, not NaN.
// - Orientation: the corner "areas" are the corner cross products e_{i-1} x e_i projected on
//   the unit normal of (e0 - e2) x (e1 - e3), a normal taken from the element itself. A
//   clockwise quad therefore scores like its counter-clockwise mirror; only non-convex and
//   self-intersecting (bowtie) quads have negative corner areas.
// - Scaling: edge-ratio, aspect, radius-ratio, Frobenius, skew, taper, warpage, stretch, oddy,
//   scaled-Jacobian, shape and condition first divide the coordinates by the element's
//   bounding-box diagonal, so their thresholds are scale-free; the angle tests are not.
// - Collapsed quads: when corner 3 equals corner 2 exactly (and only then), Verdict hands
//   corners 0-1-2 to its triangle functions for jacobian, scaled_jacobian, condition, the
//   angles, equiangle_skew and distortion (shear follows scaled_jacobian). Other coincident
//   corners are treated as a (degenerate) quad.
//
// Ranges below are "acceptable / full" from the Verdict manual (2007) unless noted; the unit
// square gives the value after "unit:".
#pragma once

#include <hexsheet/hex/vec3.h>

#include <array>
#include <cstddef>
#include <string_view>

namespace hexsheet {

using QuadPoints = std::array<Vec3, 4>;

/// Area: mean of the four signed corner areas, i.e. the Jacobian at the centre. L^2,
/// full range [-1e30, 1e30], unit: 1.
double quad_area(const QuadPoints& p);

/// Minimum of the four signed corner areas (2 x triangle area for a collapsed quad). L^2,
/// acceptable [0, 1e30], unit: 1. Not scaled.
double quad_jacobian(const QuadPoints& p);

/// Minimum over corners of the corner area / (product of its two edge lengths), after bbox
/// scaling. Acceptable [0.3, 1], full [-1, 1] (1.0000000000000002 occurs by round-off), unit: 1.
/// Returns 0 (not a sentinel) if an edge is shorter than 2.2e-15 of the bbox diagonal.
double quad_scaled_jacobian(const QuadPoints& p);

/// Maximum over corners of the condition number (|e_i|^2 + |e_{i-1}|^2) / (2 area_i); 1e30 if
/// a corner area is below 2.2e-15 (so inverted and non-convex quads give 1e30).
/// Acceptable [1, 4], full [1, 1e30], unit: 1.
double quad_condition(const QuadPoints& p);

/// Minimum over corners of 2 area_i / (|e_i|^2 + |e_{i-1}|^2); 0 if that is below 2.2e-15 or
/// an edge is degenerate. Acceptable [0.3, 1], full [0, 1], unit: 1. No collapse special case.
double quad_shape(const QuadPoints& p);

/// quad_scaled_jacobian, or 0 when that is <= 2.2e-15. Acceptable [0.3, 1], full [0, 1].
double quad_shear(const QuadPoints& p);

/// Longest edge x perimeter / (sum of the corner areas) (= 4 x area). Acceptable [1, 1.3],
/// manual full range [1, 1e30]; a zero or negative area gives +/-1e30 (0/0 gives -1e30).
double quad_aspect_ratio(const QuadPoints& p);

/// Longest / shortest edge; 1e30 if the shortest (scaled) squared edge is below 2.2e-15.
/// Acceptable [1, 1.3], full [1, 1e30], unit: 1.
double quad_edge_ratio(const QuadPoints& p);

/// max(|X1|/|X2|, |X2|/|X1|) of the principal axes X1 = p1+p2-p0-p3, X2 = p2+p3-p0-p1;
/// 1e30 if an axis is degenerate. Acceptable [1, 1.3], full [1, 1e30], unit: 1.
double quad_max_edge_ratio(const QuadPoints& p);

/// sqrt(sum |e_i|^2 x max(edge, diagonal)^2) / (2 sqrt 2 min corner |cross|); 1e30 if a corner
/// cross product is degenerate. Acceptable [1, 1.3], full [1, 1e30], unit: 1 (0.99999999999999989).
double quad_radius_ratio(const QuadPoints& p);

/// Maximum over corners of the Frobenius aspect (|e_i|^2 + |e_{i+1}|^2) / (2 |e_i x e_{i+1}|);
/// 1e30 if a corner cross product is degenerate. Acceptable [1, 1.3], full [1, 1e30].
double quad_max_aspect_frobenius(const QuadPoints& p);

/// Mean of the four corner Frobenius aspects; same degeneracy rule. Acceptable [1, 1.3].
double quad_med_aspect_frobenius(const QuadPoints& p);

/// |cos| of the angle between the unit principal axes; 0 if an axis is degenerate.
/// Acceptable [0, 0.5], full [0, 1], unit: 0.
double quad_skew(const QuadPoints& p);

/// max((90 - min angle)/90, (max angle - 90)/90) from the quad's min/max angles (which use
/// the 360-degree convention for non-convex quads). Not in the manual; observed [-1, 2.48].
double quad_equiangle_skew(const QuadPoints& p);

/// |p0 + p2 - p1 - p3| / (shorter principal axis); 1e30 if that axis is degenerate.
/// Acceptable [0, 0.7], full [0, 1e30], unit: 0.
double quad_taper(const QuadPoints& p);

/// Cube of min(n0.n2, n1.n3) of the unit corner normals: 1 for a planar convex quad, smaller
/// when warped (the manual's "deviation from planarity" is 1 - this). Returns 2.2e-15 (not
/// 0) if a corner normal is degenerate. Full [-1, 1].
double quad_warpage(const QuadPoints& p);

/// sqrt 2 x shortest edge / longer diagonal; 1e30 if both diagonals are degenerate.
/// Acceptable [0.25, 1], full [0, 1e30], unit: 1.
double quad_stretch(const QuadPoints& p);

/// Maximum over corners of the Oddy measure ((g11-g22)^2 + 4 g12^2) / (2 det G) of the corner
/// metric tensor; 1e30 for a degenerate corner. Acceptable [0, 0.5], full [0, 1e30], unit: 0.
double quad_oddy(const QuadPoints& p);

/// Smallest interior angle in degrees; 360 if an edge is shorter than 2.2e-15 (unscaled).
/// Acceptable [45, 90], full [0, 360], unit: 90.
double quad_minimum_angle(const QuadPoints& p);

/// Largest interior angle in degrees, reported as 360 - angle when a corner area is negative;
/// 0 if an edge is shorter than 2.2e-15 (unscaled). Acceptable [90, 135], full [0, 360].
double quad_maximum_angle(const QuadPoints& p);

/// Verdict's shell distortion: the quad is thickened into a shell of thickness
/// 0.001 sqrt(area) along its nodal normals, and the result is 8 x the smallest shell Jacobian
/// over the 2x2 Gauss points and the corners / (area x thickness), i.e. min |J| / mean |J|.
/// A collapsed quad gives min signed corner cross product / triangle area instead.
/// Acceptable [0.5, 1], full [-1e30, 1e30], unit: 1. Not clipped: NaN for some degenerate
/// quads (Verdict returns the raw quotient). About 600 flops.
double quad_distortion(const QuadPoints& p);

/// min(A/Abar, Abar/A)^2 with A = quad_area and Abar = average_area; 0 if either is <= 2.2e-15
/// (so also for a non-positive or NaN average). Full [0, 1].
/// @param average_area the mean area of the mesh's quads (the "Abar" of the manual)
double quad_relative_size_squared(const QuadPoints& p, double average_area);

/// quad_shape x quad_relative_size_squared. Full [0, 1].
double quad_shape_and_size(const QuadPoints& p, double average_area);

/// quad_shear x quad_relative_size_squared. Full [0, 1].
double quad_shear_and_size(const QuadPoints& p, double average_area);

/// All quad metrics of one element, in the order of quad_metric_names.
struct QuadMetrics {
    double area = 0.0;
    double jacobian = 0.0;
    double scaled_jacobian = 0.0;
    double condition = 0.0;
    double shape = 0.0;
    double shear = 0.0;
    double aspect_ratio = 0.0;
    double edge_ratio = 0.0;
    double max_edge_ratio = 0.0;
    double radius_ratio = 0.0;
    double max_aspect_frobenius = 0.0;
    double med_aspect_frobenius = 0.0;
    double skew = 0.0;
    double equiangle_skew = 0.0;
    double taper = 0.0;
    double warpage = 0.0;
    double stretch = 0.0;
    double oddy = 0.0;
    double minimum_angle = 0.0;
    double maximum_angle = 0.0;
    double distortion = 0.0;
    double relative_size_squared = 0.0;
    double shape_and_size = 0.0;
    double shear_and_size = 0.0;
};

/// Every quad metric of p; identical to calling the single functions. Cost: the sum of theirs
/// (about 1500 flops).
/// @param average_area the mean quad area used by the three size metrics
QuadMetrics quad_metrics(const QuadPoints& p, double average_area);

/// Names of the QuadMetrics fields in declaration order (Verdict's names without "quad_").
inline constexpr std::array<std::string_view, 24> quad_metric_names = {
    "area",           "jacobian",       "scaled_jacobian",       "condition",
    "shape",          "shear",          "aspect_ratio",          "edge_ratio",
    "max_edge_ratio", "radius_ratio",   "max_aspect_frobenius",  "med_aspect_frobenius",
    "skew",           "equiangle_skew", "taper",                 "warpage",
    "stretch",        "oddy",           "minimum_angle",         "maximum_angle",
    "distortion",     "relative_size_squared", "shape_and_size", "shear_and_size",
};

/// The field of m named quad_metric_names[index].
/// @throws std::invalid_argument if index >= quad_metric_names.size()
double quad_metric_value(const QuadMetrics& m, std::size_t index);

}  // namespace hexsheet
