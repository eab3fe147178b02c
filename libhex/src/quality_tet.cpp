// Verdict-exact tetrahedron quality metrics; see quality_tet.h.
//
// The formulas, thresholds and the order of the floating-point operations follow Verdict 1.4.5
// (V_TetMetric.cpp), written afresh. Odd-looking details (which edge vectors are built, the
// order of sums, ternary min/max whose NaN behaviour differs from std::fmin) are Verdict's and
// are kept so the results agree to the last few bits.
// Verdict's reference values come from a build without fused multiply-add; contracting a*b+c
// into an FMA changes the last bits and flips the degeneracy tests of near-flat elements. Keep
// every operation separately rounded even when the project is built with -march=native.
// (Placed before the includes so that it also covers the inline Vec3 operations.)
#if defined(__clang__)
#pragma clang fp contract(off)
#elif defined(__GNUC__)
#pragma GCC optimize("fp-contract=off")
#endif

#include <hexsheet/hex/quality_tet.h>

#include "quality_tri_detail.h"

#include <cmath>
#include <iterator>
#include <stdexcept>
#include <string>

namespace hexsheet {

namespace {

using namespace quality_detail;

/// 180 / pi as Verdict spells it.
constexpr double degrees_per_radian = 180. * .3183098861837906715377675267450287;

double tet_scale(const TetPoints& p) {
    const Vec3 points[4] = {p[0], p[1], p[2], p[3]};
    return element_scale(points).scale;
}

/// The six edges in Verdict's "side" order: 0-1, 1-2, 2-0, 0-3, 1-3, 2-3 (each head - tail).
std::array<Vec3, 6> tet_sides(const TetPoints& p) {
    return {p[1] - p[0], p[2] - p[1], p[0] - p[2], p[3] - p[0], p[3] - p[1], p[3] - p[2]};
}

std::array<Vec3, 6> scaled_tet_sides(const TetPoints& p, double scale) {
    std::array<Vec3, 6> sides = tet_sides(p);
    for (Vec3& s : sides) {
        s /= scale;
    }
    return sides;
}

/// Signed volume from three sides sharing a corner, Verdict's calculate_tet_volume_using_sides.
double volume_from_sides(const Vec3& side0, const Vec3& side2, const Vec3& side3) {
    return dot(side3, cross(side2, side0)) / 6.0;
}

double min_by_ternary(double a, double b) { return a < b ? a : b; }
double max_by_ternary(double a, double b) { return a > b ? a : b; }

/// Verdict's 10-node refinement of a linear tet (corner nodes, then the midpoints of edges
/// 0-1, 1-2, 2-0, 0-3, 1-3, 2-3) and the centroid of the six midpoints.
struct RefinedTet {
    Vec3 nodes[11];
};

RefinedTet refine_tet(const TetPoints& p) {
    RefinedTet r;
    for (int i = 0; i < 4; ++i) {
        r.nodes[i] = p[i];
    }
    constexpr int edge_nodes[6][2] = {{0, 1}, {1, 2}, {2, 0}, {0, 3}, {1, 3}, {2, 3}};
    for (int e = 0; e < 6; ++e) {
        const Vec3& a = p[edge_nodes[e][0]];
        const Vec3& b = p[edge_nodes[e][1]];
        r.nodes[4 + e] = Vec3{(a.x + b.x) * 0.5, (a.y + b.y) * 0.5, (a.z + b.z) * 0.5};
    }
    Vec3 centroid{0.0, 0.0, 0.0};
    for (int i = 4; i < 10; ++i) {
        centroid += r.nodes[i];
    }
    centroid /= 6;
    r.nodes[10] = centroid;
    return r;
}

/// The smallest inradius of the refinement's sub-tets first..last (0-3 hold a corner node,
/// 4-11 are inner).
double min_subtet_inradius(const RefinedTet& r, int first, int last) {
    constexpr int subtets[12][4] = {{0, 4, 6, 7},  {1, 5, 4, 8},  {2, 6, 5, 9},  {3, 8, 7, 9},
                                    {4, 8, 5, 10}, {5, 8, 9, 10}, {9, 8, 7, 10}, {7, 8, 4, 10},
                                    {4, 5, 6, 10}, {5, 9, 6, 10}, {9, 7, 6, 10}, {7, 4, 6, 10}};
    double min_inradius = sentinel_max;
    for (int i = first; i <= last; ++i) {
        const TetPoints sub = {r.nodes[subtets[i][0]], r.nodes[subtets[i][1]],
                               r.nodes[subtets[i][2]], r.nodes[subtets[i][3]]};
        const double inradius = tet_inradius(sub);
        if (inradius < min_inradius) {
            min_inradius = inradius;
        }
    }
    return min_inradius;
}

/// Circumradius from the edge lengths (the "products of opposite edges" formula) and |V|.
double circumradius(const TetPoints& p) {
    const double a = length(p[1] - p[0]);
    const double b = length(p[2] - p[0]);
    const double c = length(p[3] - p[0]);
    const double opposite_a = length(p[3] - p[2]);
    const double opposite_b = length(p[3] - p[1]);
    const double opposite_c = length(p[2] - p[1]);
    const double volume = std::fabs(dot(cross(p[1] - p[0], p[2] - p[0]), p[3] - p[0]) / 6);
    const double aa = a * opposite_a;
    const double bb = b * opposite_b;
    const double cc = c * opposite_c;
    return std::sqrt((aa + bb + cc) * (aa + bb - cc) * (aa - bb + cc) * (-aa + bb + cc)) / 24 /
           volume;
}

}  // namespace

double tet_volume(const TetPoints& p) {
    return volume_from_sides(p[2] - p[0], p[1] - p[0], p[3] - p[0]);
}

double tet_jacobian(const TetPoints& p) {
    const Vec3 side0 = p[1] - p[0];
    const Vec3 side2 = p[0] - p[2];
    const Vec3 side3 = p[3] - p[0];
    return dot(side3, cross(side2, side0));
}

double tet_scaled_jacobian(const TetPoints& p) {
    const std::array<Vec3, 6> s = scaled_tet_sides(p, tet_scale(p));
    const double jacobian = dot(s[3], cross(s[2], s[0]));
    double l2[6];
    for (int i = 0; i < 6; ++i) {
        l2[i] = squared_length(s[i]);
    }
    // Per corner, the product of the squared lengths of its three edges.
    const double corner_products[4] = {l2[0] * l2[2] * l2[3], l2[0] * l2[1] * l2[4],
                                       l2[1] * l2[2] * l2[5], l2[3] * l2[4] * l2[5]};
    int largest = 0;
    for (int i = 1; i < 4; ++i) {
        if (corner_products[i] > corner_products[largest]) {
            largest = i;
        }
    }
    double length_product = std::sqrt(corner_products[largest]);
    if (length_product < std::fabs(jacobian)) {
        length_product = std::fabs(jacobian);
    }
    if (length_product < degenerate_min) {
        return sentinel_max;
    }
    return sqrt2 * jacobian / length_product;
}

double tet_condition(const TetPoints& p) {
    const double scale = tet_scale(p);
    const Vec3 side0 = (p[1] - p[0]) / scale;
    const Vec3 side2 = (p[0] - p[2]) / scale;
    const Vec3 side3 = (p[3] - p[0]) / scale;
    // Columns of the Jacobian mapped to the regular reference tet.
    const Vec3 c1 = side0;
    const Vec3 c2 = (-2. * side2 - side0) / sqrt3;
    const Vec3 c3 = (3. * side3 + side2 - side0) / sqrt6;
    const double term1 = dot(c1, c1) + dot(c2, c2) + dot(c3, c3);
    const Vec3 c12 = cross(c1, c2);
    const Vec3 c23 = cross(c2, c3);
    const Vec3 c13 = cross(c1, c3);
    const double term2 = dot(c12, c12) + dot(c23, c23) + dot(c13, c13);
    const double det = dot(c1, cross(c2, c3));
    if (std::fabs(det) <= degenerate_min) {
        return sentinel_max;
    }
    return std::sqrt(term1) * std::sqrt(term2) / (3.0 * det);
}

double tet_shape(const TetPoints& p) {
    const double scale = tet_scale(p);
    const Vec3 e0 = (p[1] - p[0]) / scale;
    const Vec3 e1 = (p[0] - p[2]) / scale;
    const Vec3 e2 = (p[3] - p[0]) / scale;
    const double jacobian = dot(e2, cross(e1, e0));
    if (jacobian < degenerate_min) {
        return 0.0;
    }
    const double numerator = 3 * std::pow(sqrt2 * jacobian, two_thirds);
    const double denominator = 1.5 * (dot(e0, e0) + dot(e1, e1) + dot(e2, e2)) -
                               (dot(e0, -e1) + dot(-e1, e2) + dot(e2, e0));
    if (denominator < degenerate_min) {
        return 0.0;
    }
    double shape = numerator / denominator;
    if (shape < 0) {
        shape = 0;
    }
    return fix_range(shape);
}

double tet_mean_ratio(const TetPoints& p) {
    const std::array<Vec3, 6> s = scaled_tet_sides(p, tet_scale(p));
    const double volume = volume_from_sides(s[0], s[2], s[3]);
    if (std::fabs(volume) < degenerate_min) {
        return 0.0;
    }
    double sum = squared_length(s[0]);
    for (int i = 1; i < 6; ++i) {
        sum += squared_length(s[i]);
    }
    const double mean = sum / 6;
    return 6 * sqrt2 * volume / std::pow(mean, 3. / 2.);
}

double tet_aspect_ratio(const TetPoints& p) {
    const double scale = tet_scale(p);
    const Vec3 ab = (p[1] - p[0]) / scale;
    const Vec3 ac = (p[2] - p[0]) / scale;
    const Vec3 ad = (p[3] - p[0]) / scale;
    const double det = dot(ab, cross(ac, ad));
    if (std::fabs(det) < degenerate_min) {
        return sentinel_max;
    }
    const Vec3 bc = (p[2] - p[1]) / scale;
    const Vec3 bd = (p[3] - p[1]) / scale;
    const Vec3 cd = (p[3] - p[2]) / scale;
    const double ab2 = squared_length(ab);
    const double bc2 = squared_length(bc);
    const double ac2 = squared_length(ac);
    const double ad2 = squared_length(ad);
    const double bd2 = squared_length(bd);
    const double cd2 = squared_length(cd);
    const double max_a = ab2 > bc2 ? ab2 : bc2;
    const double max_b = ac2 > ad2 ? ac2 : ad2;
    const double max_c = bd2 > cd2 ? bd2 : cd2;
    const double max_ab = max_a > max_b ? max_a : max_b;
    const double longest = max_ab > max_c ? std::sqrt(max_ab) : std::sqrt(max_c);
    const double face_sum = length(cross(ab, bc)) + length(cross(ab, ad)) +
                            length(cross(ac, ad)) + length(cross(bc, cd));
    const double normal_coefficient = sqrt6 / 12.;
    return fix_range(normal_coefficient * longest * face_sum / std::fabs(det));
}

double tet_aspect_frobenius(const TetPoints& p) {
    const double scale = tet_scale(p);
    const Vec3 u = (p[1] - p[0]) / scale;
    const Vec3 v = (p[2] - p[0]) / scale;
    const Vec3 w = (p[3] - p[0]) / scale;
    double denominator = dot(u, cross(v, w));
    denominator *= denominator;
    denominator *= 2.;
    denominator = 3. * std::pow(denominator, one_third);
    if (denominator < degenerate_min) {
        return sentinel_max;
    }
    double numerator = dot(u, u);
    numerator += dot(v, v);
    numerator += dot(w, w);
    numerator *= 1.5;
    numerator -= dot(v, u);
    numerator -= dot(w, u);
    numerator -= dot(w, v);
    return fix_range(numerator / denominator);
}

double tet_aspect_gamma(const TetPoints& p) {
    const double scale = tet_scale(p);
    const std::array<Vec3, 6> s = scaled_tet_sides(p, scale);
    double volume = std::fabs(tet_volume(p));
    volume /= (scale * scale * scale);
    if (volume < degenerate_min) {
        return sentinel_max;
    }
    double sum = squared_length(s[0]);
    for (int i = 1; i < 6; ++i) {
        sum += squared_length(s[i]);
    }
    const double srms = std::sqrt(sum / 6.0);
    return (srms * srms * srms) / (8.48528137423857 * volume);
}

double tet_radius_ratio(const TetPoints& p) {
    const double scale = tet_scale(p);
    const std::array<Vec3, 6> s = scaled_tet_sides(p, scale);
    const Vec3 numerator = squared_length(s[3]) * cross(s[2], s[0]) +
                           squared_length(s[2]) * cross(s[3], s[0]) +
                           squared_length(s[0]) * cross(s[3], s[2]);
    const double area_sum = (length(cross(s[2], s[0])) + length(cross(s[3], s[0])) +
                             length(cross(s[4], s[1])) + length(cross(s[3], s[2]))) *
                            0.5;
    double volume = tet_volume(p);
    volume /= (scale * scale * scale);
    if (std::fabs(volume) < degenerate_min) {
        return sentinel_max;
    }
    return fix_range(length(numerator) * area_sum / (108 * volume * volume));
}

double tet_edge_ratio(const TetPoints& p) {
    const std::array<Vec3, 6> s = scaled_tet_sides(p, tet_scale(p));
    double l2[6];
    for (int i = 0; i < 6; ++i) {
        l2[i] = squared_length(s[i]);
    }
    const double min_ab = l2[0] < l2[1] ? l2[0] : l2[1];
    const double max_ab = l2[0] < l2[1] ? l2[1] : l2[0];
    const double min_cd = l2[2] < l2[3] ? l2[2] : l2[3];
    const double max_cd = l2[2] < l2[3] ? l2[3] : l2[2];
    const double min_ef = l2[4] < l2[5] ? l2[4] : l2[5];
    const double max_ef = l2[4] < l2[5] ? l2[5] : l2[4];
    double m2 = min_ab < min_cd ? min_ab : min_cd;
    m2 = m2 < min_ef ? m2 : min_ef;
    if (m2 < degenerate_min) {
        return sentinel_max;
    }
    double max2 = max_ab > max_cd ? max_ab : max_cd;
    max2 = max2 > max_ef ? max2 : max_ef;
    return fix_range(std::sqrt(max2 / m2));
}

double tet_minimum_angle(const TetPoints& p) {
    const Vec3 ab = p[1] - p[0];
    const Vec3 ad = p[3] - p[0];
    const Vec3 bc = p[2] - p[1];
    const Vec3 cd = p[3] - p[2];
    const Vec3 abc = cross(ab, bc);
    const Vec3 abd = cross(ab, ad);
    const Vec3 acd = cross(ad, cd);
    const Vec3 bcd = cross(bc, cd);
    const double n_abc = length(abc);
    const double n_abd = length(abd);
    const double n_acd = length(acd);
    const double n_bcd = length(bcd);
    double angle = std::acos(dot(abc, abd) / (n_abc * n_abd));
    angle = min_by_ternary(angle, std::acos(dot(abc, acd) / (n_abc * n_acd)));
    angle = min_by_ternary(angle, std::acos(dot(abc, bcd) / (n_abc * n_bcd)));
    angle = min_by_ternary(angle, std::acos(dot(abd, acd) / (n_abd * n_acd)));
    angle = min_by_ternary(angle, std::acos(dot(abd, bcd) / (n_abd * n_bcd)));
    angle = min_by_ternary(angle, std::acos(dot(acd, bcd) / (n_acd * n_bcd)));
    angle *= degrees_per_radian;
    return fix_range(angle);
}

double tet_collapse_ratio(const TetPoints& p) {
    const Vec3 e01 = p[1] - p[0];
    const Vec3 e02 = p[2] - p[0];
    const Vec3 e03 = p[3] - p[0];
    const Vec3 e12 = p[2] - p[1];
    const Vec3 e13 = p[3] - p[1];
    const Vec3 e23 = p[3] - p[2];
    const double l[6] = {length(e01), length(e02), length(e03),
                         length(e12), length(e13), length(e23)};
    // Verdict's "longest edge" of each face; for face 0-1-2 it looks at 1-3 instead of 1-2.
    const double l012 = max_by_ternary(l[1], max_by_ternary(l[4], l[0]));
    const double l031 = max_by_ternary(l[3], max_by_ternary(l[0], l[2]));
    const double l023 = max_by_ternary(l[5], max_by_ternary(l[2], l[1]));
    const double l132 = max_by_ternary(l[5], max_by_ternary(l[4], l[3]));

    auto height = [](const Vec3& apex, const Vec3& normal) {
        return dot(apex, normal) / length(normal);
    };
    double ratio = height(e03, cross(e01, e02)) / l012;
    double candidate = height(e02, cross(e03, e01)) / l031;
    if (candidate < ratio) ratio = candidate;
    candidate = height(e01, cross(e02, e03)) / l023;
    if (candidate < ratio) ratio = candidate;
    candidate = height(e01, cross(e12, e13)) / l132;
    if (candidate < ratio) ratio = candidate;
    return fix_range(ratio);
}

double tet_distortion(const TetPoints&) {
    // Straight-edged tets are Verdict's target shape: distortion is identically 1.
    return 1.0;
}

double tet_inradius(const TetPoints& p) {
    const double a1 = quality_detail::tri_area(p[0], p[1], p[2]);
    const double a2 = quality_detail::tri_area(p[0], p[3], p[1]);
    const double a3 = quality_detail::tri_area(p[0], p[2], p[3]);
    const double a4 = quality_detail::tri_area(p[1], p[3], p[2]);
    return 3 * tet_volume(p) / (a1 + a2 + a3 + a4);
}

double tet_normalized_inradius(const TetPoints& p) {
    const RefinedTet refined = refine_tet(p);
    const double corner_min = min_subtet_inradius(refined, 0, 3);
    const double inner_min = min_subtet_inradius(refined, 4, 11);
    const double outer = circumradius(p);
    const double three_times_1plussqrt3 = 3.0 * (1 + sqrt3);
    const double corner_normalized = 6.0 * corner_min / outer;
    const double inner_normalized = three_times_1plussqrt3 * inner_min / outer;
    return fix_range(std::fmin(corner_normalized, inner_normalized));
}

double tet_equiangle_skew(const TetPoints& p) {
    Vec3 ab = p[1] - p[0];
    normalize(ab);
    Vec3 ac = p[2] - p[0];
    normalize(ac);
    Vec3 ad = p[3] - p[0];
    normalize(ad);
    Vec3 bc = p[2] - p[1];
    normalize(bc);
    Vec3 bd = p[3] - p[1];
    normalize(bd);
    Vec3 cd = p[3] - p[2];
    normalize(cd);

    Vec3 abc = cross(bc, ab);
    normalize(abc);
    Vec3 abd = cross(ab, ad);
    normalize(abd);
    Vec3 acd = cross(cd, ad);
    normalize(acd);
    Vec3 bcd = cross(bc, cd);
    normalize(bcd);

    const double dihedral[6] = {std::acos(-dot(abc, abd)), std::acos(-dot(abc, acd)),
                                std::acos(-dot(abc, bcd)), std::acos(-dot(abd, acd)),
                                std::acos(-dot(abd, bcd)), std::acos(-dot(acd, bcd))};
    double min_angle = dihedral[0];
    double max_angle = dihedral[0];
    for (int i = 1; i < 6; ++i) {
        min_angle = min_by_ternary(min_angle, dihedral[i]);
    }
    for (int i = 1; i < 6; ++i) {
        max_angle = max_by_ternary(max_angle, dihedral[i]);
    }
    min_angle *= degrees_per_radian;
    max_angle *= degrees_per_radian;

    const double theta = std::acos(1 / 3.0) * degrees_per_radian;
    const double dihedral_skew_max = (max_angle - theta) / (180 - theta);
    const double dihedral_skew_min = (theta - min_angle) / theta;

    const double face_angles[12] = {
        std::acos(-dot(ab, bc)), std::acos(dot(bc, ac)),  std::acos(dot(ac, ab)),
        std::acos(-dot(ab, bd)), std::acos(dot(bd, ad)),  std::acos(dot(ad, ab)),
        std::acos(-dot(bc, cd)), std::acos(dot(cd, bd)),  std::acos(dot(bd, bc)),
        std::acos(dot(ad, cd)),  std::acos(-dot(cd, ac)), std::acos(dot(ac, ad))};
    min_angle = 360.0;
    max_angle = 0.0;
    for (double a : face_angles) {
        if (a < min_angle) min_angle = a;
        if (a > max_angle) max_angle = a;
    }
    max_angle *= degrees_per_radian;
    min_angle *= degrees_per_radian;
    const double skew_max = (max_angle - 60.0) / 120.0;
    const double skew_min = (60.0 - min_angle) / 60.0;

    double skew = dihedral_skew_min;
    skew = max_by_ternary(skew, dihedral_skew_max);
    skew = max_by_ternary(skew, skew_min);
    skew = max_by_ternary(skew, skew_max);
    return skew;
}

double tet_equivolume_skew(const TetPoints& p) {
    const Vec3 ab = p[1] - p[0];
    const Vec3 ac = p[2] - p[0];
    const Vec3 ad = p[3] - p[0];
    const Vec3 cross_bc = cross(ab, ac);
    const Vec3 cross_db = cross(ad, ab);
    const Vec3 cross_cd = cross(ac, ad);
    const Vec3 numerator = squared_length(ad) * cross_bc + squared_length(ac) * cross_db +
                           squared_length(ab) * cross_cd;
    const double denominator = dot(2 * ab, cross_cd);
    const double circum = length(numerator) / denominator;
    const double volume = tet_volume(p);
    const double optimal_length = circum / std::sqrt(3.0 / 8.0);
    const double optimal_volume =
        (1.0 / 12.0) * sqrt2 * (optimal_length * optimal_length * optimal_length);
    return fix_range((optimal_volume - volume) / optimal_volume);
}

double tet_squish_index(const TetPoints& p) {
    const Vec3& a = p[0];
    const Vec3& b = p[1];
    const Vec3& c = p[2];
    const Vec3& d = p[3];
    Vec3 center = a + b + c + d;
    center /= 4.0;
    const std::array<Vec3, 6> s = tet_sides(p);  // b-a, c-b, a-c, d-a, d-b, d-c

    const Vec3 face_centers[4] = {(a + b + d) / 3.0, (b + c + d) / 3.0, (a + c + d) / 3.0,
                                  (a + b + c) / 3.0};
    const Vec3 face_areas[4] = {0.5 * cross(s[0], s[4]), 0.5 * cross(s[1], s[5]),
                                0.5 * cross(s[2], s[3]), 0.5 * cross(s[1], s[0])};
    double max_squish = 0;
    for (int f = 0; f < 4; ++f) {
        const Vec3 to_face = face_centers[f] - center;
        const double squish =
            1 - dot(face_areas[f], to_face) / (length(face_areas[f]) * length(to_face));
        if (squish > max_squish) {
            max_squish = squish;
        }
    }
    return max_squish;
}

double tet_timestep(const TetPoints& p, double density, double poissons_ratio,
                    double youngs_modulus) {
    const double characteristic_length = 2 * tet_inradius(p);
    const double modulus = youngs_modulus * (1 - poissons_ratio) /
                           ((1 - 2 * poissons_ratio) * (1 + poissons_ratio));
    return characteristic_length / std::sqrt(modulus / density);
}

double tet_relative_size_squared(const TetPoints& p, double average_volume) {
    // Verdict's weight matrix: the regular tet scaled to the average volume.
    Vec3 w1{1, 0, 0};
    Vec3 w2{0.5, 0.5 * sqrt3, 0};
    Vec3 w3{0.5, sqrt3 / 6.0, sqrt2 / sqrt3};
    const double scale = std::pow(6. * average_volume / dot(w1, cross(w2, w3)), one_third);
    w1 *= scale;
    w2 *= scale;
    w3 *= scale;
    const double reference_volume = dot(w1, cross(w2, w3)) / 6.0;
    if (reference_volume < degenerate_min) {
        return 0.0;
    }
    double size = tet_volume(p) / reference_volume;
    if (size <= degenerate_min) {
        return 0.0;
    }
    if (size > 1) {
        size = 1.0 / size;
    }
    return size * size;
}

double tet_shape_and_size(const TetPoints& p, double average_volume) {
    return tet_shape(p) * tet_relative_size_squared(p, average_volume);
}

TetMetrics tet_metrics(const TetPoints& p, double average_volume) {
    TetMetrics m;
    m.volume = tet_volume(p);
    m.jacobian = tet_jacobian(p);
    m.scaled_jacobian = tet_scaled_jacobian(p);
    m.condition = tet_condition(p);
    m.shape = tet_shape(p);
    m.mean_ratio = tet_mean_ratio(p);
    m.aspect_ratio = tet_aspect_ratio(p);
    m.aspect_frobenius = tet_aspect_frobenius(p);
    m.aspect_gamma = tet_aspect_gamma(p);
    m.radius_ratio = tet_radius_ratio(p);
    m.edge_ratio = tet_edge_ratio(p);
    m.minimum_angle = tet_minimum_angle(p);
    m.collapse_ratio = tet_collapse_ratio(p);
    m.distortion = tet_distortion(p);
    m.inradius = tet_inradius(p);
    m.normalized_inradius = tet_normalized_inradius(p);
    m.equiangle_skew = tet_equiangle_skew(p);
    m.equivolume_skew = tet_equivolume_skew(p);
    m.squish_index = tet_squish_index(p);
    m.timestep = tet_timestep(p);
    m.relative_size_squared = tet_relative_size_squared(p, average_volume);
    m.shape_and_size = m.shape * m.relative_size_squared;
    return m;
}

double tet_metric_value(const TetMetrics& m, std::size_t index) {
    const double TetMetrics::*fields[] = {
        &TetMetrics::volume,         &TetMetrics::jacobian,
        &TetMetrics::scaled_jacobian, &TetMetrics::condition,
        &TetMetrics::shape,          &TetMetrics::mean_ratio,
        &TetMetrics::aspect_ratio,   &TetMetrics::aspect_frobenius,
        &TetMetrics::aspect_gamma,   &TetMetrics::radius_ratio,
        &TetMetrics::edge_ratio,     &TetMetrics::minimum_angle,
        &TetMetrics::collapse_ratio, &TetMetrics::distortion,
        &TetMetrics::inradius,       &TetMetrics::normalized_inradius,
        &TetMetrics::equiangle_skew, &TetMetrics::equivolume_skew,
        &TetMetrics::squish_index,   &TetMetrics::timestep,
        &TetMetrics::relative_size_squared, &TetMetrics::shape_and_size,
    };
    static_assert(std::size(fields) == tet_metric_names.size());
    if (index >= std::size(fields)) {
        throw std::invalid_argument("tet_metric_value: index " + std::to_string(index) +
                                    " out of range (" + std::to_string(std::size(fields)) +
                                    " metrics)");
    }
    return m.*fields[index];
}

}  // namespace hexsheet
