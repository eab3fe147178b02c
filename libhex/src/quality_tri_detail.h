// Internal helpers shared by the Verdict-exact quality metrics (quality_quad.cpp,
// quality_tet.cpp): Verdict's constants, its clamping idioms, its vector normalisation, its
// per-element bounding-box scaling and the few triangle metrics that Verdict applies to a
// quadrilateral whose last two corners coincide.
//
// Not a public header. Everything here reproduces Verdict 1.4.5's floating-point behaviour,
// including the order of operations, because the metrics are compared with Verdict's output
// to 1e-9; "simplifying" an expression here can move a result across a threshold.
#pragma once

#include <hexsheet/hex/vec3.h>

#include <cmath>
#include <cstddef>

namespace hexsheet::quality_detail {

/// Verdict's "large" sentinel (VERDICT_DBL_MAX in verdict.h).
inline constexpr double sentinel_max = 1.0e30;
/// Verdict's degeneracy threshold (VERDICT_DBL_MIN = 10 * DBL_EPSILON in verdict.h).
inline constexpr double degenerate_min = 2.2204460492503131e-15;
inline constexpr double pi = 3.1415926535897932384626;

// Correctly rounded, hence equal to std::sqrt of 2, 3 and 6.
inline constexpr double sqrt2 = 1.41421356237309504880;
inline constexpr double sqrt3 = 1.73205080756887729353;
inline constexpr double sqrt6 = 2.44948974278317809820;
inline constexpr double one_third = 1.0 / 3.0;
inline constexpr double two_thirds = 2.0 / 3.0;

/// Verdict's usual exit clamp: positive values are capped at +1e30, everything else is
/// floored at -1e30. std::fmax ignores a NaN operand, so a NaN comes out as -1e30; Verdict
/// relies on that (e.g. a 0/0 quad aspect ratio is -1e30), so the asymmetry is deliberate.
inline double clamp_signed(double value) {
    if (value > 0) {
        return std::fmin(value, sentinel_max);
    }
    return std::fmax(value, -sentinel_max);
}

/// Verdict's `fix_range` (tet metrics): NaN and +inf become +1e30, -inf becomes -1e30.
inline double fix_range(double value) {
    if (std::isnan(value)) {
        return sentinel_max;
    }
    if (value >= sentinel_max) {
        return sentinel_max;
    }
    if (value <= -sentinel_max) {
        return -sentinel_max;
    }
    return value;
}

/// VerdictVector::normalize(): vectors no longer than 2 * degenerate_min (4.4e-15, an absolute
/// length) become the zero vector and report length 0; others are divided by their length,
/// which is returned. (Stored Verdict sources differ here -- "!= 0", "> DBL_EPSILON" -- the
/// 1.4.5 reference values need this threshold: a 1 x 1e-15 quad has area 0.)
inline double normalize(Vec3& v) {
    const double magnitude = length(v);
    if (magnitude > degenerate_min * 2.0) {
        v.x = v.x / magnitude;
        v.y = v.y / magnitude;
        v.z = v.z / magnitude;
        return magnitude;
    }
    v = Vec3{};
    return 0.0;
}

/// The characteristic size Verdict divides by before thresholding (`elem_scaling`): the centre
/// (mean of the points) and the diagonal length of the axis-aligned bounding box. When the
/// diagonal is below degenerate_min the centre is the origin and the scale is 1.
struct ElementScale {
    Vec3 center;
    double scale = 1.0;
};

template <std::size_t N>
ElementScale element_scale(const Vec3 (&points)[N]) {
    Vec3 low{sentinel_max, sentinel_max, sentinel_max};
    Vec3 high{-sentinel_max, -sentinel_max, -sentinel_max};
    Vec3 center{0.0, 0.0, 0.0};
    for (const Vec3& p : points) {
        if (p.x < low.x) low.x = p.x;
        if (p.y < low.y) low.y = p.y;
        if (p.x > high.x) high.x = p.x;
        if (p.y > high.y) high.y = p.y;
        if (p.z < low.z) low.z = p.z;
        if (p.z > high.z) high.z = p.z;
        center += p;
    }
    center /= static_cast<double>(N);
    double diagonal = length(high - low);
    if (diagonal < degenerate_min) {
        center = Vec3{0.0, 0.0, 0.0};
        diagonal = 1.0;
    }
    return {center, diagonal};
}

/// VerdictVector::interior_angle(): the angle between a and b in degrees; a cosine just outside
/// [-1, 1] (by less than 1e-4) is clipped, one further out gives 0 degrees.
inline double interior_angle_degrees(const Vec3& a, const Vec3& b) {
    double cosine = 0.0;
    double radians = 0.0;
    const double len_a = length(a);
    if (len_a > 0) {
        const double len_b = length(b);
        if (len_b > 0) {
            cosine = dot(a, b) / (len_a * len_b);
        }
    }
    if (cosine > 1.0 && cosine < 1.0001) {
        radians = std::acos(1.0);
    } else if (cosine < -1.0 && cosine > -1.0001) {
        radians = std::acos(-1.0);
    } else if (cosine >= -1.0 && cosine <= 1.0) {
        radians = std::acos(cosine);
    }
    return (radians * 180.) / pi;
}

// ---- triangle metrics (Verdict's V_TriMetric.cpp), corners a, b, c ----

/// Unsigned area, 0.5 |(b-a) x (c-a)|.
inline double tri_area(const Vec3& a, const Vec3& b, const Vec3& c) {
    const double area = 0.5 * length(cross(b - a, c - a));
    return clamp_signed(area);
}

/// Smallest corner angle in degrees (the one opposite the shortest side); 0 if a side is zero.
inline double tri_minimum_angle(const Vec3& a, const Vec3& b, const Vec3& c) {
    const Vec3 side0 = b - a;
    const Vec3 side1 = c - b;
    const Vec3 side2 = c - a;
    const Vec3 side3 = -side1;
    const double len[3] = {squared_length(side0), squared_length(side1), squared_length(side2)};
    if (len[0] == 0.0 || len[1] == 0.0 || len[2] == 0.0) {
        return 0.0;
    }
    int shortest = 0;
    if (len[1] < len[0]) shortest = 1;
    if (len[2] < len[shortest]) shortest = 2;
    double angle = 0.0;
    if (shortest == 0) {
        angle = interior_angle_degrees(side2, side1);
    } else if (shortest == 1) {
        angle = interior_angle_degrees(side0, side2);
    } else {
        angle = interior_angle_degrees(side0, side3);
    }
    return clamp_signed(angle);
}

/// Largest corner angle in degrees (the one opposite the longest side); 0 if a side is zero.
inline double tri_maximum_angle(const Vec3& a, const Vec3& b, const Vec3& c) {
    const Vec3 side0 = b - a;
    const Vec3 side1 = c - b;
    const Vec3 side2 = c - a;
    const Vec3 side3 = -side1;
    const double len[3] = {squared_length(side0), squared_length(side1), squared_length(side2)};
    if (len[0] == 0.0 || len[1] == 0.0 || len[2] == 0.0) {
        return 0.0;
    }
    int longest = 0;
    if (len[1] > len[0]) longest = 1;
    if (len[2] > len[longest]) longest = 2;
    double angle = 0.0;
    if (longest == 0) {
        angle = interior_angle_degrees(side2, side1);
    } else if (longest == 1) {
        angle = interior_angle_degrees(side0, side2);
    } else {
        angle = interior_angle_degrees(side0, side3);
    }
    return clamp_signed(angle);
}

/// Condition number of the corner-a Jacobian against the equilateral triangle; 1e30 if the
/// area is exactly zero.
inline double tri_condition(const Vec3& a, const Vec3& b, const Vec3& c) {
    const Vec3 v1 = b - a;
    const Vec3 v2 = c - a;
    const double twice_area = length(cross(v1, v2));
    if (twice_area == 0.0) {
        return sentinel_max;
    }
    const double condition = (dot(v1, v1) + dot(v2, v2) - dot(v1, v2)) / (twice_area * sqrt3);
    return std::fmin(condition, sentinel_max);
}

/// Unsigned scaled Jacobian: 2/sqrt(3) * twice the area / the largest product of two side
/// lengths; 0 if that product is below degenerate_min.
inline double tri_scaled_jacobian(const Vec3& a, const Vec3& b, const Vec3& c) {
    const Vec3 edge0 = b - a;
    const Vec3 edge1 = c - a;
    const Vec3 edge2 = c - b;
    const Vec3 first = edge1 - edge0;
    const Vec3 second = edge2 - edge0;
    double jacobian = length(cross(first, second));
    const double l0 = length(edge0);
    const double l1 = length(edge1);
    const double l2 = length(edge2);
    const double max_product = std::fmax(l0 * l1, std::fmax(l1 * l2, l0 * l2));
    if (max_product < degenerate_min) {
        return 0.0;
    }
    jacobian *= 2.0 / sqrt3;
    jacobian /= max_product;
    return clamp_signed(jacobian);
}

}  // namespace hexsheet::quality_detail
