// The per-term objectives of the optimiser (libopt/src/hex_terms.h): the hand-written gradients
// against Ceres' AutoDiff of the templated values, values worked out by hand, scale invariance,
// the regularised determinant, and the 9 Jacobian columns of a hex.
#include "hex_terms.h"

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <string>

#include "hexsheet/hex/vec3.h"

namespace hexsheet {
namespace {

using opt_detail::TermKind;
using Jet = ceres::Jet<double, 9>;
using Matrix = std::array<std::array<double, 3>, 3>;  // [column][row], as the terms take it

constexpr std::array<TermKind, 5> all_kinds{TermKind::mean_ratio, TermKind::condition, TermKind::inverse_scaled_jacobian, TermKind::knupp,
                                            TermKind::own_size_mean_ratio};

std::string kind_name(TermKind kind) {
    switch (kind) {
        case TermKind::mean_ratio:
            return "mean_ratio";
        case TermKind::condition:
            return "condition";
        case TermKind::inverse_scaled_jacobian:
            return "inverse_scaled_jacobian";
        case TermKind::knupp:
            return "knupp";
        case TermKind::own_size_mean_ratio:
            return "own_size_mean_ratio";
    }
    return "?";
}

void to_array(const Matrix& m, double (&b)[3][3]) {
    for (int j = 0; j < 3; ++j)
        for (int r = 0; r < 3; ++r) b[j][r] = m[static_cast<std::size_t>(j)][static_cast<std::size_t>(r)];
}

// The determinant of the columns, written out (not through the code under test).
double det3(const double (&b)[3][3]) {
    return b[0][0] * (b[1][1] * b[2][2] - b[1][2] * b[2][1]) - b[1][0] * (b[0][1] * b[2][2] - b[0][2] * b[2][1]) +
           b[2][0] * (b[0][1] * b[1][2] - b[0][2] * b[1][1]);
}

// Random 3x3 matrices: well shaped (a rotated, scaled, mildly sheared identity with det > 0)
// or inverted (the same with one column negated, det < 0).
Matrix random_matrix(std::mt19937& rng, bool inverted) {
    std::uniform_real_distribution<double> shear(-0.35, 0.35);
    std::uniform_real_distribution<double> scale(0.3, 3.0);
    std::uniform_real_distribution<double> angle(-3.0, 3.0);
    for (;;) {
        Matrix m{};
        for (int j = 0; j < 3; ++j)
            for (int r = 0; r < 3; ++r) m[static_cast<std::size_t>(j)][static_cast<std::size_t>(r)] = (j == r ? 1.0 : 0.0) + shear(rng);
        // Rotate about z and x so the columns are not near the axes.
        const double a = angle(rng), c = angle(rng), s = scale(rng);
        for (auto& col : m) {
            const double x = col[0] * std::cos(a) - col[1] * std::sin(a), y = col[0] * std::sin(a) + col[1] * std::cos(a);
            const double y2 = y * std::cos(c) - col[2] * std::sin(c), z2 = y * std::sin(c) + col[2] * std::cos(c);
            col = {s * x, s * y2, s * z2};
        }
        if (inverted)
            for (double& v : m[static_cast<std::size_t>(rng() % 3)]) v = -v;
        double b[3][3];
        to_array(m, b);
        const double d = det3(b) / (s * s * s);
        if (inverted ? d < -0.2 : d > 0.2) return m;
    }
}

struct AutoDiffResult {
    double value = 0.0;
    double grad[3][3] = {};
};

AutoDiffResult autodiff_term(TermKind kind, const double (&b)[3][3], double eps, double beta) {
    Jet jb[3][3];
    for (int j = 0; j < 3; ++j)
        for (int r = 0; r < 3; ++r) jb[j][r] = Jet(b[j][r], 3 * j + r);
    const Jet f = opt_detail::term_value<Jet>(kind, jb, eps, beta);
    AutoDiffResult out;
    out.value = f.a;
    for (int j = 0; j < 3; ++j)
        for (int r = 0; r < 3; ++r) out.grad[j][r] = f.v[3 * j + r];
    return out;
}

void expect_gradient_matches_autodiff(TermKind kind, const double (&b)[3][3], double eps, double beta, const std::string& where) {
    SCOPED_TRACE(kind_name(kind) + " " + where + " eps " + std::to_string(eps));
    const opt_detail::TermGradient hand = opt_detail::term_gradient(kind, b, eps, beta);
    const AutoDiffResult automatic = autodiff_term(kind, b, eps, beta);
    const double value = opt_detail::term_value<double>(kind, b, eps, beta);
    ASSERT_TRUE(std::isfinite(hand.value));
    EXPECT_NEAR(hand.value, value, 1e-12 * std::max(1.0, std::fabs(value)));
    EXPECT_NEAR(hand.value, automatic.value, 1e-12 * std::max(1.0, std::fabs(value)));
    double det = det3(b);
    if (kind == TermKind::own_size_mean_ratio) {
        // Relative to the cube of the columns' root-mean-square length.
        double norm2 = 0.0;
        for (const auto& col : b)
            for (double v : col) norm2 += v * v;
        det /= std::pow(norm2 / 3.0, 1.5);
    }
    EXPECT_NEAR(hand.det, det, 1e-12 * std::max(1.0, std::fabs(det)));
    double largest = 1.0;
    for (const auto& col : automatic.grad)
        for (double g : col) largest = std::max(largest, std::fabs(g));
    for (int j = 0; j < 3; ++j)
        for (int r = 0; r < 3; ++r) EXPECT_NEAR(hand.grad[j][r], automatic.grad[j][r], 1e-8 * largest) << "d/db[" << j << "][" << r << "]";
}

TEST(HexTermsGradient, MatchesAutoDiffOnWellShapedMatrices) {
    std::mt19937 rng(7);
    for (int i = 0; i < 40; ++i) {
        double b[3][3];
        to_array(random_matrix(rng, false), b);
        for (TermKind kind : all_kinds)
            for (double eps : {1e-9, 1e-3, 0.3}) expect_gradient_matches_autodiff(kind, b, eps, 0.05, "well shaped #" + std::to_string(i));
    }
}

TEST(HexTermsGradient, MatchesAutoDiffOnInvertedMatrices) {
    std::mt19937 rng(11);
    for (int i = 0; i < 40; ++i) {
        double b[3][3];
        to_array(random_matrix(rng, true), b);
        ASSERT_LT(det3(b), 0.0);
        // eps no smaller than 1e-2 of the determinant: below that chi underflows to 0 for an
        // inverted corner and the terms are infinite, which is what the schedule avoids.
        for (TermKind kind : all_kinds)
            for (double eps : {0.05, 0.5, 2.0}) expect_gradient_matches_autodiff(kind, b, eps, 0.05, "inverted #" + std::to_string(i));
    }
}

TEST(HexTermsGradient, KnuppIsZeroWithZeroGradientAboveTheThreshold) {
    double b[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    const auto g = opt_detail::term_gradient(TermKind::knupp, b, 0.0, 0.05);
    EXPECT_EQ(g.value, 0.0);
    for (const auto& col : g.grad)
        for (double v : col) EXPECT_EQ(v, 0.0);
    // d = -1, beta = 0.05: (|d - beta| - (d - beta))^3 = (2 * 1.05)^3.
    double inverted[3][3] = {{-1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    EXPECT_NEAR(opt_detail::term_gradient(TermKind::knupp, inverted, 0.0, 0.05).value, 2.1 * 2.1 * 2.1, 1e-12);
    EXPECT_NEAR(opt_detail::term_value<double>(TermKind::knupp, inverted, 0.0, 0.05), 2.1 * 2.1 * 2.1, 1e-12);
}

double both_values(TermKind kind, const double (&b)[3][3], double eps) {
    const double v = opt_detail::term_value<double>(kind, b, eps, 0.0);
    EXPECT_NEAR(opt_detail::term_gradient(kind, b, eps, 0.0).value, v, 1e-14 * std::max(1.0, std::fabs(v))) << kind_name(kind);
    return v;
}

TEST(HexTermsValue, IdentityIsOneForEveryShapeTerm) {
    const double identity[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    EXPECT_NEAR(both_values(TermKind::mean_ratio, identity, 1e-12), 1.0, 1e-12);
    EXPECT_NEAR(both_values(TermKind::condition, identity, 1e-12), 1.0, 1e-12);
    EXPECT_NEAR(both_values(TermKind::inverse_scaled_jacobian, identity, 1e-12), 1.0, 1e-12);
    EXPECT_NEAR(both_values(TermKind::own_size_mean_ratio, identity, 1e-12), 1.0, 1e-12);
}

TEST(HexTermsValue, DiagonalTwoOneOne) {
    const double b[3][3] = {{2, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    // |A|_F^2 = 6, det = 2: 6 / (3 * 2^(2/3)).
    EXPECT_NEAR(both_values(TermKind::mean_ratio, b, 1e-12), 6.0 / (3.0 * std::pow(2.0, 2.0 / 3.0)), 1e-12);
    // Its determinant relative to (6 / 3)^(3/2), to the power -2/3: the same value.
    EXPECT_NEAR(both_values(TermKind::own_size_mean_ratio, b, 1e-12), 6.0 / (3.0 * std::pow(2.0, 2.0 / 3.0)), 1e-12);
    // |A|_F |A^-1|_F / 3, A^-1 = diag(1/2, 1, 1): sqrt(6) sqrt(2.25) / 3.
    EXPECT_NEAR(both_values(TermKind::condition, b, 1e-12), std::sqrt(6.0) * std::sqrt(2.25) / 3.0, 1e-12);
    // Orthogonal columns: the scaled Jacobian is 1 whatever the lengths.
    EXPECT_NEAR(both_values(TermKind::inverse_scaled_jacobian, b, 1e-12), 1.0, 1e-12);
}

TEST(HexTermsValue, ShearedColumnsGiveTheInverseScaledJacobian) {
    // Columns e_x, (1, 1, 0), e_z: det 1, lengths 1, sqrt 2, 1: scaled Jacobian 1 / sqrt 2.
    const double b[3][3] = {{1, 0, 0}, {1, 1, 0}, {0, 0, 1}};
    EXPECT_NEAR(both_values(TermKind::inverse_scaled_jacobian, b, 1e-12), std::sqrt(2.0), 1e-12);
    // |A|_F^2 = 4, det 1: 4 / 3.
    EXPECT_NEAR(both_values(TermKind::mean_ratio, b, 1e-12), 4.0 / 3.0, 1e-12);
    // A^-1 columns: (1, 0, 0), (-1, 1, 0), (0, 0, 1): |A^-1|_F^2 = 4: 2 * 2 / 3.
    EXPECT_NEAR(both_values(TermKind::condition, b, 1e-12), 4.0 / 3.0, 1e-12);
}

TEST(HexTermsValue, ScalingTheMatrixChangesNoShapeTerm) {
    std::mt19937 rng(3);
    for (int i = 0; i < 20; ++i) {
        double b[3][3], scaled[3][3];
        to_array(random_matrix(rng, false), b);
        for (int j = 0; j < 3; ++j)
            for (int r = 0; r < 3; ++r) scaled[j][r] = 7.0 * b[j][r];
        for (TermKind kind : {TermKind::mean_ratio, TermKind::condition, TermKind::inverse_scaled_jacobian, TermKind::own_size_mean_ratio}) {
            const double v = both_values(kind, b, 1e-12);
            EXPECT_NEAR(both_values(kind, scaled, 1e-12), v, 1e-12 * v) << kind_name(kind) << " #" << i;
            EXPECT_GE(v, 1.0 - 1e-12) << kind_name(kind) << ": every shape term is at least its ideal value 1";
        }
    }
}

TEST(HexTermsValue, OnlyTheOwnSizeMeanRatioKeepsAnInvertedCornerFromCollapsing) {
    // Regularised in the length scale's eps, the mean-ratio term of an inverted corner falls as
    // the corner shrinks (|B|^2 / chi^(2/3), chi held up by eps): collapsing is downhill. In its
    // own size it costs the same at any scale, and its gradient grows as the corner shrinks.
    std::mt19937 rng(5);
    for (int i = 0; i < 20; ++i) {
        double b[3][3], small[3][3];
        to_array(random_matrix(rng, true), b);
        for (int j = 0; j < 3; ++j)
            for (int r = 0; r < 3; ++r) small[j][r] = 1e-3 * b[j][r];
        const double eps = 0.3;
        EXPECT_LT(both_values(TermKind::mean_ratio, small, eps), 1e-3 * both_values(TermKind::mean_ratio, b, eps)) << "#" << i;
        const double own = both_values(TermKind::own_size_mean_ratio, b, eps);
        EXPECT_NEAR(both_values(TermKind::own_size_mean_ratio, small, eps), own, 1e-9 * own) << "#" << i;
        double g = 0.0, g_small = 0.0;
        const auto full = opt_detail::term_gradient(TermKind::own_size_mean_ratio, b, eps, 0.0);
        const auto shrunk = opt_detail::term_gradient(TermKind::own_size_mean_ratio, small, eps, 0.0);
        for (int j = 0; j < 3; ++j)
            for (int r = 0; r < 3; ++r) {
                g += full.grad[j][r] * full.grad[j][r];
                g_small += shrunk.grad[j][r] * shrunk.grad[j][r];
            }
        EXPECT_NEAR(std::sqrt(g_small), 1e3 * std::sqrt(g), 1e-6 * std::sqrt(g_small)) << "#" << i;
    }
}

TEST(HexTermsRegularizedDet, PositiveForNegativeDeterminantsAndTendsToThePositivePart) {
    for (double d : {-10.0, -1.0, -1e-3, 0.0})
        for (double eps : {1e-3, 0.1, 1.0}) EXPECT_GT(opt_detail::regularized_det(d, eps), 0.0) << "d " << d << " eps " << eps;
    // (d + sqrt(d^2 + eps^2)) / 2 with a 3-4-5 triangle.
    EXPECT_DOUBLE_EQ(opt_detail::regularized_det(-3.0, 4.0), 1.0);
    EXPECT_DOUBLE_EQ(opt_detail::regularized_det(3.0, 4.0), 4.0);
    EXPECT_DOUBLE_EQ(opt_detail::regularized_det(0.0, 0.5), 0.25);
    // eps -> 0: chi -> d for d > 0, and -> 0 (from above) for d < 0.
    double previous = opt_detail::regularized_det(-2.0, 1.0);
    for (double eps : {1e-1, 1e-2, 1e-3, 1e-4}) {
        const double chi = opt_detail::regularized_det(-2.0, eps);
        EXPECT_GT(chi, 0.0);
        EXPECT_LT(chi, previous);
        EXPECT_NEAR(chi, eps * eps / 8.0, 1e-3 * eps * eps);  // eps^2 / (4 |d|) to first order
        previous = chi;
        EXPECT_NEAR(opt_detail::regularized_det(0.7, eps), 0.7, eps * eps);
    }
    EXPECT_DOUBLE_EQ(opt_detail::regularized_det(0.7, 0.0), 0.7);
    // The Jet version agrees and has the derivative d chi / d d = chi / sqrt(d^2 + eps^2).
    const Jet chi = opt_detail::regularized_det(Jet(-3.0, 0), 4.0);
    EXPECT_DOUBLE_EQ(chi.a, 1.0);
    EXPECT_DOUBLE_EQ(chi.v[0], 1.0 / 5.0);
}

using Points = std::array<Vec3, 8>;

Points box_points(double x, double y, double z) {
    // VTK order: bottom face 0..3 counter-clockwise seen from above, top face 4..7 above it.
    return {Vec3{0, 0, 0}, Vec3{x, 0, 0}, Vec3{x, y, 0}, Vec3{0, y, 0}, Vec3{0, 0, z}, Vec3{x, 0, z}, Vec3{x, y, z}, Vec3{0, y, z}};
}

TEST(HexTermsColumns, UnitCubeGivesRightHandedAxisColumnsAtEveryCorner) {
    const Points cube = box_points(1, 1, 1);
    for (int t = 0; t < opt_detail::terms_per_hex; ++t) {
        SCOPED_TRACE("term " + std::to_string(t));
        double a[3][3];
        opt_detail::term_columns(cube, t, a);
        // Each column is a signed unit axis, the three axes distinct.
        std::array<int, 3> axis_used{};
        for (int j = 0; j < 3; ++j) {
            int nonzero = 0;
            for (int r = 0; r < 3; ++r) {
                if (a[j][r] == 0.0) continue;
                ++nonzero;
                EXPECT_EQ(std::fabs(a[j][r]), 1.0);
                ++axis_used[static_cast<std::size_t>(r)];
            }
            EXPECT_EQ(nonzero, 1) << "column " << j;
        }
        EXPECT_EQ(axis_used, (std::array<int, 3>{1, 1, 1}));
        EXPECT_DOUBLE_EQ(det3(a), 1.0);
        // An ideal corner: every shape term at its ideal value 1.
        EXPECT_NEAR(opt_detail::term_value<double>(TermKind::mean_ratio, a, 1e-12, 0.0), 1.0, 1e-12);
        EXPECT_NEAR(opt_detail::term_value<double>(TermKind::condition, a, 1e-12, 0.0), 1.0, 1e-12);
    }
    // The centre's principal axes (with the 0.25 scaling) are exactly the unit axes.
    double centre[3][3];
    opt_detail::term_columns(cube, 8, centre);
    for (int j = 0; j < 3; ++j)
        for (int r = 0; r < 3; ++r) EXPECT_DOUBLE_EQ(centre[j][r], j == r ? 1.0 : 0.0) << j << " " << r;
}

TEST(HexTermsColumns, BoxColumnsAreItsEdgesAndCentreAxesItsSides) {
    const Points box = box_points(2, 3, 5);
    for (int t = 0; t < 8; ++t) {
        double a[3][3];
        opt_detail::term_columns(box, t, a);
        EXPECT_DOUBLE_EQ(det3(a), 30.0) << "corner " << t;
        // The corner's columns are the differences to its three edge neighbours.
        for (int j = 0; j < 3; ++j) {
            const double l = std::sqrt(a[j][0] * a[j][0] + a[j][1] * a[j][1] + a[j][2] * a[j][2]);
            EXPECT_TRUE(l == 2.0 || l == 3.0 || l == 5.0) << "corner " << t << " column " << j << " length " << l;
        }
    }
    double centre[3][3];
    opt_detail::term_columns(box, 8, centre);
    const double sides[3] = {2, 3, 5};
    for (int j = 0; j < 3; ++j)
        for (int r = 0; r < 3; ++r) EXPECT_DOUBLE_EQ(centre[j][r], j == r ? sides[j] : 0.0) << j << " " << r;
    // Corner 0 of a VTK hex: neighbours 1, 3, 4 (x, y, z).
    double corner0[3][3];
    opt_detail::term_columns(box, 0, corner0);
    EXPECT_DOUBLE_EQ(corner0[0][0], 2.0);
    EXPECT_DOUBLE_EQ(corner0[1][1], 3.0);
    EXPECT_DOUBLE_EQ(corner0[2][2], 5.0);
}

TEST(HexTermsColumns, PlainAndTemplatedColumnsAgree) {
    // term_columns on std::array<Vec3, 8> with doubles may take a written-out overload; it must
    // give what the generic template (used with Jets by the trust-region residuals) gives.
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> jitter(-0.3, 0.3);
    for (int i = 0; i < 20; ++i) {
        Points p = box_points(1.5, 1, 0.7);
        for (Vec3& q : p) q += Vec3{jitter(rng), jitter(rng), jitter(rng)};
        for (int t = 0; t < opt_detail::terms_per_hex; ++t) {
            double plain[3][3], generic[3][3];
            opt_detail::term_columns(p, t, plain);
            opt_detail::term_columns<double, Points>(p, t, generic);
            for (int j = 0; j < 3; ++j)
                for (int r = 0; r < 3; ++r) EXPECT_NEAR(plain[j][r], generic[j][r], 1e-14) << "term " << t << " column " << j;
            if (t == 8) {
                // X_j = (sum of the 4 edges along axis j) / 4, written out independently.
                const Vec3 x = ((p[1] - p[0]) + (p[2] - p[3]) + (p[5] - p[4]) + (p[6] - p[7])) / 4.0;
                const Vec3 z = ((p[4] - p[0]) + (p[5] - p[1]) + (p[6] - p[2]) + (p[7] - p[3])) / 4.0;
                for (int r = 0; r < 3; ++r) {
                    EXPECT_NEAR(plain[0][r], x[r], 1e-14);
                    EXPECT_NEAR(plain[2][r], z[r], 1e-14);
                }
            } else {
                const auto& nb = hex_tables::corner_neighbors[static_cast<std::size_t>(t)];
                for (int j = 0; j < 3; ++j) {
                    const Vec3 e = p[static_cast<std::size_t>(nb[static_cast<std::size_t>(j)])] - p[static_cast<std::size_t>(t)];
                    for (int r = 0; r < 3; ++r) EXPECT_EQ(plain[j][r], e[r]);
                }
            }
        }
    }
}

TEST(HexTermsColumns, MirroredHexHasNegativeDeterminants) {
    Points mirrored = box_points(1, 1, 1);
    for (Vec3& p : mirrored) p.x = -p.x;
    for (int t = 0; t < opt_detail::terms_per_hex; ++t) {
        double a[3][3];
        opt_detail::term_columns(mirrored, t, a);
        EXPECT_DOUBLE_EQ(det3(a), -1.0) << "term " << t;
    }
}

}  // namespace
}  // namespace hexsheet
