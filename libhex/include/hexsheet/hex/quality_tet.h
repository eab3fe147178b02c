// Quality metrics of a linear tetrahedron, numerically identical to Verdict 1.4.5
// (sandialabs/verdict, V_TetMetric.cpp), the library behind CUBIT's and ParaView's numbers.
//
// Corners 0-1-2-3 are positively oriented when (p1-p0) x (p2-p0) . (p3-p0) > 0, i.e. seen
// from p3, the face 0-1-2 runs counter-clockwise. Every function is O(1) (tens to a few hundred flops), allocation-free and
// never throws: degenerate input gives Verdict's sentinels.
//
// Conventions shared by all functions (they are Verdict's, kept on purpose):
// - Sentinels: +1e30 / -1e30 stand for "infinite" (VERDICT_DBL_MAX); degeneracy is tested
//   against 2.2204460492503131e-15 (VERDICT_DBL_MIN). Functions marked "fix_range" map NaN and
//   +inf to +1e30 and -inf to -1e30; the others return the raw value (possibly NaN).
// - Scaling: scaled_jacobian, condition, shape, mean_ratio, aspect_ratio, aspect_frobenius,
//   aspect_gamma, radius_ratio and edge_ratio first divide the edge vectors by the length of
//   the bounding-box diagonal, so their degeneracy tests are scale-free. The others
//   (minimum_angle, collapse_ratio, inradius, the skews, ...) work on raw coordinates.
// - Sign: volume, jacobian, scaled_jacobian, condition, mean_ratio, collapse_ratio, inradius
//   and normalized_inradius are signed (negative for inverted tets); shape is 0 for them.
//
// Ranges below are "acceptable / full" from the Verdict manual (2007) where it has them; the
// regular tet gives the value after "regular:".
#pragma once

#include <hexsheet/hex/vec3.h>

#include <array>
#include <cstddef>
#include <string_view>

namespace hexsheet {

using TetPoints = std::array<Vec3, 4>;

/// Signed volume (p1-p0) x (p2-p0) . (p3-p0) / 6. L^3; regular (edge 1): sqrt(2)/12.
double tet_volume(const TetPoints& p);

/// Signed Jacobian determinant (6 x volume). L^3, acceptable [0, 1e30]; regular: sqrt(2)/2.
double tet_jacobian(const TetPoints& p);

/// sqrt 2 x Jacobian / (the largest, over the corners, product of the three incident edge
/// lengths), the denominator raised to |Jacobian| if smaller, so |q| <= sqrt 2; bbox-scaled.
/// +1e30 only if that product is below 2.2e-15 (e.g. all points coincident); two coincident
/// points give 0. Acceptable [0.5, 1], normal [-1, 1]; regular: 1; mirrored regular: -1.
double tet_scaled_jacobian(const TetPoints& p);

/// Condition number |W| |W^-1| / 3 of the Jacobian relative to the regular tet; signed
/// (negative when inverted), 1e30 if |det| <= 2.2e-15 after bbox scaling.
/// Acceptable [1, 3], full [1, 1e30]; regular: 1.
double tet_condition(const TetPoints& p);

/// 3 (sqrt 2 J)^(2/3) / (1.5 sum |e|^2 - sum e_i.e_j) (= 1 / condition for the regular
/// reference); 0 for inverted or degenerate tets. Acceptable [0.3, 1], full [0, 1]; regular: 1.
double tet_shape(const TetPoints& p);

/// Signed mean ratio 6 sqrt 2 V / (mean squared edge length)^(3/2), bbox-scaled; 0 if
/// |V| < 2.2e-15 after scaling. Full [-1, 1]; regular: 1. (Not in the 2007 manual.)
double tet_mean_ratio(const TetPoints& p);

/// Longest edge / (2 sqrt 6 x inradius), computed as sqrt6/12 x hmax x (sum of the four face
/// cross-product norms) / |det|; 1e30 if |det| < 2.2e-15 after scaling; fix_range.
/// Acceptable [1, 3], full [1, 1e30]; regular: 1.
double tet_aspect_ratio(const TetPoints& p);

/// Frobenius aspect (condition number relative to the regular tet, unsigned via (det^2)^(1/3));
/// 1e30 if the denominator is below 2.2e-15 after scaling; fix_range.
/// Acceptable [1, 1.3], full [1, 1e30]; regular: 1.
double tet_aspect_frobenius(const TetPoints& p);

/// srms^3 / (6 sqrt 2 |V|) with srms the root-mean-square edge length; 1e30 if |V| < 2.2e-15
/// after scaling. Acceptable [1, 3], full [1, 1e30]; regular: 1.
double tet_aspect_gamma(const TetPoints& p);

/// Circumradius / (3 x inradius); 1e30 if |V| < 2.2e-15 after scaling; fix_range. Unlike
/// Verdict's aspect_beta it does not reject inverted tets. Acceptable [1, 3]; regular: 1.
double tet_radius_ratio(const TetPoints& p);

/// Longest / shortest edge; 1e30 if the shortest squared (scaled) edge is below 2.2e-15;
/// fix_range. Acceptable [1, 3], full [1, 1e30]; regular: 1.
double tet_edge_ratio(const TetPoints& p);

/// Smallest dihedral angle in degrees (non-oriented); fix_range, so degenerate faces (NaN)
/// give 1e30. Acceptable [40, 70.53], full [0, 360]; regular: acos(1/3) = 70.5288 degrees.
double tet_minimum_angle(const TetPoints& p);

/// Minimum over the four vertex/opposite-face pairs of the signed height / (the longest edge
/// of that face, as Verdict selects it); fix_range. Acceptable [0.1, 1e30]; regular: sqrt(6)/3.
/// Verdict's "longest edge" of face 0-1-2 compares edges 1-3, 0-1 and 0-2 (kept as is).
double tet_collapse_ratio(const TetPoints& p);

/// Always 1 for a linear tet (Verdict's distortion only differs for quadratic tets).
double tet_distortion(const TetPoints& p);

/// Signed inradius 3 V / (total face area). L^1; NaN when all faces are degenerate (0/0).
double tet_inradius(const TetPoints& p);

/// Verdict's normalized inradius: the tet is refined into 12 sub-tets through its edge midpoints
/// and their centroid; min(6 x min inradius of the 4 corner sub-tets, 3 (1 + sqrt 3) x min
/// inradius of the 8 inner ones) / circumradius; fix_range. Regular: 1. About 600 flops.
double tet_normalized_inradius(const TetPoints& p);

/// Largest of the dihedral skews (max-theta)/(180-theta), (theta-min)/theta (theta = 70.53
/// degrees) and the face-angle skews (max-60)/120, (60-min)/60. Range [0, 1]; regular: ~0.
double tet_equiangle_skew(const TetPoints& p);

/// (V_opt - V) / V_opt, V_opt the volume of the regular tet with the same circumradius;
/// fix_range. Range [0, 1] for valid tets (larger when inverted); regular: ~0.
double tet_equivolume_skew(const TetPoints& p);

/// Largest over the faces of 1 - cos(angle between the face area vector and the vector from
/// the centroid to the face centre). Range [0, 2]; regular: 0.
double tet_squish_index(const TetPoints& p);

/// Explicit-dynamics stable time step 2 x inradius / sqrt(M / density) with the P-wave modulus
/// M = E (1 - nu) / ((1 - 2 nu)(1 + nu)). The defaults (E = 1, nu = 0.25, density = 1,
/// M / density = 1.2) are the values the Verdict reference table was generated with.
/// Signed like the inradius; NaN for a fully degenerate tet.
double tet_timestep(const TetPoints& p, double density = 1.0, double poissons_ratio = 0.25,
                    double youngs_modulus = 1.0);

/// min(V/Vbar, Vbar/V)^2 with Vbar = average_volume (through Verdict's regular-tet weight
/// matrix); 0 if Vbar or V/Vbar is <= 2.2e-15. Full [0, 1].
/// @param average_volume the mean tet volume of the mesh
double tet_relative_size_squared(const TetPoints& p, double average_volume);

/// tet_shape x tet_relative_size_squared. Full [0, 1].
double tet_shape_and_size(const TetPoints& p, double average_volume);

/// All tet metrics of one element, in the order of tet_metric_names.
struct TetMetrics {
    double volume = 0.0;
    double jacobian = 0.0;
    double scaled_jacobian = 0.0;
    double condition = 0.0;
    double shape = 0.0;
    double mean_ratio = 0.0;
    double aspect_ratio = 0.0;
    double aspect_frobenius = 0.0;
    double aspect_gamma = 0.0;
    double radius_ratio = 0.0;
    double edge_ratio = 0.0;
    double minimum_angle = 0.0;
    double collapse_ratio = 0.0;
    double distortion = 0.0;
    double inradius = 0.0;
    double normalized_inradius = 0.0;
    double equiangle_skew = 0.0;
    double equivolume_skew = 0.0;
    double squish_index = 0.0;
    double timestep = 0.0;
    double relative_size_squared = 0.0;
    double shape_and_size = 0.0;
};

/// Every tet metric of p (timestep with the default material); identical to calling the single
/// functions. Cost: the sum of theirs (about 2000 flops).
/// @param average_volume the mean tet volume used by the two size metrics
TetMetrics tet_metrics(const TetPoints& p, double average_volume);

/// Names of the TetMetrics fields in declaration order (Verdict's names without "tet_").
inline constexpr std::array<std::string_view, 22> tet_metric_names = {
    "volume",         "jacobian",         "scaled_jacobian",  "condition",
    "shape",          "mean_ratio",       "aspect_ratio",     "aspect_frobenius",
    "aspect_gamma",   "radius_ratio",     "edge_ratio",       "minimum_angle",
    "collapse_ratio", "distortion",       "inradius",         "normalized_inradius",
    "equiangle_skew", "equivolume_skew",  "squish_index",     "timestep",
    "relative_size_squared", "shape_and_size",
};

/// The field of m named tet_metric_names[index].
/// @throws std::invalid_argument if index >= tet_metric_names.size()
double tet_metric_value(const TetMetrics& m, std::size_t index);

}  // namespace hexsheet
