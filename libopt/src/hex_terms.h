// The 9 Jacobian terms of a hex (8 corners + centre) and the per-term objectives, in two forms:
// templated on the scalar (for Ceres' AutoDiff residuals) and with hand-written gradients (for
// the L-BFGS gradient problem, where AutoDiff over 24 coordinates per hex would dominate).
// tests/opt/hex_terms_test.cpp checks the two against each other.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>

#include "hexsheet/hex/hex_tables.h"
#include "hexsheet/hex/vec3.h"

namespace hexsheet::opt_detail {

/// Per-term objective. All are >= 0; shape objectives are 1 at the target shape.
enum class TermKind : std::uint8_t {
    mean_ratio,  ///< |B|^2 / (3 chi^(2/3))
    condition,   ///< |B| |adj B| / (3 chi)
    knupp,       ///< (|d - beta| - (d - beta))^3, zero once d >= beta
    inverse_scaled_jacobian,  ///< |b0| |b1| |b2| / chi: 1 / (the corner's scaled Jacobian)
    /// chi(d / s^3, eps)^(-2/3) with s^2 = |B|^2 / 3: the mean-ratio term with the determinant
    /// regularised in the term's own size, not the length scale's. It is the same for B and any
    /// positive multiple of it, so a corner crushed to a point costs what it costs at full size and its
    /// gradient grows as it shrinks; with the length scale's eps, |B|^2 / chi^(2/3) falls to 0
    /// with |B| and a crushed inverted corner is a minimum. Its det is d / s^3, in [-1, 1]. No
    /// floor on s: the gradient grows as 1 / |B| without bound (the surface pipeline uses it only
    /// on the few hexes other runs leave inverted).
    own_size_mean_ratio,
};

/// Centre term: the principal axes X_j = sum_v centre_coefficients[j][v] p_v / 4 (Verdict's).
inline constexpr std::array<std::array<std::int8_t, 8>, 3> centre_coefficients{{
    {-1, 1, 1, -1, -1, 1, 1, -1},
    {-1, -1, 1, 1, -1, -1, 1, 1},
    {-1, -1, -1, -1, 1, 1, 1, 1},
}};
inline constexpr int terms_per_hex = 9;

/// Column j of the Jacobian of term t (0..7 corners, 8 the centre) of hex points p.
template <typename T, typename Points>
inline void term_columns(const Points& p, int t, T (&a)[3][3]) {
    if (t < 8) {
        const auto& nb = hex_tables::corner_neighbors[static_cast<std::size_t>(t)];
        for (int j = 0; j < 3; ++j)
            for (int r = 0; r < 3; ++r) a[j][r] = p[nb[static_cast<std::size_t>(j)]][r] - p[t][r];
        return;
    }
    for (int j = 0; j < 3; ++j)
        for (int r = 0; r < 3; ++r) {
            T s = T(0.0);
            for (int v = 0; v < 8; ++v) s += T(double(centre_coefficients[static_cast<std::size_t>(j)][static_cast<std::size_t>(v)])) * p[v][r];
            a[j][r] = s * T(0.25);
        }
}

/// The same for plain points, written out (the L-BFGS evaluation's hot loop).
inline void term_columns(const std::array<Vec3, 8>& p, int t, double (&a)[3][3]) {
    auto set = [&](int j, const Vec3& v) {
        a[j][0] = v.x;
        a[j][1] = v.y;
        a[j][2] = v.z;
    };
    if (t < 8) {
        const auto& nb = hex_tables::corner_neighbors[static_cast<std::size_t>(t)];
        const Vec3& o = p[static_cast<std::size_t>(t)];
        for (int j = 0; j < 3; ++j) set(j, p[static_cast<std::size_t>(nb[static_cast<std::size_t>(j)])] - o);
        return;
    }
    set(0, ((p[1] - p[0]) + (p[2] - p[3]) + (p[5] - p[4]) + (p[6] - p[7])) * 0.25);
    set(1, ((p[3] - p[0]) + (p[2] - p[1]) + (p[7] - p[4]) + (p[6] - p[5])) * 0.25);
    set(2, ((p[4] - p[0]) + (p[5] - p[1]) + (p[6] - p[2]) + (p[7] - p[3])) * 0.25);
}

/// chi(d, eps) = (d + sqrt(d^2 + eps^2)) / 2, written as eps^2 / (2 (sqrt(d^2 + eps^2) - d)) for
/// negative d, where the first form cancels to 0 (and the terms would be infinite).
template <typename T>
inline T regularized_det(const T& d, double eps) {
    using std::sqrt;
    const T root = sqrt(d * d + T(eps * eps));
    if (d >= T(0.0)) return (d + root) * T(0.5);
    return T(eps * eps) / (T(2.0) * (root - d));
}

/// The value of one term for the (already target-mapped, scale-normalised) columns b.
/// `eps` regularises the determinant; `beta` is Knupp's threshold.
template <typename T>
inline T term_value(TermKind kind, const T (&b)[3][3], double eps, double beta) {
    using std::cbrt;
    using std::sqrt;
    // cofactor columns: c0 = b1 x b2, c1 = b2 x b0, c2 = b0 x b1
    T c[3][3];
    for (int j = 0; j < 3; ++j) {
        const T(&u)[3] = b[(j + 1) % 3];
        const T(&w)[3] = b[(j + 2) % 3];
        c[j][0] = u[1] * w[2] - u[2] * w[1];
        c[j][1] = u[2] * w[0] - u[0] * w[2];
        c[j][2] = u[0] * w[1] - u[1] * w[0];
    }
    const T d = b[0][0] * c[0][0] + b[0][1] * c[0][1] + b[0][2] * c[0][2];
    if (kind == TermKind::knupp) {
        const T delta = d - T(beta);
        if (delta >= T(0.0)) return T(0.0);
        return T(-8.0) * delta * delta * delta;
    }
    T norm2 = T(0.0);
    for (int j = 0; j < 3; ++j)
        for (int r = 0; r < 3; ++r) norm2 += b[j][r] * b[j][r];
    if (kind == TermKind::own_size_mean_ratio) {
        const T q = norm2 / T(3.0);
        const T s3 = q * sqrt(q);
        const T chi = regularized_det(s3 > T(0.0) ? d / s3 : T(0.0), eps);
        const T chi13 = cbrt(chi);
        return T(1.0) / (chi13 * chi13);
    }
    const T chi = regularized_det(d, eps);
    if (kind == TermKind::mean_ratio) {
        const T chi13 = cbrt(chi);
        return norm2 / (T(3.0) * chi13 * chi13);
    }
    if (kind == TermKind::inverse_scaled_jacobian) {
        T lengths = T(1.0);
        for (int j = 0; j < 3; ++j) lengths *= sqrt(b[j][0] * b[j][0] + b[j][1] * b[j][1] + b[j][2] * b[j][2]);
        return lengths / chi;
    }
    T adj2 = T(0.0);
    for (int j = 0; j < 3; ++j)
        for (int r = 0; r < 3; ++r) adj2 += c[j][r] * c[j][r];
    return sqrt(norm2 * adj2) / (T(3.0) * chi);
}

/// Value, determinant and gradient (d value / d b, column-wise) of one term, in doubles.
struct TermGradient {
    double value = 0.0;
    double det = 0.0;
    double grad[3][3] = {};
};

inline TermGradient term_gradient(TermKind kind, const double (&b)[3][3], double eps, double beta) {
    TermGradient out;
    double c[3][3];
    for (int j = 0; j < 3; ++j) {
        const double(&u)[3] = b[(j + 1) % 3];
        const double(&w)[3] = b[(j + 2) % 3];
        c[j][0] = u[1] * w[2] - u[2] * w[1];
        c[j][1] = u[2] * w[0] - u[0] * w[2];
        c[j][2] = u[0] * w[1] - u[1] * w[0];
    }
    const double d = b[0][0] * c[0][0] + b[0][1] * c[0][1] + b[0][2] * c[0][2];
    out.det = d;
    if (kind == TermKind::knupp) {
        const double delta = d - beta;
        if (delta >= 0.0) return out;
        out.value = -8.0 * delta * delta * delta;
        const double df_dd = -24.0 * delta * delta;
        for (int j = 0; j < 3; ++j)
            for (int r = 0; r < 3; ++r) out.grad[j][r] = df_dd * c[j][r];
        return out;
    }
    double norm2 = 0.0;
    for (int j = 0; j < 3; ++j)
        for (int r = 0; r < 3; ++r) norm2 += b[j][r] * b[j][r];
    if (kind == TermKind::own_size_mean_ratio) {
        // f = chi(h)^(-2/3), h = d / s3, s3 = q^(3/2), q = |B|^2 / 3; dh/db = c / s3 - h b / q.
        const double q = norm2 / 3.0;
        const double s3 = q * std::sqrt(q);
        const double h = s3 > 0.0 ? d / s3 : 0.0;
        const double root = std::sqrt(h * h + eps * eps);
        const double chi = h >= 0.0 ? (h + root) * 0.5 : eps * eps / (2.0 * (root - h));
        const double chi13 = std::cbrt(chi);
        out.value = 1.0 / (chi13 * chi13);
        out.det = h;
        if (!(s3 > 0.0)) return out;
        const double df_dh = -(2.0 / 3.0) * out.value / chi * (root > 0.0 ? chi / root : 0.5);
        for (int j = 0; j < 3; ++j)
            for (int r = 0; r < 3; ++r) out.grad[j][r] = df_dh * (c[j][r] / s3 - h * b[j][r] / q);
        return out;
    }
    const double root = std::sqrt(d * d + eps * eps);
    const double chi = d >= 0.0 ? (d + root) * 0.5 : eps * eps / (2.0 * (root - d));
    const double dchi_dd = root > 0.0 ? chi / root : 0.5;
    if (kind == TermKind::mean_ratio) {
        const double chi13 = std::cbrt(chi);
        const double f = norm2 / (3.0 * chi13 * chi13);
        out.value = f;
        const double gn = 2.0 / (3.0 * chi13 * chi13);         // d f / d b (norm part): gn * b
        const double gd = -(2.0 / 3.0) * f / chi * dchi_dd;     // d f / d det
        for (int j = 0; j < 3; ++j)
            for (int r = 0; r < 3; ++r) out.grad[j][r] = gn * b[j][r] + gd * c[j][r];
        return out;
    }
    if (kind == TermKind::inverse_scaled_jacobian) {
        double len[3];
        for (int j = 0; j < 3; ++j) len[j] = std::sqrt(b[j][0] * b[j][0] + b[j][1] * b[j][1] + b[j][2] * b[j][2]);
        const double prod = len[0] * len[1] * len[2];
        const double f = prod / chi;
        out.value = f;
        if (!(len[0] > 0.0 && len[1] > 0.0 && len[2] > 0.0)) return out;
        const double gd = -f / chi * dchi_dd;
        for (int j = 0; j < 3; ++j)
            for (int r = 0; r < 3; ++r) out.grad[j][r] = prod / (len[j] * len[j]) * b[j][r] / chi + gd * c[j][r];
        return out;
    }
    // condition: f = |B| |adj B| / (3 chi), |adj B|^2 = |c0|^2 + |c1|^2 + |c2|^2
    double adj2 = 0.0;
    for (int j = 0; j < 3; ++j)
        for (int r = 0; r < 3; ++r) adj2 += c[j][r] * c[j][r];
    const double norm = std::sqrt(norm2);
    const double adj = std::sqrt(adj2);
    const double f = norm * adj / (3.0 * chi);
    out.value = f;
    if (norm == 0.0 || adj == 0.0) return out;
    // d |adj|^2 / d b_j = 2 (|b_k|^2 + |b_l|^2) b_j - 2 (b_j.b_k) b_k - 2 (b_j.b_l) b_l
    double dots[3][3];
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) dots[i][j] = b[i][0] * b[j][0] + b[i][1] * b[j][1] + b[i][2] * b[j][2];
    const double inv3chi = 1.0 / (3.0 * chi);
    const double gd = -f / chi * dchi_dd;
    for (int j = 0; j < 3; ++j) {
        const int k = (j + 1) % 3;
        const int l = (j + 2) % 3;
        for (int r = 0; r < 3; ++r) {
            const double dadj2 = 2.0 * ((dots[k][k] + dots[l][l]) * b[j][r] - dots[j][k] * b[k][r] - dots[j][l] * b[l][r]);
            const double dnorm = b[j][r] / norm;
            const double dadj = dadj2 / (2.0 * adj);
            out.grad[j][r] = (dnorm * adj + norm * dadj) * inv3chi + gd * c[j][r];
        }
    }
    return out;
}

/// Unit-cube coordinates of the 8 vertices (VTK order).
inline constexpr std::array<std::array<std::int8_t, 3>, 8> unit_cube{{
    {0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1},
}};

/// The inverse target of term t for a hex whose target (in the hex's own xi, eta, zeta frame) has
/// inverse w_inverse: corner t's columns follow its neighbours' order, so its ideal Jacobian is
/// W P_t with P_t the signed permutation of the unit cube's edges there, and its inverse target is
/// P_t^T W^-1. The centre's axes are the hex frame itself (P = I).
inline void term_target_inverse(int t, const double* w_inverse, double (&out)[9]) {
    if (t >= 8) {
        for (int i = 0; i < 9; ++i) out[i] = w_inverse[i];
        return;
    }
    const auto& nb = hex_tables::corner_neighbors[static_cast<std::size_t>(t)];
    const auto& o = unit_cube[static_cast<std::size_t>(t)];
    // P_t[k][j] = k-th coordinate of (cube(nb[j]) - cube(t))
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
            double s = 0.0;
            for (int k = 0; k < 3; ++k) {
                const double p = unit_cube[static_cast<std::size_t>(nb[static_cast<std::size_t>(i)])][static_cast<std::size_t>(k)] - o[static_cast<std::size_t>(k)];
                s += p * w_inverse[k * 3 + j];
            }
            out[i * 3 + j] = s;
        }
}

/// b = a * w_inverse (w_inverse row-major 3x3; column j of b = sum_i a_i w_inverse[i][j]).
template <typename T>
inline void apply_target(const T (&a)[3][3], const double* w_inverse, T (&b)[3][3]) {
    for (int j = 0; j < 3; ++j)
        for (int r = 0; r < 3; ++r)
            b[j][r] = a[0][r] * T(w_inverse[0 * 3 + j]) + a[1][r] * T(w_inverse[1 * 3 + j]) + a[2][r] * T(w_inverse[2 * 3 + j]);
}

/// The chain rule through apply_target: d/da_i = sum_j d/db_j w_inverse[i][j].
inline void pull_back_target(const double (&gb)[3][3], const double* w_inverse, double (&ga)[3][3]) {
    for (int i = 0; i < 3; ++i)
        for (int r = 0; r < 3; ++r)
            ga[i][r] = gb[0][r] * w_inverse[i * 3 + 0] + gb[1][r] * w_inverse[i * 3 + 1] + gb[2][r] * w_inverse[i * 3 + 2];
}

/// Adds the gradient with respect to the hex's 8 points, given d value / d column.
inline void scatter_term_gradient(int t, const double (&ga)[3][3], double scale, std::array<Vec3, 8>& grad) {
    if (t < 8) {
        const auto& nb = hex_tables::corner_neighbors[static_cast<std::size_t>(t)];
        for (int j = 0; j < 3; ++j) {
            const Vec3 g{ga[j][0] * scale, ga[j][1] * scale, ga[j][2] * scale};
            grad[static_cast<std::size_t>(nb[static_cast<std::size_t>(j)])] += g;
            grad[static_cast<std::size_t>(t)] -= g;
        }
        return;
    }
    for (int j = 0; j < 3; ++j) {
        const Vec3 g{ga[j][0] * scale * 0.25, ga[j][1] * scale * 0.25, ga[j][2] * scale * 0.25};
        for (int v = 0; v < 8; ++v) {
            const double k = centre_coefficients[static_cast<std::size_t>(j)][static_cast<std::size_t>(v)];
            grad[static_cast<std::size_t>(v)] += k * g;
        }
    }
}

}  // namespace hexsheet::opt_detail
