// Verdict-exact hex quality metrics; see quality_hex.h for what each metric means.
//
// The arithmetic deliberately follows Verdict 1.4.5 operation by operation (same sums in the
// same order, same thresholds, fmin/fmax where Verdict uses them because their NaN handling
// matters), so that the results agree with Verdict's to the last bit. Where a cheaper form is
// used instead it is noted why it gives the same bits.
#include <hexsheet/hex/quality_hex.h>

#include <cmath>
#include <stdexcept>

namespace hexsheet {
namespace {

// verdict.h: VERDICT_DBL_MIN (10 * DBL_EPSILON) and VERDICT_DBL_MAX.
constexpr double verdict_dbl_min = 2.2204460492503131e-15;
constexpr double verdict_dbl_max = 1e30;
constexpr double verdict_pi = 3.1415926535897932384626;
constexpr double one_third = 1.0 / 3.0;
constexpr double two_thirds = 2.0 / 3.0;
constexpr double four_thirds = 4.0 / 3.0;

using Points = std::array<Vec3, 8>;

// std::fmin / std::fmax with glibc's exact semantics (a NaN argument is ignored; for equal
// arguments the second is returned), written inline and branch-free because the libm calls
// are not inlined on x86-64 and Verdict's loops call them a lot.
inline double fmin(double a, double b) { return std::isnan(b) ? a : (a < b ? a : b); }
inline double fmax(double a, double b) { return std::isnan(b) ? a : (a > b ? a : b); }

// Verdict's closing clip of most metrics into [-1e30, 1e30]; a NaN becomes -1e30.
double clip(double value) {
    if (value > 0) return fmin(value, verdict_dbl_max);
    return fmax(value, -verdict_dbl_max);
}

// Verdict's safe_ratio: 1e30 whenever the denominator is tiny or the numerator huge.
double safe_ratio(double numerator, double denominator) {
    if (std::fabs(numerator) <= verdict_dbl_max && std::fabs(denominator) >= verdict_dbl_min) return numerator / denominator;
    return verdict_dbl_max;
}

// VerdictVector::normalize (1.4.5): scales to unit length and returns the old length, or
// sets the vector to zero and returns 0 when the length is <= 2 * VERDICT_DBL_MIN.
double normalize(Vec3& v) {
    const double magnitude = length(v);
    if (magnitude > verdict_dbl_min * 2.0) {
        v.x = v.x / magnitude;
        v.y = v.y / magnitude;
        v.z = v.z / magnitude;
        return magnitude;
    }
    v = Vec3{};
    return 0.0;
}

double degrees(double radians) { return radians * 180.0 / verdict_pi; }

// Neighbours of each corner, ordered so that the corner frame is right-handed for a
// positively oriented hex.
constexpr int corner_neighbours[8][3] = {{1, 3, 4}, {2, 0, 5}, {3, 1, 6}, {0, 2, 7}, {7, 5, 0}, {4, 6, 1}, {5, 7, 2}, {6, 4, 3}};

constexpr int edge_nodes[12][2] = {{0, 1}, {1, 2}, {2, 3}, {3, 0}, {4, 5}, {5, 6}, {6, 7}, {7, 4}, {0, 4}, {1, 5}, {2, 6}, {3, 7}};

constexpr int diagonal_nodes[4][2] = {{0, 6}, {2, 4}, {1, 7}, {3, 5}};

// Principal axis: sum of four (plus node - minus node) differences, accumulated pairwise in
// Verdict 1.4.5's order, e.g. X1 = (P1-P0) + (P2-P3) + (P5-P4) + (P6-P7).
// (Verdict's older "sum the plus nodes, then subtract the minus nodes" differs in the last bit.)
Vec3 signed_node_sum(const Points& q, const int (&plus)[4], const int (&minus)[4]) {
    return (q[plus[0]] - q[minus[0]]) + (q[plus[1]] - q[minus[1]]) + (q[plus[2]] - q[minus[2]]) + (q[plus[3]] - q[minus[3]]);
}

// Plus and minus nodes of each principal axis, then of the cross-derivative combinations used
// by taper, paired as Verdict pairs them. X1 and X3 pair the ends of parallel edges; X2 is
// written (P2-P0) + (P3-P1) + (P6-P4) + (P7-P5), the same sum paired across face diagonals.
constexpr int xi_plus[4] = {1, 2, 5, 6}, xi_minus[4] = {0, 3, 4, 7};
constexpr int eta_plus[4] = {2, 3, 6, 7}, eta_minus[4] = {0, 1, 4, 5};
constexpr int zeta_plus[4] = {4, 5, 6, 7}, zeta_minus[4] = {0, 1, 2, 3};
constexpr int xi_eta_plus[4] = {0, 2, 4, 6}, xi_eta_minus[4] = {1, 3, 5, 7};
constexpr int xi_zeta_plus[4] = {0, 3, 5, 6}, xi_zeta_minus[4] = {1, 2, 4, 7};
constexpr int eta_zeta_plus[4] = {0, 1, 6, 7}, eta_zeta_minus[4] = {2, 3, 4, 5};

// One sample of the Jacobian: three column vectors, their squared lengths and determinant.
struct Sample {
    Vec3 a, b, c;
    double la, lb, lc;
    double det;
};

Sample make_sample(const Vec3& a, const Vec3& b, const Vec3& c) {
    return {a, b, c, squared_length(a), squared_length(b), squared_length(c), triple_product(a, b, c)};
}

// The 9 Jacobian samples Verdict uses: the centre (principal axes) and the 8 corners.
struct Frames {
    Sample centre;
    std::array<Sample, 8> corners;
};

Frames make_frames(const Points& q) {
    Frames f;
    f.centre = make_sample(signed_node_sum(q, xi_plus, xi_minus), signed_node_sum(q, eta_plus, eta_minus),
                           signed_node_sum(q, zeta_plus, zeta_minus));
    for (int k = 0; k < 8; ++k) {
        const int* n = corner_neighbours[k];
        f.corners[k] = make_sample(q[n[0]] - q[k], q[n[1]] - q[k], q[n[2]] - q[k]);
    }
    return f;
}

// Verdict's elem_scaling + apply_elem_scaling_on_points: centroid to the origin, then divide
// by the bounding-box diagonal (unless that is below VERDICT_DBL_MIN).
struct ElementScale {
    Vec3 centre;
    double diagonal;
};

ElementScale element_scale(const HexPoints& p) {
    Vec3 low{verdict_dbl_max, verdict_dbl_max, verdict_dbl_max};
    Vec3 high{-verdict_dbl_max, -verdict_dbl_max, -verdict_dbl_max};
    Vec3 centre{0.0, 0.0, 0.0};
    for (const Vec3& v : p) {
        if (v.x < low.x) low.x = v.x;
        if (v.y < low.y) low.y = v.y;
        if (v.x > high.x) high.x = v.x;
        if (v.y > high.y) high.y = v.y;
        if (v.z < low.z) low.z = v.z;
        if (v.z > high.z) high.z = v.z;
        centre += v;
    }
    centre /= 8.0;
    double diagonal = length(high - low);
    if (diagonal < verdict_dbl_min) {
        centre = Vec3{0.0, 0.0, 0.0};
        diagonal = 1.0;
    }
    return {centre, diagonal};
}

Points scaled_points(const HexPoints& p, const ElementScale& scale) {
    Points q;
    for (int i = 0; i < 8; ++i) {
        q[i] = p[i];
        q[i] -= scale.centre;
        q[i] /= scale.diagonal;
    }
    return q;
}

Points scaled_points(const HexPoints& p) { return scaled_points(p, element_scale(p)); }

// det / (|a||b||c|) of the 9 samples (centre first); shared by scaled_jacobian and shear.
struct Normalised {
    std::array<double, 9> value;
};

Normalised normalised_dets(const Frames& f) {
    Normalised n;
    n.value[0] = f.centre.det / std::sqrt(f.centre.la * f.centre.lb * f.centre.lc);
    for (int k = 0; k < 8; ++k) {
        const Sample& s = f.corners[k];
        n.value[k + 1] = s.det / std::sqrt(s.la * s.lb * s.lc);
    }
    return n;
}

bool has_short_vector(const Sample& s) { return s.la <= verdict_dbl_min || s.lb <= verdict_dbl_min || s.lc <= verdict_dbl_min; }

// ---- metric kernels on shared data --------------------------------------------------------

double volume_of(const HexPoints& p) {
    static constexpr int faces[6][4] = {{0, 1, 5, 4}, {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}, {3, 2, 1, 0}, {4, 5, 6, 7}};
    const Vec3 centre = (p[0] + p[1] + p[2] + p[3] + p[4] + p[5] + p[6] + p[7]) * 0.125;
    double volume = 0.0;
    for (const auto& face : faces) {
        const Vec3 face_centre = (p[face[0]] + p[face[1]] + p[face[2]] + p[face[3]]) * 0.25;
        const Vec3 to_face = centre - face_centre;
        Vec3 side[4];
        for (int s = 0; s < 4; ++s) side[s] = centre - p[face[s]];
        for (int j = 0; j < 3; ++j) volume += dot(to_face, cross(side[j + 1], side[j])) / 6.0;
        volume += dot(to_face, cross(side[0], side[3])) / 6.0;
    }
    return clip(volume);
}

double jacobian_of(const Frames& unscaled) {
    double jacobian = verdict_dbl_max;
    const double centre = unscaled.centre.det / 64.0;
    if (centre < jacobian) jacobian = centre;
    for (const Sample& s : unscaled.corners)
        if (s.det < jacobian) jacobian = s.det;
    return clip(jacobian);
}

double scaled_jacobian_of(const Frames& scaled, const Normalised& n) {
    // Verdict returns as soon as it meets a short vector, in sample order; since that return
    // overrides any minimum found so far, testing all samples first is equivalent.
    if (has_short_vector(scaled.centre)) return verdict_dbl_max;
    for (const Sample& s : scaled.corners)
        if (has_short_vector(s)) return verdict_dbl_max;
    double minimum = verdict_dbl_max;
    for (double v : n.value)
        if (v < minimum) minimum = v;
    return clip(minimum);
}

double nodal_jacobian_ratio_of(const HexPoints& p) {
    // Verdict's hex_nodal_jacobians expands each corner determinant in absolute coordinates
    // through 2x2 minors of x and y; node k uses the nodes (a, b, c, d) below (k among them).
    static constexpr int nodes[8][4] = {{0, 1, 3, 4}, {0, 1, 2, 5}, {1, 2, 3, 6}, {0, 2, 3, 7},
                                        {0, 4, 5, 7}, {1, 4, 5, 6}, {2, 5, 6, 7}, {3, 4, 6, 7}};
    auto minor = [&p](int i, int j) { return p[i].x * p[j].y - p[j].x * p[i].y; };
    double minimum = verdict_dbl_max;
    double maximum = -verdict_dbl_max;
    for (const auto& n : nodes) {
        const int a = n[0], b = n[1], c = n[2], d = n[3];
        const double ab = minor(a, b), ac = minor(a, c), ad = minor(a, d);
        const double bc = minor(b, c), bd = minor(b, d), cd = minor(c, d);
        const double det = (-bc + bd - cd) * p[a].z + (ac - ad + cd) * p[b].z + (-ab + ad - bd) * p[c].z + (ab - ac + bc) * p[d].z;
        minimum = fmin(minimum, det);
        maximum = fmax(maximum, det);
    }
    if (maximum <= verdict_dbl_min) return -verdict_dbl_max;
    return minimum / maximum;
}

// Frobenius condition number |A| |adj A| / det of one corner (Verdict's condition_comp).
double corner_condition(const Sample& s) {
    if (s.det <= verdict_dbl_min) return verdict_dbl_max;
    const double term1 = s.la + s.lb + s.lc;
    const Vec3 ab = cross(s.a, s.b), bc = cross(s.b, s.c), ca = cross(s.c, s.a);
    const double term2 = dot(ab, ab) + dot(bc, bc) + dot(ca, ca);
    return std::sqrt(term1 * term2) / s.det;
}

std::array<double, 8> corner_conditions(const Frames& scaled) {
    std::array<double, 8> c;
    for (int k = 0; k < 8; ++k) c[k] = corner_condition(scaled.corners[k]);
    return c;
}

double max_aspect_frobenius_of(const std::array<double, 8>& c) {
    double condition = c[0];
    for (int k = 1; k < 8; ++k)
        if (c[k] > condition) condition = c[k];
    if (condition >= verdict_dbl_max) return verdict_dbl_max;
    if (condition <= -verdict_dbl_max) return -verdict_dbl_max;
    return condition / 3.0;
}

double med_aspect_frobenius_of(const std::array<double, 8>& c) {
    double sum = c[0];
    for (int k = 1; k < 8; ++k) sum += c[k];
    if (sum >= verdict_dbl_max) return verdict_dbl_max;
    if (sum <= -verdict_dbl_max) return -verdict_dbl_max;
    return sum / 24.0;
}

// Verdict evaluates 3 det^(2/3) / (|a|^2 + |b|^2 + |c|^2) at every corner. pow dominates the
// cost, so the corners are first ranked by det^2 / S^3 (the cube of the same quantity up to a
// constant, a few roundings from exact), and pow is taken only for corners within 1e-13 of the
// smallest key: every other corner is provably larger, so the minimum keeps its bits.
double shape_of(const Frames& scaled) {
    double key[8];
    double min_key = 0.0;
    for (int k = 0; k < 8; ++k) {
        const Sample& s = scaled.corners[k];
        if (!(s.det > verdict_dbl_min)) return 0.0;  // Verdict returns 0 at the first such corner
        const double sum = s.la + s.lb + s.lc;
        key[k] = s.det * s.det / (sum * sum * sum);
        if (k == 0 || key[k] < min_key) min_key = key[k];
    }
    const double threshold = min_key * (1.0 + 1e-13);
    double minimum = 1.0;
    int done[8];
    int done_count = 0;
    for (int k = 0; k < 8; ++k) {
        // keys that are NaN (from non-finite input) also take the exact path
        if (key[k] > threshold) continue;
        const Sample& s = scaled.corners[k];
        bool duplicate = false;  // regular grids repeat corners bit for bit
        for (int i = 0; i < done_count; ++i) {
            const Sample& t = scaled.corners[done[i]];
            if (t.det == s.det && t.la == s.la && t.lb == s.lb && t.lc == s.lc) duplicate = true;
        }
        if (duplicate) continue;
        done[done_count++] = k;
        const double shape = 3 * std::pow(s.det, two_thirds) / (s.la + s.lb + s.lc);
        if (shape < minimum) minimum = shape;
    }
    if (minimum <= verdict_dbl_min) minimum = 0.0;
    return clip(minimum);
}

double shear_of(const Frames& scaled, const Normalised& n) {
    double minimum = 1.0;
    for (int k = 0; k < 8; ++k) {
        const Sample& s = scaled.corners[k];
        if (has_short_vector(s)) return 0.0;
        if (s.det < verdict_dbl_min) return 0.0;
        minimum = fmin(n.value[k + 1], minimum);
    }
    if (minimum <= verdict_dbl_min) minimum = 0.0;
    return clip(minimum);
}

// Edge and body-diagonal data of the bbox-scaled hex, in the two forms Verdict uses: edge_ratio
// scales the edge vectors before squaring them, stretch and diagonal scale the lengths of the
// unscaled vectors. (The two differ in the last bit, so both are kept.) Verdict takes sqrt and
// divides by the scale before its min/max; both are monotone under correct rounding, so taking
// the extremes of the squared lengths first gives the same bits with 4 sqrt instead of 16.
struct EdgeLengths {
    std::array<double, 12> scaled_edge2;  // |e / s|^2
    double shortest_edge;                 // min |e| / s
    double shortest_diagonal;             // min |d| / s
    double longest_diagonal;              // max |d| / s
};

EdgeLengths edge_lengths(const HexPoints& p, double scale) {
    EdgeLengths e;
    double min_edge2 = 0.0;
    for (int i = 0; i < 12; ++i) {
        const Vec3 v = p[edge_nodes[i][1]] - p[edge_nodes[i][0]];
        e.scaled_edge2[i] = squared_length(v / scale);
        const double l2 = squared_length(v);
        min_edge2 = i == 0 ? l2 : fmin(min_edge2, l2);
    }
    double min_diagonal2 = 0.0, max_diagonal2 = 0.0;
    for (int i = 0; i < 4; ++i) {
        const double l2 = squared_length(p[diagonal_nodes[i][1]] - p[diagonal_nodes[i][0]]);
        min_diagonal2 = i == 0 ? l2 : fmin(min_diagonal2, l2);
        max_diagonal2 = i == 0 ? l2 : fmax(max_diagonal2, l2);
    }
    e.shortest_edge = std::sqrt(min_edge2) / scale;
    e.shortest_diagonal = std::sqrt(min_diagonal2) / scale;
    e.longest_diagonal = std::sqrt(max_diagonal2) / scale;
    return e;
}

double edge_ratio_of(const EdgeLengths& e) {
    // Pairwise min/max as Verdict writes them; its maximum ends up over the first six edges.
    double pair_min[6], pair_max[6];
    for (int i = 0; i < 6; ++i) {
        const double u = e.scaled_edge2[2 * i], v = e.scaled_edge2[2 * i + 1];
        if (u < v) {
            pair_min[i] = u;
            pair_max[i] = v;
        } else {
            pair_min[i] = v;
            pair_max[i] = u;
        }
    }
    double m2 = pair_min[0] < pair_min[1] ? pair_min[0] : pair_min[1];
    for (int i = 2; i < 6; ++i) m2 = m2 < pair_min[i] ? m2 : pair_min[i];
    if (m2 < verdict_dbl_min) return verdict_dbl_max;
    double big2 = pair_max[0] > pair_max[1] ? pair_max[0] : pair_max[1];
    big2 = big2 > pair_max[2] ? big2 : pair_max[2];
    return clip(std::sqrt(big2 / m2));
}

double stretch_of(const EdgeLengths& e) { return clip(std::sqrt(3.0) * safe_ratio(e.shortest_edge, e.longest_diagonal)); }

double diagonal_of(const EdgeLengths& e) { return clip(safe_ratio(e.shortest_diagonal, e.longest_diagonal)); }

double max_edge_ratio_of(const Frames& scaled) {
    const double l1 = length(scaled.centre.a), l2 = length(scaled.centre.b), l3 = length(scaled.centre.c);
    const double r12 = safe_ratio(fmax(l1, l2), fmin(l1, l2));
    const double r13 = safe_ratio(fmax(l1, l3), fmin(l1, l3));
    const double r23 = safe_ratio(fmax(l2, l3), fmin(l2, l3));
    return clip(fmax(r12, fmax(r13, r23)));
}

double skew_of(const Frames& scaled) {
    Vec3 x1 = scaled.centre.a, x2 = scaled.centre.b, x3 = scaled.centre.c;
    if (normalize(x1) <= verdict_dbl_min) return verdict_dbl_max;
    if (normalize(x2) <= verdict_dbl_min) return verdict_dbl_max;
    if (normalize(x3) <= verdict_dbl_min) return verdict_dbl_max;
    const double s12 = std::fabs(dot(x1, x2));
    const double s13 = std::fabs(dot(x1, x3));
    const double s23 = std::fabs(dot(x2, x3));
    return clip(fmax(s12, fmax(s13, s23)));
}

double taper_of(const Points& q, const Frames& scaled) {
    const double l1 = length(scaled.centre.a), l2 = length(scaled.centre.b), l3 = length(scaled.centre.c);
    const double l12 = length(signed_node_sum(q, xi_eta_plus, xi_eta_minus));
    const double l13 = length(signed_node_sum(q, xi_zeta_plus, xi_zeta_minus));
    const double l23 = length(signed_node_sum(q, eta_zeta_plus, eta_zeta_minus));
    const double t1 = std::fabs(safe_ratio(l12, fmin(l1, l2)));
    const double t2 = std::fabs(safe_ratio(l13, fmin(l1, l3)));
    const double t3 = std::fabs(safe_ratio(l23, fmin(l2, l3)));
    return clip(fmax(t1, fmax(t2, t3)));
}

// Numerator |G|^2 - |J|^4 / 3 of Verdict's oddy_comp (the determinant is Sample::det).
double oddy_numerator(const Sample& s) {
    const double g11 = s.la, g22 = s.lb, g33 = s.lc;
    const double g12 = dot(s.a, s.b), g13 = dot(s.a, s.c), g23 = dot(s.b, s.c);
    const double norm_g2 = g11 * g11 + 2.0 * g12 * g12 + 2.0 * g13 * g13 + g22 * g22 + 2.0 * g23 * g23 + g33 * g33;
    const double norm_j2 = g11 + g22 + g33;
    return norm_g2 - one_third * norm_j2 * norm_j2;
}

// Maximum of numerator / det^(4/3) over the centre and the 8 corners, as Verdict's hex_oddy,
// with pow taken only where needed (see shape_of): a sample with det <= 2.2e-15 makes Verdict's
// result 1e30 whatever the others are (its value is 1e30 and the result is clipped to 1e30);
// samples with a non-positive numerator never beat the starting value 0; the rest are ranked
// by (numerator / det)^3 / det, the cube of the oddy value up to a few roundings.
double oddy_of(const Frames& unscaled) {
    const Sample* samples[9] = {&unscaled.centre};
    for (int k = 0; k < 8; ++k) samples[k + 1] = &unscaled.corners[k];
    double numerator[9], key[9];
    double max_key = 0.0;
    bool any_positive = false, exact_all = false;
    for (int k = 0; k < 9; ++k) {
        const Sample& s = *samples[k];
        if (!(s.det > verdict_dbl_min)) return verdict_dbl_max;
        numerator[k] = oddy_numerator(s);
        if (!(numerator[k] > 0)) {
            key[k] = 0.0;
            continue;
        }
        const double ratio = numerator[k] / s.det;
        key[k] = ratio * ratio * ratio / s.det;
        if (!std::isfinite(key[k])) exact_all = true;
        if (!any_positive || key[k] > max_key) max_key = key[k];
        any_positive = true;
    }
    if (!any_positive) return clip(0.0);
    const double threshold = max_key * (1.0 - 1e-13);
    double oddy = 0.0;
    int done[9];
    int done_count = 0;
    for (int k = 0; k < 9; ++k) {
        if (!(numerator[k] > 0)) continue;
        if (!exact_all && key[k] < threshold) continue;
        const Sample& s = *samples[k];
        bool duplicate = false;  // regular grids repeat corners bit for bit
        for (int i = 0; i < done_count; ++i)
            if (numerator[done[i]] == numerator[k] && samples[done[i]]->det == s.det) duplicate = true;
        if (duplicate) continue;
        done[done_count++] = k;
        const double current = numerator[k] / std::pow(s.det, four_thirds);
        if (current > oddy) oddy = current;
    }
    return clip(oddy);
}

// Verdict's VerdictVector::interior_angle, in degrees.
double interior_angle(const Vec3& u, const Vec3& v) {
    double cosine = 0.0;
    double angle = 0.0;
    const double lu = length(u);
    const double lv = lu > 0 ? length(v) : 0.0;
    if (lu > 0 && lv > 0) cosine = dot(u, v) / (lu * lv);
    if (cosine > 1.0 && cosine < 1.0001)
        angle = std::acos(1.0);
    else if (cosine < -1.0 && cosine > -1.0001)
        angle = std::acos(-1.0);
    else if (cosine >= -1.0 && cosine <= 1.0)
        angle = std::acos(cosine);
    return (angle * 180.) / verdict_pi;
}

// Verdict's tri_minimum_angle (largest == false) / tri_maximum_angle (largest == true).
double triangle_extreme_angle(const Vec3& c0, const Vec3& c1, const Vec3& c2, bool largest) {
    const Vec3 side0 = c1 - c0, side1 = c2 - c1, side2 = c2 - c0, side3 = -side1;
    const double l[3] = {squared_length(side0), squared_length(side1), squared_length(side2)};
    if (l[0] == 0.0 || l[1] == 0.0 || l[2] == 0.0) return 0.0;
    int pick = 0;
    if (largest ? l[1] > l[0] : l[1] < l[0]) pick = 1;
    if (largest ? l[2] > l[pick] : l[2] < l[pick]) pick = 2;
    double angle;
    if (pick == 0)
        angle = interior_angle(side2, side1);
    else if (pick == 1)
        angle = interior_angle(side0, side2);
    else
        angle = interior_angle(side0, side3);
    return clip(angle);
}

// Whether Verdict's signed_corner_areas of a face (edges e) has a negative entry: the corner
// cross products projected on the unit normal of (e0 - e2) x (e1 - e3). Only the signs are
// needed, and they are those of the projections on the unnormalised normal unless a
// projection is within round-off of zero; only then is Verdict's normalisation repeated.
bool has_negative_corner_area(const Vec3 (&e)[4]) {
    const Vec3 normal = cross(e[0] - e[2], e[1] - e[3]);
    if (!(length(normal) > verdict_dbl_min * 2.0)) return false;  // normalize() zeroes it
    const Vec3 corner[4] = {cross(e[3], e[0]), cross(e[0], e[1]), cross(e[1], e[2]), cross(e[2], e[3])};
    bool certain = true;
    for (const Vec3& c : corner) {
        const double area = dot(normal, c);
        const double size = std::fabs(normal.x * c.x) + std::fabs(normal.y * c.y) + std::fabs(normal.z * c.z);
        if (std::fabs(area) > 1e-10 * size) {
            if (area < 0) return true;
        } else {
            certain = false;
        }
    }
    if (certain) return false;
    Vec3 unit = normal;
    normalize(unit);
    for (const Vec3& c : corner)
        if (dot(unit, c) < 0) return true;
    return false;
}

double equiangle_skew_of(const HexPoints& p) {
    static constexpr int faces[6][4] = {{0, 1, 5, 4}, {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}, {4, 5, 6, 7}, {3, 2, 1, 0}};
    // Verdict takes acos of each of the 24 corner cosines. acos is decreasing, so the extreme
    // angles come from the extreme cosines and three acos calls suffice: the smallest angle
    // of all faces, the largest angle of the faces with no negative corner area, and the
    // largest angle of those with one (reported by Verdict as 360 - angle).
    double min_angle = 360.0;
    double max_angle = 0.0;
    // Cosines lie in [-1, 1]; -2 / 2 mark "none yet" for a maximum / minimum.
    double max_cosine = -2.0, min_cosine_positive = 2.0, max_min_cosine_negative = -2.0;
    for (const auto& face : faces) {
        const Vec3& c0 = p[face[0]];
        const Vec3& c1 = p[face[1]];
        const Vec3& c2 = p[face[2]];
        const Vec3& c3 = p[face[3]];
        if (c3 == c2) {  // collapsed quad: Verdict measures the triangle 0-1-2
            const double face_min = triangle_extreme_angle(c0, c1, c2, false);
            const double face_max = triangle_extreme_angle(c0, c1, c2, true);
            if (face_min < min_angle) min_angle = face_min;
            if (face_max > max_angle) max_angle = face_max;
            continue;
        }
        const Vec3 e[4] = {c1 - c0, c2 - c1, c3 - c2, c0 - c3};
        const double l[4] = {length(e[0]), length(e[1]), length(e[2]), length(e[3])};
        if (l[0] <= verdict_dbl_min || l[1] <= verdict_dbl_min || l[2] <= verdict_dbl_min || l[3] <= verdict_dbl_min)
            continue;  // Verdict reports (360, 0), which changes neither extreme
        double face_max_cosine = -2.0, face_min_cosine = 2.0;
        for (int i = 0; i < 4; ++i) {
            const int j = (i + 1) % 4;
            const double cosine = -dot(e[i], e[j]) / (l[i] * l[j]);
            // outside [-1, 1] (or NaN) acos gives NaN, which Verdict's fmin/fmax skip
            const bool valid = cosine >= -1.0 && cosine <= 1.0;
            const double for_max = valid ? cosine : -2.0;
            const double for_min = valid ? cosine : 2.0;
            face_max_cosine = for_max > face_max_cosine ? for_max : face_max_cosine;
            face_min_cosine = for_min < face_min_cosine ? for_min : face_min_cosine;
        }
        const bool face_has_cosine = face_max_cosine >= -1.0;
        const bool negative = has_negative_corner_area(e);
        if (!face_has_cosine) {
            // Verdict's face minimum is then 360 rad (never below 360 deg); its maximum is 0,
            // or 360 - 0 with a negative area.
            if (negative && 360.0 > max_angle) max_angle = 360.0;
            continue;
        }
        if (face_max_cosine > max_cosine) max_cosine = face_max_cosine;
        if (negative) {
            if (face_min_cosine > max_min_cosine_negative) max_min_cosine_negative = face_min_cosine;
        } else {
            if (face_min_cosine < min_cosine_positive) min_cosine_positive = face_min_cosine;
        }
    }
    if (max_cosine >= -1.0) {
        const double angle = degrees(std::acos(max_cosine));
        if (angle < min_angle) min_angle = angle;
    }
    if (min_cosine_positive <= 1.0) {
        const double angle = degrees(std::acos(min_cosine_positive));
        if (angle > max_angle) max_angle = angle;
    }
    if (max_min_cosine_negative >= -1.0) {
        const double angle = 360 - degrees(std::acos(max_min_cosine_negative));
        if (angle > max_angle) max_angle = angle;
    }
    const double skew_max = (max_angle - 90.0) / 90.0;
    const double skew_min = (90.0 - min_angle) / 90.0;
    return skew_max > skew_min ? skew_max : skew_min;
}

double dimension_of(const HexPoints& p) {
    // Flanagan-Belytschko gradient of the volume with respect to the nodes, in Pronto's
    // expansion; node k uses its neighbours (a, b, c, e, f, h) from this table.
    static constexpr int nbr[8][6] = {{1, 2, 3, 4, 5, 7}, {2, 3, 0, 5, 6, 4}, {3, 0, 1, 6, 7, 5}, {0, 1, 2, 7, 4, 6},
                                      {7, 6, 5, 0, 3, 1}, {4, 7, 6, 1, 0, 2}, {5, 4, 7, 2, 1, 3}, {6, 5, 4, 3, 2, 0}};
    double u[8], v[8], w[8];  // two coordinate arrays feed each gradient component
    double gradient[3][8];
    for (int component = 0; component < 3; ++component) {
        // component 0 (d/dx) uses (y, z), 1 uses (z, x), 2 uses (x, y)
        for (int i = 0; i < 8; ++i) {
            u[i] = component == 0 ? p[i].y : (component == 1 ? p[i].z : p[i].x);
            v[i] = component == 0 ? p[i].z : (component == 1 ? p[i].x : p[i].y);
        }
        for (int k = 0; k < 8; ++k) {
            const int a = nbr[k][0], b = nbr[k][1], c = nbr[k][2], e = nbr[k][3], f = nbr[k][4], h = nbr[k][5];
            const double d_ac = v[a] - v[c], d_ea = v[e] - v[a], d_ce = v[c] - v[e];
            gradient[component][k] = (u[a] * (v[f] - v[b] - d_ce) + u[b] * d_ac + u[c] * (v[b] - v[h] - d_ea) +
                                      u[e] * (v[h] - v[f] - d_ac) + u[f] * d_ea + u[h] * d_ce) /
                                     12.0;
        }
    }
    for (int i = 0; i < 8; ++i) w[i] = p[i].x;
    double volume = w[0] * gradient[0][0];
    for (int i = 1; i < 8; ++i) volume += w[i] * gradient[0][i];
    double norm2 = 0.0;
    bool first = true;
    for (const auto& g : gradient)
        for (double gi : g) {
            norm2 = first ? gi * gi : norm2 + gi * gi;
            first = false;
        }
    return std::sqrt(.5 * (volume * volume) / norm2);
}

// Derivatives of the 8 trilinear shape functions at the 2x2x2 Gauss points, built exactly as
// Verdict's GaussIntegration does (same constants, same products), at compile time.
struct GaussDerivatives {
    // [node][Gauss point]: node-major so that all 8 Gauss points are updated together
    double d_xi[8][8], d_eta[8][8], d_zeta[8][8];
};

constexpr GaussDerivatives make_gauss_derivatives() {
    constexpr double point[2] = {-0.577350269189626, 0.577350269189626};
    constexpr double sign[8][3] = {{-1., -1., -1.}, {1., -1., -1.}, {1., 1., -1.}, {-1., 1., -1.},
                                   {-1., -1., 1.},  {1., -1., 1.},  {1., 1., 1.},  {-1., 1., 1.}};
    GaussDerivatives g{};
    int ife = 0;
    for (int i = 0; i < 2; ++i)
        for (int j = 0; j < 2; ++j)
            for (int k = 0; k < 2; ++k, ++ife)
                for (int n = 0; n < 8; ++n) {
                    const double t1 = 1 + sign[n][0] * point[i];
                    const double t2 = 1 + sign[n][1] * point[j];
                    const double t3 = 1 + sign[n][2] * point[k];
                    g.d_xi[n][ife] = 0.125 * sign[n][0] * t2 * t3;
                    g.d_eta[n][ife] = 0.125 * sign[n][1] * t1 * t3;
                    g.d_zeta[n][ife] = 0.125 * sign[n][2] * t1 * t2;
                }
    return g;
}

constexpr GaussDerivatives gauss_derivatives = make_gauss_derivatives();

double distortion_of(const HexPoints& p) {
    // Jacobian columns at the 8 Gauss points, each accumulated over the nodes in Verdict's order
    // (node 0 first, starting from 0); the 8 points are independent, so they run side by side.
    double column[9][8] = {};
    for (int n = 0; n < 8; ++n) {
        const double* coordinate[3] = {&p[n].x, &p[n].y, &p[n].z};
        for (int axis = 0; axis < 3; ++axis) {
            const double v = *coordinate[axis];
            for (int ife = 0; ife < 8; ++ife) {
                column[axis][ife] += gauss_derivatives.d_xi[n][ife] * v;
                column[3 + axis][ife] += gauss_derivatives.d_eta[n][ife] * v;
                column[6 + axis][ife] += gauss_derivatives.d_zeta[n][ife] * v;
            }
        }
    }
    double minimum = verdict_dbl_max;
    double volume = 0.0;
    for (int ife = 0; ife < 8; ++ife) {
        const Vec3 xi{column[0][ife], column[1][ife], column[2][ife]};
        const Vec3 eta{column[3][ife], column[4][ife], column[5][ife]};
        const Vec3 zeta{column[6][ife], column[7][ife], column[8][ife]};
        const double jacobian = triple_product(xi, eta, zeta);
        if (minimum > jacobian) minimum = jacobian;
        volume += 1.0 * jacobian;  // Gauss weight 1 x 1 x 1
    }
    // At a node the shape-function derivatives are +-0.5 on the two nodes of each parametric
    // edge through it and 0 elsewhere, so Verdict's 8-term sums reduce to half edge vectors
    // (scaling by 0.5 is exact, adding zeros changes nothing).
    static constexpr int axis_pairs[8][3][2] = {{{0, 1}, {0, 3}, {0, 4}}, {{0, 1}, {1, 2}, {1, 5}}, {{3, 2}, {1, 2}, {2, 6}},
                                                {{3, 2}, {0, 3}, {3, 7}}, {{4, 5}, {4, 7}, {0, 4}}, {{4, 5}, {5, 6}, {1, 5}},
                                                {{7, 6}, {5, 6}, {2, 6}}, {{7, 6}, {4, 7}, {3, 7}}};
    for (const auto& pairs : axis_pairs) {
        const Vec3 xi = 0.5 * p[pairs[0][1]] + -0.5 * p[pairs[0][0]];
        const Vec3 eta = 0.5 * p[pairs[1][1]] + -0.5 * p[pairs[1][0]];
        const Vec3 zeta = 0.5 * p[pairs[2][1]] + -0.5 * p[pairs[2][0]];
        const double jacobian = triple_product(xi, eta, zeta);
        if (minimum > jacobian) minimum = jacobian;
    }
    double distortion = verdict_dbl_max;
    if (std::fabs(volume) > 0.0) distortion = minimum / volume * 8.;
    if (distortion > verdict_dbl_max) return verdict_dbl_max;
    if (distortion < -verdict_dbl_max) return -verdict_dbl_max;
    if (std::isnan(distortion)) return verdict_dbl_max;
    return distortion;
}

double timestep_of(double dimension, const HexMaterial& m) {
    const double modulus = m.youngs_modulus * (1 - m.poissons_ratio) / ((1 - 2 * m.poissons_ratio) * (1 + m.poissons_ratio));
    return dimension / std::sqrt(modulus / m.density);
}

double relative_size_squared_of(const Frames& unscaled, double average_volume) {
    // hex_get_weight: a cube of the average volume as the reference Jacobian.
    Vec3 w1{}, w2{}, w3{};
    if (average_volume != 0) {
        w1 = Vec3{1, 0, 0};
        w2 = Vec3{0, 1, 0};
        w3 = Vec3{0, 0, 1};
        const double scale = std::pow(average_volume / triple_product(w1, w2, w3), one_third);
        w1 *= scale;
        w2 *= scale;
        w3 *= scale;
    }
    const double det_w = triple_product(w1, w2, w3);
    if (det_w < verdict_dbl_min) return 0.0;
    double det_sum = 0.0;
    for (const Sample& s : unscaled.corners) det_sum += s.det;
    double size = 0.0;
    if (det_sum > verdict_dbl_min) {
        double tau = det_sum / (8 * det_w);
        tau = fmin(tau, 1.0 / tau);
        size = tau * tau;
    }
    return clip(size);
}

}  // namespace

// ---- public single-metric functions ---------------------------------------------------------

double hex_volume(const HexPoints& p) { return volume_of(p); }

double hex_jacobian(const HexPoints& p) { return jacobian_of(make_frames(p)); }

double hex_scaled_jacobian(const HexPoints& p) {
    const Frames scaled = make_frames(scaled_points(p));
    return scaled_jacobian_of(scaled, normalised_dets(scaled));
}

double hex_nodal_jacobian_ratio(const HexPoints& p) { return nodal_jacobian_ratio_of(p); }

double hex_condition(const HexPoints& p) { return hex_max_aspect_frobenius(p); }

double hex_shape(const HexPoints& p) { return shape_of(make_frames(scaled_points(p))); }

double hex_shear(const HexPoints& p) {
    const Frames scaled = make_frames(scaled_points(p));
    return shear_of(scaled, normalised_dets(scaled));
}

double hex_edge_ratio(const HexPoints& p) { return edge_ratio_of(edge_lengths(p, element_scale(p).diagonal)); }

double hex_max_edge_ratio(const HexPoints& p) { return max_edge_ratio_of(make_frames(scaled_points(p))); }

double hex_max_aspect_frobenius(const HexPoints& p) { return max_aspect_frobenius_of(corner_conditions(make_frames(scaled_points(p)))); }

double hex_med_aspect_frobenius(const HexPoints& p) { return med_aspect_frobenius_of(corner_conditions(make_frames(scaled_points(p)))); }

double hex_oddy(const HexPoints& p) { return oddy_of(make_frames(p)); }

double hex_skew(const HexPoints& p) { return skew_of(make_frames(scaled_points(p))); }

double hex_equiangle_skew(const HexPoints& p) { return equiangle_skew_of(p); }

double hex_taper(const HexPoints& p) {
    const Points q = scaled_points(p);
    return taper_of(q, make_frames(q));
}

double hex_stretch(const HexPoints& p) { return stretch_of(edge_lengths(p, element_scale(p).diagonal)); }

double hex_diagonal(const HexPoints& p) { return diagonal_of(edge_lengths(p, element_scale(p).diagonal)); }

double hex_dimension(const HexPoints& p) { return dimension_of(p); }

double hex_distortion(const HexPoints& p) { return distortion_of(p); }

double hex_timestep(const HexPoints& p, const HexMaterial& material) { return timestep_of(dimension_of(p), material); }

double hex_relative_size_squared(const HexPoints& p, double average_volume) {
    return relative_size_squared_of(make_frames(p), average_volume);
}

double hex_shape_and_size(const HexPoints& p, double average_volume) {
    return clip(hex_relative_size_squared(p, average_volume) * hex_shape(p));
}

double hex_shear_and_size(const HexPoints& p, double average_volume) {
    return clip(hex_shear(p) * hex_relative_size_squared(p, average_volume));
}

// ---- all at once ------------------------------------------------------------------------------

HexMetrics hex_metrics(const HexPoints& p, double average_volume, const HexMaterial& material) {
    const Frames unscaled = make_frames(p);
    const ElementScale scale = element_scale(p);
    const Points q = scaled_points(p, scale);
    const Frames scaled = make_frames(q);
    const Normalised normalised = normalised_dets(scaled);
    const std::array<double, 8> conditions = corner_conditions(scaled);
    const EdgeLengths edges = edge_lengths(p, scale.diagonal);

    HexMetrics m;
    m.volume = volume_of(p);
    m.jacobian = jacobian_of(unscaled);
    m.scaled_jacobian = scaled_jacobian_of(scaled, normalised);
    m.nodal_jacobian_ratio = nodal_jacobian_ratio_of(p);
    m.max_aspect_frobenius = max_aspect_frobenius_of(conditions);
    m.condition = m.max_aspect_frobenius;
    m.shape = shape_of(scaled);
    m.shear = shear_of(scaled, normalised);
    m.edge_ratio = edge_ratio_of(edges);
    m.max_edge_ratio = max_edge_ratio_of(scaled);
    m.med_aspect_frobenius = med_aspect_frobenius_of(conditions);
    m.oddy = oddy_of(unscaled);
    m.skew = skew_of(scaled);
    m.equiangle_skew = equiangle_skew_of(p);
    m.taper = taper_of(q, scaled);
    m.stretch = stretch_of(edges);
    m.diagonal = diagonal_of(edges);
    m.dimension = dimension_of(p);
    m.distortion = distortion_of(p);
    m.timestep = timestep_of(m.dimension, material);
    m.relative_size_squared = relative_size_squared_of(unscaled, average_volume);
    m.shape_and_size = clip(m.relative_size_squared * m.shape);
    m.shear_and_size = clip(m.shear * m.relative_size_squared);
    return m;
}

double hex_metric_value(const HexMetrics& m, std::size_t index) {
    switch (index) {
        case 0:
            return m.volume;
        case 1:
            return m.jacobian;
        case 2:
            return m.scaled_jacobian;
        case 3:
            return m.nodal_jacobian_ratio;
        case 4:
            return m.condition;
        case 5:
            return m.shape;
        case 6:
            return m.shear;
        case 7:
            return m.edge_ratio;
        case 8:
            return m.max_edge_ratio;
        case 9:
            return m.max_aspect_frobenius;
        case 10:
            return m.med_aspect_frobenius;
        case 11:
            return m.oddy;
        case 12:
            return m.skew;
        case 13:
            return m.equiangle_skew;
        case 14:
            return m.taper;
        case 15:
            return m.stretch;
        case 16:
            return m.diagonal;
        case 17:
            return m.dimension;
        case 18:
            return m.distortion;
        case 19:
            return m.timestep;
        case 20:
            return m.relative_size_squared;
        case 21:
            return m.shape_and_size;
        case 22:
            return m.shear_and_size;
        default:
            throw std::invalid_argument("hex_metric_value: index out of range");
    }
}

}  // namespace hexsheet
