// Verdict-exact quadrilateral quality metrics; see quality_quad.h.
//
// The formulas, thresholds and the order of the floating-point operations follow Verdict 1.4.5
// (V_QuadMetric.cpp), written afresh. Where an expression looks roundabout (dividing corner
// areas by scale*scale instead of rescaling the points, clamping with fmin/fmax), it is
// because Verdict does it that way and the results must agree to the last few bits.
// Verdict's reference values come from a build without fused multiply-add; contracting a*b+c
// into an FMA changes the last bits and flips the degeneracy tests of near-flat elements. Keep
// every operation separately rounded even when the project is built with -march=native.
// (Placed before the includes so that it also covers the inline Vec3 operations.)
#if defined(__clang__)
#pragma clang fp contract(off)
#elif defined(__GNUC__)
#pragma GCC optimize("fp-contract=off")
#endif

#include <hexsheet/hex/quality_quad.h>

#include "quality_tri_detail.h"

#include <cmath>
#include <iterator>
#include <stdexcept>
#include <string>

namespace hexsheet {

namespace {

using namespace quality_detail;

bool is_collapsed(const QuadPoints& p) {
    // Verdict only recognises node 3 == node 2, compared exactly.
    return p[3].x == p[2].x && p[3].y == p[2].y && p[3].z == p[2].z;
}

std::array<Vec3, 4> quad_edges(const QuadPoints& p) {
    return {p[1] - p[0], p[2] - p[1], p[3] - p[2], p[0] - p[3]};
}

ElementScale quad_scale(const QuadPoints& p) {
    const Vec3 points[4] = {p[0], p[1], p[2], p[3]};
    return element_scale(points);
}

/// Edges divided by the bbox diagonal (Verdict's apply_elem_scaling_on_edges).
std::array<Vec3, 4> scaled_edges(const QuadPoints& p, double scale) {
    std::array<Vec3, 4> edges = quad_edges(p);
    for (Vec3& e : edges) {
        e /= scale;
    }
    return edges;
}

/// Points moved to the centroid and divided by the bbox diagonal (apply_elem_scaling_on_points).
std::array<Vec3, 4> scaled_points(const QuadPoints& p) {
    const ElementScale s = quad_scale(p);
    std::array<Vec3, 4> q = p;
    for (Vec3& v : q) {
        v -= s.center;
        v /= s.scale;
    }
    return q;
}

/// Corner cross products projected on the unit normal of the principal axes.
std::array<double, 4> signed_corner_areas(const QuadPoints& p) {
    const std::array<Vec3, 4> e = quad_edges(p);
    const Vec3 corner_normals[4] = {cross(e[3], e[0]), cross(e[0], e[1]), cross(e[1], e[2]),
                                    cross(e[2], e[3])};
    Vec3 center_normal = cross(e[0] - e[2], e[1] - e[3]);
    normalize(center_normal);
    return {dot(center_normal, corner_normals[0]), dot(center_normal, corner_normals[1]),
            dot(center_normal, corner_normals[2]), dot(center_normal, corner_normals[3])};
}

std::array<double, 4> scaled_corner_areas(const QuadPoints& p, double scale) {
    std::array<double, 4> areas = signed_corner_areas(p);
    const double scale2 = scale * scale;
    for (double& a : areas) {
        a /= scale2;
    }
    return areas;
}

/// The two principal axes X1 = q1+q2-q0-q3 and X2 = q2+q3-q0-q1 of (scaled) points q.
/// Verdict sums X1 in two different orders (quad_skew/quad_taper subtract q3 first,
/// quad_max_edge_ratio q0 first); subtract_q3_first selects which, to keep the last bits.
std::array<Vec3, 2> principal_axes(const std::array<Vec3, 4>& q, bool subtract_q3_first) {
    const Vec3 x1 = subtract_q3_first ? q[1] + q[2] - q[3] - q[0] : q[1] + q[2] - q[0] - q[3];
    return {x1, q[2] + q[3] - q[0] - q[1]};
}

/// Verdict's quad_normal: the average of two unit corner normals that agree in sense.
Vec3 quad_face_normal(const QuadPoints& p) {
    Vec3 normal0 = cross(p[1] - p[0], p[3] - p[0]);
    normalize(normal0);
    Vec3 normal2 = cross(p[3] - p[2], p[1] - p[2]);
    normalize(normal2);
    if (dot(normal0, normal2) > 0.0) {
        normal0 += normal2;
        normal0 *= 0.5;
        return normal0;
    }
    Vec3 normal1 = cross(p[2] - p[1], p[0] - p[1]);
    normalize(normal1);
    if (dot(normal0, normal1) > 0.0) {
        normal0 += normal1;
        normal0 *= 0.5;
        return normal0;
    }
    normal2 += normal1;
    normal2 *= 0.5;
    return normal2;
}

/// The four interior angles in radians (acos of the corner cosines) and whether any edge is
/// shorter than degenerate_min (unscaled), in which case the angles are not computed.
struct CornerAngles {
    bool degenerate = false;
    double radians[4] = {0.0, 0.0, 0.0, 0.0};
};

CornerAngles corner_angles(const QuadPoints& p) {
    const std::array<Vec3, 4> e = quad_edges(p);
    const double len[4] = {length(e[0]), length(e[1]), length(e[2]), length(e[3])};
    CornerAngles result;
    if (len[0] <= degenerate_min || len[1] <= degenerate_min || len[2] <= degenerate_min ||
        len[3] <= degenerate_min) {
        result.degenerate = true;
        return result;
    }
    for (int i = 0; i < 4; ++i) {
        const int j = (i + 1) % 4;
        result.radians[i] = std::acos(-dot(e[i], e[j]) / (len[i] * len[j]));
    }
    return result;
}

bool any_negative_corner(const QuadPoints& p) {
    const std::array<double, 4> areas = signed_corner_areas(p);
    return areas[0] < 0 || areas[1] < 0 || areas[2] < 0 || areas[3] < 0;
}

double max_angle_from(const QuadPoints& p, const CornerAngles& angles) {
    double max_angle = 0.0;
    for (double a : angles.radians) {
        max_angle = std::fmax(a, max_angle);
    }
    max_angle = max_angle * 180.0 / pi;
    if (any_negative_corner(p)) {
        max_angle = 360 - max_angle;
    }
    return max_angle;
}

double min_angle_from(const CornerAngles& angles) {
    double min_angle = 360.0;
    for (double a : angles.radians) {
        min_angle = std::fmin(a, min_angle);
    }
    return min_angle * 180.0 / pi;
}

// 2x2 Gauss rule on [-1,1]^2 with Verdict's abscissa, points ordered (y1 outer, y2 inner).
constexpr double gauss_abscissa = 0.577350269189626;

struct BilinearTables {
    double shape[4][4];
    double dndy1[4][4];
    double dndy2[4][4];
    double dndy1_at_node[4][4];
    double dndy2_at_node[4][4];
};

BilinearTables make_bilinear_tables() {
    BilinearTables t{};
    const double y[2] = {-gauss_abscissa, gauss_abscissa};
    int point = 0;
    for (double y1 : y) {
        for (double y2 : y) {
            t.shape[point][0] = 0.25 * (1 - y1) * (1 - y2);
            t.shape[point][1] = 0.25 * (1 + y1) * (1 - y2);
            t.shape[point][2] = 0.25 * (1 + y1) * (1 + y2);
            t.shape[point][3] = 0.25 * (1 - y1) * (1 + y2);
            t.dndy1[point][0] = -0.25 * (1 - y2);
            t.dndy1[point][1] = 0.25 * (1 - y2);
            t.dndy1[point][2] = 0.25 * (1 + y2);
            t.dndy1[point][3] = -0.25 * (1 + y2);
            t.dndy2[point][0] = -0.25 * (1 - y1);
            t.dndy2[point][1] = -0.25 * (1 + y1);
            t.dndy2[point][2] = 0.25 * (1 + y1);
            t.dndy2[point][3] = 0.25 * (1 - y1);
            ++point;
        }
    }
    const double node_y1[4] = {-1., 1., 1., -1.};
    const double node_y2[4] = {-1., -1., 1., 1.};
    for (int i = 0; i < 4; ++i) {
        const double y1 = node_y1[i];
        const double y2 = node_y2[i];
        t.dndy1_at_node[i][0] = -0.25 * (1 - y2);
        t.dndy1_at_node[i][1] = 0.25 * (1 - y2);
        t.dndy1_at_node[i][2] = 0.25 * (1 + y2);
        t.dndy1_at_node[i][3] = -0.25 * (1 + y2);
        t.dndy2_at_node[i][0] = -0.25 * (1 - y1);
        t.dndy2_at_node[i][1] = -0.25 * (1 + y1);
        t.dndy2_at_node[i][2] = 0.25 * (1 + y1);
        t.dndy2_at_node[i][3] = 0.25 * (1 - y1);
    }
    return t;
}

const BilinearTables& bilinear_tables() {
    static const BilinearTables tables = make_bilinear_tables();
    return tables;
}

}  // namespace

double quad_area(const QuadPoints& p) {
    const std::array<double, 4> a = signed_corner_areas(p);
    return clamp_signed(0.25 * (a[0] + a[1] + a[2] + a[3]));
}

double quad_jacobian(const QuadPoints& p) {
    if (is_collapsed(p)) {
        return quality_detail::tri_area(p[0], p[1], p[2]) * 2.0;
    }
    const std::array<double, 4> a = signed_corner_areas(p);
    return clamp_signed(std::fmin(std::fmin(a[0], a[1]), std::fmin(a[2], a[3])));
}

double quad_scaled_jacobian(const QuadPoints& p) {
    if (is_collapsed(p)) {
        return quality_detail::tri_scaled_jacobian(p[0], p[1], p[2]);
    }
    const double scale = quad_scale(p).scale;
    const std::array<double, 4> areas = scaled_corner_areas(p, scale);
    const std::array<Vec3, 4> e = scaled_edges(p, scale);
    const double len[4] = {length(e[0]), length(e[1]), length(e[2]), length(e[3])};
    if (len[0] < degenerate_min || len[1] < degenerate_min || len[2] < degenerate_min ||
        len[3] < degenerate_min) {
        return 0.0;
    }
    double result = sentinel_max;
    result = std::fmin(areas[0] / (len[0] * len[3]), result);
    result = std::fmin(areas[1] / (len[1] * len[0]), result);
    result = std::fmin(areas[2] / (len[2] * len[1]), result);
    result = std::fmin(areas[3] / (len[3] * len[2]), result);
    return clamp_signed(result);
}

double quad_condition(const QuadPoints& p) {
    if (is_collapsed(p)) {
        return quality_detail::tri_condition(p[0], p[1], p[2]);
    }
    const double scale = quad_scale(p).scale;
    const std::array<double, 4> areas = scaled_corner_areas(p, scale);
    double max_condition = 0.;
    for (int i = 0; i < 4; ++i) {
        const Vec3 xxi = (p[i] - p[(i + 1) % 4]) / scale;
        const Vec3 xet = (p[i] - p[(i + 3) % 4]) / scale;
        const double condition =
            areas[i] < degenerate_min ? sentinel_max : (dot(xxi, xxi) + dot(xet, xet)) / areas[i];
        max_condition = std::fmax(max_condition, condition);
    }
    if (max_condition >= sentinel_max) {
        return sentinel_max;
    }
    if (max_condition <= -sentinel_max) {
        return -sentinel_max;
    }
    return max_condition / 2.;
}

double quad_shape(const QuadPoints& p) {
    const double scale = quad_scale(p).scale;
    const std::array<double, 4> areas = scaled_corner_areas(p, scale);
    const std::array<Vec3, 4> e = scaled_edges(p, scale);
    const double len2[4] = {squared_length(e[0]), squared_length(e[1]), squared_length(e[2]),
                            squared_length(e[3])};
    if (len2[0] <= degenerate_min || len2[1] <= degenerate_min || len2[2] <= degenerate_min ||
        len2[3] <= degenerate_min) {
        return 0.0;
    }
    double min_shape = sentinel_max;
    min_shape = std::fmin(areas[0] / (len2[0] + len2[3]), min_shape);
    min_shape = std::fmin(areas[1] / (len2[1] + len2[0]), min_shape);
    min_shape = std::fmin(areas[2] / (len2[2] + len2[1]), min_shape);
    min_shape = std::fmin(areas[3] / (len2[3] + len2[2]), min_shape);
    min_shape *= 2;
    if (min_shape < degenerate_min) {
        min_shape = 0;
    }
    return clamp_signed(min_shape);
}

double quad_shear(const QuadPoints& p) {
    const double scaled_jacobian = quad_scaled_jacobian(p);
    if (scaled_jacobian <= degenerate_min) {
        return 0.0;
    }
    return std::fmin(scaled_jacobian, sentinel_max);
}

double quad_aspect_ratio(const QuadPoints& p) {
    const double scale = quad_scale(p).scale;
    const std::array<Vec3, 4> e = scaled_edges(p, scale);
    const double a1 = length(e[0]);
    const double b1 = length(e[1]);
    const double c1 = length(e[2]);
    const double d1 = length(e[3]);
    const double ma = a1 > b1 ? a1 : b1;
    const double mb = c1 > d1 ? c1 : d1;
    const double hm = ma > mb ? ma : mb;
    const std::array<double, 4> areas = scaled_corner_areas(p, scale);
    return clamp_signed(hm * (a1 + b1 + c1 + d1) / (areas[0] + areas[1] + areas[2] + areas[3]));
}

double quad_edge_ratio(const QuadPoints& p) {
    const std::array<Vec3, 4> e = scaled_edges(p, quad_scale(p).scale);
    const double a2 = squared_length(e[0]);
    const double b2 = squared_length(e[1]);
    const double c2 = squared_length(e[2]);
    const double d2 = squared_length(e[3]);
    const double mab = a2 < b2 ? a2 : b2;
    const double max_ab = a2 < b2 ? b2 : a2;
    const double mcd = c2 < d2 ? c2 : d2;
    const double max_cd = c2 < d2 ? d2 : c2;
    const double m2 = mab < mcd ? mab : mcd;
    const double max2 = max_ab > max_cd ? max_ab : max_cd;
    if (m2 < degenerate_min) {
        return sentinel_max;
    }
    return clamp_signed(std::sqrt(max2 / m2));
}

double quad_max_edge_ratio(const QuadPoints& p) {
    const std::array<Vec3, 2> axes = principal_axes(scaled_points(p), false);
    const double len1 = length(axes[0]);
    const double len2 = length(axes[1]);
    if (len1 < degenerate_min || len2 < degenerate_min) {
        return sentinel_max;
    }
    return clamp_signed(std::fmax(len1 / len2, len2 / len1));
}

double quad_radius_ratio(const QuadPoints& p) {
    const double scale = quad_scale(p).scale;
    const std::array<Vec3, 4> e = scaled_edges(p, scale);
    const double a2 = squared_length(e[0]);
    const double b2 = squared_length(e[1]);
    const double c2 = squared_length(e[2]);
    const double d2 = squared_length(e[3]);
    const double m2 = squared_length((p[2] - p[0]) / scale);
    const double n2 = squared_length((p[3] - p[1]) / scale);
    const double t0 = a2 > b2 ? a2 : b2;
    const double t1 = c2 > d2 ? c2 : d2;
    const double t2 = m2 > n2 ? m2 : n2;
    double h2 = t0 > t1 ? t0 : t1;
    h2 = h2 > t2 ? h2 : t2;

    const double ab = length(cross(e[0], e[1]));
    const double bc = length(cross(e[1], e[2]));
    const double cd = length(cross(e[2], e[3]));
    const double da = length(cross(e[3], e[0]));
    const double min_01 = da < ab ? da : ab;
    const double min_23 = bc < cd ? bc : cd;
    const double min_cross = min_01 < min_23 ? min_01 : min_23;
    if (min_cross < degenerate_min) {
        return sentinel_max;
    }
    const double normal_coefficient = 1. / (2. * sqrt2);
    return clamp_signed(normal_coefficient * std::sqrt((a2 + b2 + c2 + d2) * h2) / min_cross);
}

namespace {

/// The four corner Frobenius aspects (|e_i|^2 + |e_{i+1}|^2) / |e_i x e_{i+1}| (not yet halved),
/// or nothing if a corner cross product is below degenerate_min.
bool corner_frobenius(const QuadPoints& p, double (&q)[4]) {
    const std::array<Vec3, 4> e = scaled_edges(p, quad_scale(p).scale);
    const double a2 = squared_length(e[0]);
    const double b2 = squared_length(e[1]);
    const double c2 = squared_length(e[2]);
    const double d2 = squared_length(e[3]);
    const double ab = length(cross(e[0], e[1]));
    const double bc = length(cross(e[1], e[2]));
    const double cd = length(cross(e[2], e[3]));
    const double da = length(cross(e[3], e[0]));
    if (ab < degenerate_min || bc < degenerate_min || cd < degenerate_min || da < degenerate_min) {
        return false;
    }
    q[0] = (a2 + b2) / ab;
    q[1] = (b2 + c2) / bc;
    q[2] = (c2 + d2) / cd;
    q[3] = (d2 + a2) / da;
    return true;
}

}  // namespace

double quad_max_aspect_frobenius(const QuadPoints& p) {
    double q[4];
    if (!corner_frobenius(p, q)) {
        return sentinel_max;
    }
    double qmax = q[0];
    for (int i = 1; i < 4; ++i) {
        qmax = qmax > q[i] ? qmax : q[i];
    }
    return clamp_signed(.5 * qmax);
}

double quad_med_aspect_frobenius(const QuadPoints& p) {
    double q[4];
    if (!corner_frobenius(p, q)) {
        return sentinel_max;
    }
    double qsum = q[0];
    qsum += q[1];
    qsum += q[2];
    qsum += q[3];
    return clamp_signed(.125 * qsum);
}

double quad_skew(const QuadPoints& p) {
    std::array<Vec3, 2> axes = principal_axes(scaled_points(p), true);
    if (normalize(axes[0]) < degenerate_min) {
        return 0.0;
    }
    if (normalize(axes[1]) < degenerate_min) {
        return 0.0;
    }
    return std::fmin(std::fabs(dot(axes[0], axes[1])), sentinel_max);
}

double quad_taper(const QuadPoints& p) {
    const std::array<Vec3, 4> q = scaled_points(p);
    const std::array<Vec3, 2> axes = principal_axes(q, true);
    const Vec3 cross_derivative = q[0] + q[2] - q[1] - q[3];
    const double min_length = std::fmin(length(axes[0]), length(axes[1]));
    if (min_length < degenerate_min) {
        return sentinel_max;
    }
    return std::fmin(length(cross_derivative) / min_length, sentinel_max);
}

double quad_warpage(const QuadPoints& p) {
    const std::array<Vec3, 4> e = scaled_edges(p, quad_scale(p).scale);
    Vec3 normals[4] = {cross(e[3], e[0]), cross(e[0], e[1]), cross(e[1], e[2]), cross(e[2], e[3])};
    for (Vec3& n : normals) {
        if (normalize(n) < degenerate_min) {
            return degenerate_min;
        }
    }
    double warpage = std::fmin(dot(normals[0], normals[2]), dot(normals[1], normals[3]));
    warpage = warpage * warpage * warpage;
    return clamp_signed(warpage);
}

double quad_stretch(const QuadPoints& p) {
    const double scale = quad_scale(p).scale;
    const std::array<Vec3, 4> e = scaled_edges(p, scale);
    const double len2[4] = {squared_length(e[0]), squared_length(e[1]), squared_length(e[2]),
                            squared_length(e[3])};
    const double diag02 = squared_length((p[2] - p[0]) / scale);
    const double diag13 = squared_length((p[3] - p[1]) / scale);
    const double max_diag = std::fmax(diag02, diag13);
    if (max_diag < degenerate_min) {
        return sentinel_max;
    }
    const double min_edge = std::fmin(std::fmin(len2[0], len2[1]), std::fmin(len2[2], len2[3]));
    return std::fmin(sqrt2 * std::sqrt(min_edge / max_diag), sentinel_max);
}

double quad_oddy(const QuadPoints& p) {
    const std::array<Vec3, 4> q = scaled_points(p);
    double max_oddy = 0.;
    for (int i = 0; i < 4; ++i) {
        const Vec3 first = q[i] - q[(i + 1) % 4];
        const Vec3 second = q[i] - q[(i + 3) % 4];
        const double g11 = dot(first, first);
        const double g12 = dot(first, second);
        const double g22 = dot(second, second);
        const double g = g11 * g22 - g12 * g12;
        const double oddy =
            g < degenerate_min ? sentinel_max : ((g11 - g22) * (g11 - g22) + 4. * g12 * g12) / 2. / g;
        max_oddy = std::fmax(max_oddy, oddy);
    }
    return clamp_signed(max_oddy);
}

double quad_minimum_angle(const QuadPoints& p) {
    if (is_collapsed(p)) {
        return quality_detail::tri_minimum_angle(p[0], p[1], p[2]);
    }
    const CornerAngles angles = corner_angles(p);
    if (angles.degenerate) {
        return 360.0;
    }
    return clamp_signed(min_angle_from(angles));
}

double quad_maximum_angle(const QuadPoints& p) {
    if (is_collapsed(p)) {
        return quality_detail::tri_maximum_angle(p[0], p[1], p[2]);
    }
    const CornerAngles angles = corner_angles(p);
    if (angles.degenerate) {
        return 0.0;
    }
    return clamp_signed(max_angle_from(p, angles));
}

double quad_equiangle_skew(const QuadPoints& p) {
    double min_angle = 360.0;
    double max_angle = 0.0;
    if (is_collapsed(p)) {
        min_angle = quality_detail::tri_minimum_angle(p[0], p[1], p[2]);
        max_angle = quality_detail::tri_maximum_angle(p[0], p[1], p[2]);
    } else {
        const CornerAngles angles = corner_angles(p);
        if (!angles.degenerate) {
            // Verdict floors both at -1e30 but never caps them (a dead branch in its code).
            min_angle = std::fmax(min_angle_from(angles), -sentinel_max);
            max_angle = std::fmax(max_angle_from(p, angles), -sentinel_max);
        }
    }
    const double skew_max = (max_angle - 90.0) / 90.0;
    const double skew_min = (90.0 - min_angle) / 90.0;
    return skew_max > skew_min ? skew_max : skew_min;
}

double quad_distortion(const QuadPoints& p) {
    const Vec3 face_normal = quad_face_normal(p);
    double distortion = sentinel_max;

    if (is_collapsed(p)) {
        // Verdict's triangle branch: signed twice-areas at the three corners, divided by the
        // area computed from the last corner.
        Vec3 first;
        Vec3 second;
        for (int i = 0; i < 3; ++i) {
            first = p[i] - p[(i + 1) % 3];
            second = p[i] - p[(i + 2) % 3];
            const Vec3 normal = cross(first, second);
            const double sign = dot(face_normal, normal) > 0 ? 1. : -1.;
            distortion = std::fmin(distortion, sign * length(normal));
        }
        const double element_area = length(cross(first, second)) / 2.0;
        distortion /= element_area;
        return distortion;
    }

    const BilinearTables& t = bilinear_tables();

    double element_area = 0.0;
    for (int g = 0; g < 4; ++g) {
        Vec3 aa;
        Vec3 bb;
        for (int n = 0; n < 4; ++n) {
            aa += t.dndy1[g][n] * p[n];
            bb += t.dndy2[g][n] * p[n];
        }
        element_area += 1.0 * length(cross(aa, bb));  // Gauss weight 1 x 1
    }

    Vec3 node_normals[4];
    for (int node = 0; node < 4; ++node) {
        Vec3 aa;
        Vec3 bb;
        for (int n = 0; n < 4; ++n) {
            aa += t.dndy1_at_node[node][n] * p[n];
            bb += t.dndy2_at_node[node][n] * p[n];
        }
        node_normals[node] = cross(aa, bb);
        normalize(node_normals[node]);
    }

    bool flat = true;
    for (int node = 0; node < 4; ++node) {
        if (std::fabs(dot(node_normals[0], node_normals[node])) < 0.99) {
            flat = false;
            break;
        }
    }

    // A shell of thickness 0.001 sqrt(area) sampled at +/- zl through the thickness. Verdict
    // flips the sign of zl at every sample and keeps flipping across the two loops, and in the
    // nodal loop only the last thickness sample survives; both are reproduced.
    const double thickness = 0.001 * std::sqrt(element_area);
    double zl = flat ? 0.0 : 0.5773502691896;
    const int thickness_samples = flat ? 1 : 2;

    for (int g = 0; g < 4; ++g) {
        for (int s = 0; s < thickness_samples; ++s) {
            zl = -zl;
            const double thickness_z = zl * thickness / 2.0;
            Vec3 aa;
            Vec3 bb;
            Vec3 cc;
            for (int n = 0; n < 4; ++n) {
                Vec3 x = p[n];
                x += thickness_z * node_normals[n];
                aa += t.dndy1[g][n] * x;
                bb += t.dndy2[g][n] * x;
                const double thickness_gauss = t.shape[g][n] * thickness / 2.0;
                cc += thickness_gauss * node_normals[n];
            }
            const double value = dot(cc, cross(aa, bb));
            if (value < distortion) {
                distortion = value;
            }
        }
    }

    for (int node = 0; node < 4; ++node) {
        Vec3 aa;
        Vec3 bb;
        Vec3 cc;
        for (int s = 0; s < thickness_samples; ++s) {
            zl = -zl;
            const double thickness_z = zl * thickness / 2.0;
            aa = Vec3{};
            bb = Vec3{};
            cc = Vec3{};
            for (int n = 0; n < 4; ++n) {
                Vec3 x = p[n];
                x += thickness_z * node_normals[node];  // Verdict offsets by this node's normal
                aa += t.dndy1_at_node[node][n] * x;
                bb += t.dndy2_at_node[node][n] * x;
                const double thickness_gauss = n == node ? thickness / 2.0 : 0.;
                cc += thickness_gauss * node_normals[n];
            }
        }
        const Vec3 normal = cross(aa, bb);
        const double sign = dot(face_normal, normal) > 0 ? 1. : -1.;
        const double value = sign * dot(cc, normal);
        if (value < distortion) {
            distortion = value;
        }
    }

    if (element_area * thickness != 0) {
        distortion *= 8. / (element_area * thickness);
    } else {
        distortion *= 8.;
    }
    return distortion;
}

double quad_relative_size_squared(const QuadPoints& p, double average_area) {
    const double area = quad_area(p);
    // Verdict's weight matrix is sqrt(average) * I; its determinant is the reference area.
    const double scale = std::sqrt(average_area / (1.0 * 1.0 - 0.0 * 0.0));
    const double reference_area = scale * scale - 0.0 * 0.0;
    double relative_size = 0;
    if (reference_area > degenerate_min) {
        const double ratio = area / reference_area;
        if (ratio > degenerate_min) {
            relative_size = std::fmin(ratio, 1 / ratio);
            relative_size *= relative_size;
        }
    }
    return clamp_signed(relative_size);
}

double quad_shape_and_size(const QuadPoints& p, double average_area) {
    const double size = quad_relative_size_squared(p, average_area);
    const double shape = quad_shape(p);
    return clamp_signed(shape * size);
}

double quad_shear_and_size(const QuadPoints& p, double average_area) {
    const double shear = quad_shear(p);
    const double size = quad_relative_size_squared(p, average_area);
    return clamp_signed(shear * size);
}

QuadMetrics quad_metrics(const QuadPoints& p, double average_area) {
    QuadMetrics m;
    m.area = quad_area(p);
    m.jacobian = quad_jacobian(p);
    m.scaled_jacobian = quad_scaled_jacobian(p);
    m.condition = quad_condition(p);
    m.shape = quad_shape(p);
    m.shear = quad_shear(p);
    m.aspect_ratio = quad_aspect_ratio(p);
    m.edge_ratio = quad_edge_ratio(p);
    m.max_edge_ratio = quad_max_edge_ratio(p);
    m.radius_ratio = quad_radius_ratio(p);
    m.max_aspect_frobenius = quad_max_aspect_frobenius(p);
    m.med_aspect_frobenius = quad_med_aspect_frobenius(p);
    m.skew = quad_skew(p);
    m.equiangle_skew = quad_equiangle_skew(p);
    m.taper = quad_taper(p);
    m.warpage = quad_warpage(p);
    m.stretch = quad_stretch(p);
    m.oddy = quad_oddy(p);
    m.minimum_angle = quad_minimum_angle(p);
    m.maximum_angle = quad_maximum_angle(p);
    m.distortion = quad_distortion(p);
    m.relative_size_squared = quad_relative_size_squared(p, average_area);
    m.shape_and_size = clamp_signed(m.shape * m.relative_size_squared);
    m.shear_and_size = clamp_signed(m.shear * m.relative_size_squared);
    return m;
}

double quad_metric_value(const QuadMetrics& m, std::size_t index) {
    const double QuadMetrics::*fields[] = {
        &QuadMetrics::area,           &QuadMetrics::jacobian,
        &QuadMetrics::scaled_jacobian, &QuadMetrics::condition,
        &QuadMetrics::shape,          &QuadMetrics::shear,
        &QuadMetrics::aspect_ratio,   &QuadMetrics::edge_ratio,
        &QuadMetrics::max_edge_ratio, &QuadMetrics::radius_ratio,
        &QuadMetrics::max_aspect_frobenius, &QuadMetrics::med_aspect_frobenius,
        &QuadMetrics::skew,           &QuadMetrics::equiangle_skew,
        &QuadMetrics::taper,          &QuadMetrics::warpage,
        &QuadMetrics::stretch,        &QuadMetrics::oddy,
        &QuadMetrics::minimum_angle,  &QuadMetrics::maximum_angle,
        &QuadMetrics::distortion,     &QuadMetrics::relative_size_squared,
        &QuadMetrics::shape_and_size, &QuadMetrics::shear_and_size,
    };
    static_assert(std::size(fields) == quad_metric_names.size());
    if (index >= std::size(fields)) {
        throw std::invalid_argument("quad_metric_value: index " + std::to_string(index) +
                                    " out of range (" + std::to_string(std::size(fields)) +
                                    " metrics)");
    }
    return m.*fields[index];
}

}  // namespace hexsheet
