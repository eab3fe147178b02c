// Quality metrics of a trilinear hexahedron (HEX8), numerically identical to Verdict 1.4.5
// (sandialabs/verdict, V_HexMetric.cpp), the library behind CUBIT's and ParaView's numbers.
//
// Corner order is VTK/Exodus:
//
//          7 ---------- 6
//         /|           /|        bottom face 0-1-2-3 is counter-clockwise seen from above
//        / |          / |        (from the side of 4-5-6-7), 4-7 lie above 0-3.
//       4 ---------- 5  |
//       |  3 --------|- 2        zeta
//       | /          | /          |  eta
//       |/           |/           | /
//       0 ---------- 1            |/___ xi
//
// Every function is O(1), allocation-free, has no virtual calls and never throws: degenerate
// input gives Verdict's sentinels. Costs below are rough single-core figures.
//
// Conventions shared by all functions (they are Verdict's, kept on purpose):
// - Sentinels: +1e30 / -1e30 stand for "infinite" (VERDICT_DBL_MAX); degeneracy is tested
//   against 2.2204460492503131e-15 (VERDICT_DBL_MIN). Most results are clipped to
//   [-1e30, 1e30]; where that clip meets a NaN (0/0) the result is usually -1e30, not NaN.
// - Sample points: a "corner" sample at node k uses the three edge vectors from k to its
//   neighbours, in the order 0:(1,3,4) 1:(2,0,5) 2:(3,1,6) 3:(0,2,7) 4:(7,5,0) 5:(4,6,1)
//   6:(5,7,2) 7:(6,4,3), so that a positively oriented hex has positive corner determinants.
//   The "centre" sample uses the principal axes X1 = sum of the four xi-edges, X2 (eta),
//   X3 (zeta), i.e. 4x the Jacobian columns at the centre.
// - Scaling: scaled_jacobian, condition / max_aspect_frobenius, med_aspect_frobenius, shape,
//   shear, edge_ratio, max_edge_ratio, skew, taper, stretch and diagonal first move the centroid
//   of the 8 nodes to the origin and divide by the length of the axis-aligned bounding-box
//   diagonal, so their degeneracy thresholds are scale-free. volume, jacobian,
//   nodal_jacobian_ratio, oddy, equiangle_skew, dimension, distortion, timestep and the size
//   metrics are not scaled (a perfect cube of edge 1e-6 has oddy 1e30 and
//   nodal_jacobian_ratio -1e30, as in Verdict).
// - Where Verdict's code differs from its 2007 manual, the code wins (volume is the 24-tet /
//   exact trilinear volume; edge_ratio takes its maximum over six edges only; shape, shear
//   and the Frobenius metrics use the 8 corners, not the centre).
//
// Exactness: each function repeats Verdict's floating-point operations in Verdict's order, so
// with IEEE double arithmetic and no FMA contraction (the x86-64 default without -march) the
// results agree bit for bit; with contraction they agree to about 1e-15 relative. hex_metrics
// returns bit-identical values to the single functions.
//
// Ranges are "acceptable / full" from the Verdict manual (2007) unless noted; the unit cube
// gives the value after "unit:".
#pragma once

#include <hexsheet/hex/vec3.h>

#include <array>
#include <cstddef>
#include <string_view>

namespace hexsheet {

/// The 8 corners of a hexahedron in VTK/Exodus HEX8 order (see the diagram above).
using HexPoints = std::array<Vec3, 8>;

/// Material used by hex_timestep. The defaults (density 1, Poisson's ratio 0.25, Young's
/// modulus 1) are the ones the Verdict reference values were generated with.
struct HexMaterial {
    double density = 1.0;
    double poissons_ratio = 0.25;
    double youngs_modulus = 1.0;
};

/// Signed volume: sum of 24 tets through the face centroids and the centroid, which equals the
/// exact trilinear volume (not det(X1,X2,X3)/64 as the manual says). Negative for mirror order.
/// L^3, full [-1e30, 1e30], unit: 0.99999999999999956 (round-off). Cost ~0.05 us.
double hex_volume(const HexPoints& p);

/// Minimum of det(X1,X2,X3)/64 and the 8 corner determinants. Not scaled. L^3,
/// acceptable [0, 1e30], full [-1e30, 1e30], unit: 1.
double hex_jacobian(const HexPoints& p);

/// Minimum over the 9 samples (centre, corners 0..7) of det(a,b,c)/(|a||b||c|), each sample
/// normalised by its own three vectors, after bbox scaling. Acceptable [0.5, 1], full
/// [-1, 1e30]; 1.0000000000000002 occurs (no clamp to 1); a mirrored cube gives -1.
/// Returns +1e30 at once if any sample vector has squared length <= 2.2e-15 (after scaling),
/// even when an earlier sample was negative. Unit: 1.
double hex_scaled_jacobian(const HexPoints& p);

/// min / max of the 8 nodal Jacobian determinants, computed from the absolute coordinates
/// (Verdict's hex_nodal_jacobians formula, so far from the origin it loses digits exactly as
/// Verdict does). -1e30 if the maximum is <= 2.2e-15 (unscaled). Full [-1e30, 1], unit: 1.
double hex_nodal_jacobian_ratio(const HexPoints& p);

/// Same as hex_max_aspect_frobenius (Verdict keeps it for backward compatibility).
double hex_condition(const HexPoints& p);

/// Minimum over the 8 corners of 3 det^(2/3) / (|a|^2 + |b|^2 + |c|^2), after bbox scaling;
/// 0 as soon as a corner determinant is <= 2.2e-15 (so every inverted hex gives 0).
/// Acceptable [0.3, 1], full [0, 1], unit: 1. Cost: 8 pow calls.
double hex_shape(const HexPoints& p);

/// Minimum over the 8 corners of det / (|a||b||c|), after bbox scaling; 0 if a corner has a
/// squared edge length <= 2.2e-15 or a determinant < 2.2e-15. Acceptable [0.3, 1], full
/// [0, 1], unit: 1.
double hex_shear(const HexPoints& p);

/// sqrt(max / min squared edge length), where the minimum is over all 12 edges but the maximum
/// only over edges 0-1, 1-2, 2-3, 3-0, 4-5, 5-6 (Verdict's code; a 1x1x10 box gives 1).
/// 1e30 if the minimum squared edge is < 2.2e-15 after bbox scaling. Full [1, 1e30], unit: 1.
double hex_edge_ratio(const HexPoints& p);

/// Maximum ratio of the lengths of two principal axes X1, X2, X3 (bbox-scaled); 1e30 if the
/// shorter one is < 2.2e-15. Acceptable [1, 1.3], full [1, 1e30], unit: 1.
double hex_max_edge_ratio(const HexPoints& p);

/// Maximum over the 8 corners of |A| |adj A| / (3 det A) (Frobenius condition number), after
/// bbox scaling; 1e30 if a corner determinant is <= 2.2e-15, so inverted hexes give 1e30.
/// Acceptable [1, 3], full [1, 1e30], unit: 1.
double hex_max_aspect_frobenius(const HexPoints& p);

/// Sum of the 8 corner Frobenius condition numbers / 24 (mean of the 8 normalised values);
/// 1e30 under the same conditions as hex_max_aspect_frobenius. Acceptable [1, 3], unit: 1.
double hex_med_aspect_frobenius(const HexPoints& p);

/// Maximum over the centre and the 8 corners of the Oddy measure
/// (|G|^2 - |J|^4 / 3) / det^(4/3), G = J^T J. Not scaled: a sample with det <= 2.2e-15 gives
/// 1e30 (so tiny and inverted hexes give 1e30). Acceptable [0, 0.5], full [0, 1e30], unit: 0.
/// Cost: 9 pow calls.
double hex_oddy(const HexPoints& p);

/// Maximum |cos| of the angles between the normalised principal axes (bbox-scaled); 1e30 if an
/// axis is shorter than 2.2e-15. Acceptable [0, 0.5], full [0, 1e30], unit: 0.
double hex_skew(const HexPoints& p);

/// max((max face angle - 90) / 90, (90 - min face angle) / 90) over the 6 faces, angles in
/// degrees from Verdict's quad angle routine (a face with negative corner areas reports
/// 360 - its largest angle; a face with an edge <= 2.2e-15 is skipped; a face whose corner 3
/// equals corner 2 is measured as a triangle). Not scaled. Observed range [0, 2], unit: 0.
double hex_equiangle_skew(const HexPoints& p);

/// Maximum over the three principal planes of |X_ij| / min(|X_i|, |X_j|), where X_ij are the
/// cross-derivative vectors (bbox-scaled); 1e30 if that minimum is < 2.2e-15.
/// Acceptable [0, 0.5], full [0, 1e30], unit: 0.
double hex_taper(const HexPoints& p);

/// sqrt(3) * shortest edge / longest diagonal (bbox-scaled); 1e30 if the diagonal is
/// < 2.2e-15. Acceptable [0.25, 1], full [0, 1e30], unit: 1.
double hex_stretch(const HexPoints& p);

/// Shortest / longest of the 4 body diagonals (bbox-scaled); 1e30 if the longest is
/// < 2.2e-15. Acceptable [0.65, 1], full [0, 1e30], unit: 1.
double hex_diagonal(const HexPoints& p);

/// Pronto's characteristic length V / (2 |grad V|) (the Flanagan-Belytschko B-matrix form).
/// Not scaled, NaN for an all-zero gradient (0/0). L^1, unit: sqrt(3)/3.
double hex_dimension(const HexPoints& p);

/// 8 * minimum det J (2x2x2 Gauss points and the 8 nodes) / Gauss volume; 1e30 when that is
/// NaN (0/0). Positive for fully inverted hexes (both terms negative). Not scaled.
/// Acceptable [0.5, 1], full [-1e30, 1e30], unit: 1. Cost ~0.15 us (16 Jacobians).
double hex_distortion(const HexPoints& p);

/// Stable explicit time step: hex_dimension / sqrt(M / density) with the P-wave modulus
/// M = E (1 - nu) / ((1 - 2 nu)(1 + nu)). NaN where hex_dimension is NaN.
double hex_timestep(const HexPoints& p, const HexMaterial& material = {});

/// min(D, 1/D)^2 with D = (sum of the 8 corner determinants) / (8 * average_volume); 0 if that
/// sum is <= 2.2e-15 or average_volume is 0; -1e30 for a negative average_volume (Verdict
/// takes a NaN cube root there). Not scaled. Full [0, 1].
/// @param average_volume  the mean (signed) hex volume of the mesh, Verdict's "hex size".
double hex_relative_size_squared(const HexPoints& p, double average_volume);

/// hex_relative_size_squared * hex_shape. Acceptable [0.2, 1], full [0, 1].
double hex_shape_and_size(const HexPoints& p, double average_volume);

/// hex_relative_size_squared * hex_shear. Acceptable [0.2, 1], full [0, 1].
double hex_shear_and_size(const HexPoints& p, double average_volume);

/// All metrics of one hex, in the column order of the Verdict reference CSV.
struct HexMetrics {
    double volume;
    double jacobian;
    double scaled_jacobian;
    double nodal_jacobian_ratio;
    double condition;
    double shape;
    double shear;
    double edge_ratio;
    double max_edge_ratio;
    double max_aspect_frobenius;
    double med_aspect_frobenius;
    double oddy;
    double skew;
    double equiangle_skew;
    double taper;
    double stretch;
    double diagonal;
    double dimension;
    double distortion;
    double timestep;
    double relative_size_squared;
    double shape_and_size;
    double shear_and_size;
};

/// Computes every metric at once, sharing the bbox scaling, edge vectors, corner Jacobians and
/// principal axes between them. Bit-identical to calling the single functions.
/// Cost: about 1.1 us per hex at -O2 on one (shared, loaded) core of the development VM, i.e.
/// roughly 1M hexes per second; the 16 distortion Jacobians, the face angles, pow and the
/// gradient of hex_dimension dominate.
/// @param p               the 8 corners, HEX8 order
/// @param average_volume  the mean hex volume, for the size metrics
/// @param material        material for hex_timestep
HexMetrics hex_metrics(const HexPoints& p, double average_volume, const HexMaterial& material = {});

/// Names of the HexMetrics fields, in field order (Verdict's names without `v_hex_`), e.g. for
/// CSV headers.
inline constexpr std::array<std::string_view, 23> hex_metric_names = {
    "volume",
    "jacobian",
    "scaled_jacobian",
    "nodal_jacobian_ratio",
    "condition",
    "shape",
    "shear",
    "edge_ratio",
    "max_edge_ratio",
    "max_aspect_frobenius",
    "med_aspect_frobenius",
    "oddy",
    "skew",
    "equiangle_skew",
    "taper",
    "stretch",
    "diagonal",
    "dimension",
    "distortion",
    "timestep",
    "relative_size_squared",
    "shape_and_size",
    "shear_and_size",
};

/// The field of m named hex_metric_names[index].
/// @throws std::invalid_argument if index >= hex_metric_names.size()
double hex_metric_value(const HexMetrics& m, std::size_t index);

}  // namespace hexsheet
