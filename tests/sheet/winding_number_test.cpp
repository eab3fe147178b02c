// Tests of the generalised winding number (libsheet/src/winding_number.cpp).
//
// References are independent of the code under test: the analytic inside / outside of spheres,
// tori and cubes, solid angles of spherical triangles by L'Huilier's formula (not the atan2 formula
// the library uses), and the known solid angle of an octant. The fast evaluation is compared with
// exact(), which the first tests check against those references.
#include "hexsheet/sheet/winding_number.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <random>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "surface_cases.h"

namespace hexsheet {
namespace {

using Triangles = std::vector<std::array<std::int32_t, 3>>;

/// Spheres and tori come from tests/surface_cases.h (cases::icosphere, cases::torus: outward).
using Surface = cases::TriangleArrays;

/// The unit cube [0, 1]^3, each face an n x n grid of quads split in two, outward oriented. Each
/// face has its own vertices (the edges are geometrically, not topologically, shared).
Surface cube(int n) {
    Surface s;
    struct Face {
        Vec3 origin, u, v;  // u x v is the outward normal
    };
    const Face faces[6] = {{{0, 0, 0}, {0, 0, 1}, {0, 1, 0}}, {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, {{0, 0, 0}, {1, 0, 0}, {0, 0, 1}},
                           {{0, 1, 0}, {0, 0, 1}, {1, 0, 0}}, {{0, 0, 0}, {0, 1, 0}, {1, 0, 0}}, {{0, 0, 1}, {1, 0, 0}, {0, 1, 0}}};
    for (const Face& f : faces) {
        const auto base = static_cast<std::int32_t>(s.points.size());
        for (int j = 0; j <= n; ++j)
            for (int i = 0; i <= n; ++i) s.points.push_back(f.origin + (double(i) / n) * f.u + (double(j) / n) * f.v);
        auto id = [&](int i, int j) { return base + static_cast<std::int32_t>(j * (n + 1) + i); };
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i) {
                s.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
                s.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
            }
    }
    return s;
}

Surface flipped(Surface s) {
    for (auto& t : s.triangles) std::swap(t[1], t[2]);
    return s;
}

Surface merged(const Surface& a, const Surface& b) {
    Surface s = a;
    const auto offset = static_cast<std::int32_t>(s.points.size());
    s.points.insert(s.points.end(), b.points.begin(), b.points.end());
    for (const auto& t : b.triangles) s.triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
    return s;
}

Surface scaled(Surface s, double factor) {
    for (Vec3& p : s.points) p *= factor;
    return s;
}

Surface translated(Surface s, Vec3 offset) {
    for (Vec3& p : s.points) p = offset + p;
    return s;
}

/// Six times the signed volume: positive for an outward-oriented closed surface.
double signed_volume6(const Surface& s) {
    double v = 0.0;
    for (const auto& t : s.triangles)
        v += triple_product(s.points[static_cast<std::size_t>(t[0])], s.points[static_cast<std::size_t>(t[1])],
                            s.points[static_cast<std::size_t>(t[2])]);
    return v;
}

/// Solid angle of triangle (a, b, c) at p as the area of the spherical triangle of the directions
/// to its corners, by L'Huilier's theorem; the sign is the orientation of the directions.
double lhuilier_solid_angle(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& p) {
    const Vec3 u = (a - p) / length(a - p), v = (b - p) / length(b - p), w = (c - p) / length(c - p);
    auto angle = [](const Vec3& x, const Vec3& y) { return std::atan2(length(cross(x, y)), dot(x, y)); };
    const double sa = angle(v, w), sb = angle(w, u), sc = angle(u, v), s = 0.5 * (sa + sb + sc);
    const double product = std::tan(s / 2) * std::tan((s - sa) / 2) * std::tan((s - sb) / 2) * std::tan((s - sc) / 2);
    const double excess = 4.0 * std::atan(std::sqrt(std::max(0.0, product)));
    return triple_product(u, v, w) >= 0 ? excess : -excess;
}

double lhuilier_winding_number(const Surface& s, const Vec3& p) {
    double sum = 0.0;
    for (const auto& t : s.triangles)
        sum += lhuilier_solid_angle(s.points[static_cast<std::size_t>(t[0])], s.points[static_cast<std::size_t>(t[1])],
                                    s.points[static_cast<std::size_t>(t[2])], p);
    return sum / (4.0 * std::numbers::pi);
}

std::vector<Vec3> random_points(std::size_t count, Vec3 low, Vec3 high, std::uint64_t seed = 7) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> x(low.x, high.x), y(low.y, high.y), z(low.z, high.z);
    std::vector<Vec3> out;
    out.reserve(count);
    for (std::size_t i = 0; i < count; ++i) out.push_back({x(rng), y(rng), z(rng)});
    return out;
}

/// Bound on |at() - exact()| at the default accuracy 2 on the surfaces below: the largest error
/// measured is 8.5e-3, deep inside the torus' tube, where every node around is just far enough.
constexpr double tolerance = 1e-2;

WindingNumber make(const Surface& s, WindingNumberOptions options = {}) { return WindingNumber(s.points, s.triangles, options); }

double max_error_against_exact(const WindingNumber& w, std::span<const Vec3> points) {
    double worst = 0.0;
    for (const Vec3& p : points) worst = std::max(worst, std::abs(w.at(p) - w.exact(p)));
    return worst;
}

// --- The solid angle of one triangle ---------------------------------------------------------------

TEST(WindingNumberSolidAngle, AnOctantIsAnEighthOfTheSphere) {
    const Vec3 x{1, 0, 0}, y{0, 1, 0}, z{0, 0, 1}, origin{};
    EXPECT_NEAR(triangle_solid_angle(x, y, z, origin), std::numbers::pi / 2, 1e-15);
    EXPECT_NEAR(triangle_solid_angle(x, z, y, origin), -std::numbers::pi / 2, 1e-15);
    // Seen from the other side of its plane the triangle turns the other way.
    EXPECT_LT(triangle_solid_angle(x, y, z, Vec3{1, 1, 1}), 0.0);
}

TEST(WindingNumberSolidAngle, ZeroInThePlaneOfTheTriangleAndForDegenerateOnes) {
    const Vec3 a{0, 0, 0}, b{1, 0, 0}, c{0, 1, 0};
    EXPECT_EQ(triangle_solid_angle(a, b, c, Vec3{0.25, 0.25, 0}), 0.0);                       // on it
    EXPECT_EQ(triangle_solid_angle(a, b, c, Vec3{3, 2, 0}), 0.0);                             // beside it
    EXPECT_EQ(triangle_solid_angle(a, b, c, Vec3{0, 0, 0}), 0.0);                             // at a corner
    EXPECT_EQ(triangle_solid_angle(a, b, b, Vec3{0.2, 0.3, 0.4}), 0.0);                       // repeated corner
    EXPECT_NEAR(triangle_solid_angle(a, b, Vec3{2, 0, 0}, Vec3{0.2, 0.3, 0.4}), 0.0, 1e-15);  // collinear
    // Just above the middle it approaches 2 pi (a half space), just below -2 pi.
    const Vec3 big_a{-1e3, -1e3, 0}, big_b{1e3, -1e3, 0}, big_c{0, 1e3, 0};
    EXPECT_NEAR(triangle_solid_angle(big_a, big_b, big_c, Vec3{0, 0, -1e-9}), 2 * std::numbers::pi, 1e-6);
    EXPECT_NEAR(triangle_solid_angle(big_a, big_b, big_c, Vec3{0, 0, 1e-9}), -2 * std::numbers::pi, 1e-6);
}

TEST(WindingNumberSolidAngle, MatchesLHuilierOnRandomTriangles) {
    const auto corners = random_points(3000, {-1, -1, -1}, {1, 1, 1}, 11);
    const auto queries = random_points(1000, {-2, -2, -2}, {2, 2, 2}, 12);
    for (std::size_t i = 0; i < queries.size(); ++i) {
        const Vec3 &a = corners[3 * i], &b = corners[3 * i + 1], &c = corners[3 * i + 2], &p = queries[i];
        EXPECT_NEAR(triangle_solid_angle(a, b, c, p), lhuilier_solid_angle(a, b, c, p), 1e-9) << "triangle " << i;
    }
}

// --- exact() against analytic values -----------------------------------------------------------------

TEST(WindingNumberExact, SphereIsOneInsideZeroOutsideAndMatchesLHuilier) {
    const Surface s = cases::icosphere(3, 1.0);
    ASSERT_GT(signed_volume6(s), 0.0);
    const WindingNumber w = make(s);
    EXPECT_EQ(w.triangle_count(), s.triangles.size());
    EXPECT_NEAR(w.exact({0, 0, 0}), 1.0, 1e-12);
    EXPECT_NEAR(w.exact({0.3, -0.5, 0.2}), 1.0, 1e-12);
    EXPECT_NEAR(w.exact({1.5, 0.1, 0}), 0.0, 1e-12);
    EXPECT_NEAR(w.exact({0, 0, 40}), 0.0, 1e-12);
    for (const Vec3& p : random_points(50, {-1.5, -1.5, -1.5}, {1.5, 1.5, 1.5}))
        EXPECT_NEAR(w.exact(p), lhuilier_winding_number(s, p), 1e-9);
}

TEST(WindingNumberExact, HalfOnTheFaceOfACube) {
    const Surface s = cube(4);
    ASSERT_GT(signed_volume6(s), 0.0);
    const WindingNumber w = make(s);
    EXPECT_NEAR(w.exact({0.3, 0.55, 1.0}), 0.5, 1e-12);
    EXPECT_NEAR(w.exact({0.0, 0.55, 0.3}), 0.5, 1e-12);
    EXPECT_NEAR(w.at({0.3, 0.55, 1.0}), 0.5, tolerance);
    EXPECT_NEAR(w.exact({0.5, 0.5, 0.5}), 1.0, 1e-12);
    EXPECT_NEAR(w.exact({0.5, 0.5, 1.5}), 0.0, 1e-12);
}

// --- Classification against the analytic shapes ------------------------------------------------------

TEST(WindingNumber, SphereInsideOutside) {
    const Surface s = cases::icosphere(4, 1.0);  // inscribed: every point within 0.999 of the centre is inside
    const WindingNumber w = make(s);
    int inside = 0, outside = 0;
    for (const Vec3& p : random_points(4000, {-1.5, -1.5, -1.5}, {1.5, 1.5, 1.5})) {
        const double r = length(p), value = w.at(p);
        if (r < 0.99) {
            EXPECT_NEAR(value, 1.0, tolerance) << "r = " << r;
            ++inside;
        }
        if (r > 1.0) {
            EXPECT_NEAR(value, 0.0, tolerance) << "r = " << r;
            ++outside;
        }
    }
    EXPECT_GT(inside, 500);
    EXPECT_GT(outside, 2000);
}

TEST(WindingNumber, TorusInsideOutside) {
    const double major = 1.0, minor = 0.4;
    const Surface s = cases::torus(major, minor, 96, 48);
    ASSERT_GT(signed_volume6(s), 0.0);
    const WindingNumber w = make(s);
    int inside = 0, outside = 0;
    for (const Vec3& p : random_points(4000, {-1.6, -1.6, -0.6}, {1.6, 1.6, 0.6})) {
        const double tube = std::hypot(std::hypot(p.x, p.y) - major, p.z);  // distance to the tube's core circle
        const double value = w.at(p);
        if (tube < minor - 0.01) {
            EXPECT_NEAR(value, 1.0, tolerance) << tube;
            ++inside;
        }
        if (tube > minor) {
            EXPECT_NEAR(value, 0.0, tolerance) << tube;
            ++outside;
        }
    }
    EXPECT_GT(inside, 500);
    EXPECT_GT(outside, 1000);
    EXPECT_NEAR(w.at({0, 0, 0}), 0.0, tolerance);  // the hole of the torus
}

TEST(WindingNumber, CubeInsideOutside) {
    const WindingNumber w = make(cube(16));
    for (const Vec3& p : random_points(3000, {-0.5, -0.5, -0.5}, {1.5, 1.5, 1.5})) {
        const bool in = p.x > 0 && p.x < 1 && p.y > 0 && p.y < 1 && p.z > 0 && p.z < 1;
        const double value = w.at(p);
        EXPECT_EQ(value > 0.5, in) << value;
        EXPECT_NEAR(value, in ? 1.0 : 0.0, tolerance);
    }
}

TEST(WindingNumber, InsideOutSphereIsMinusOne) {
    const Surface s = flipped(cases::icosphere(3, 1.0));
    ASSERT_LT(signed_volume6(s), 0.0);
    const WindingNumber w = make(s);
    EXPECT_NEAR(w.at({0.1, 0.2, 0.3}), -1.0, tolerance);
    EXPECT_NEAR(w.at({0, 0, 1.5}), 0.0, tolerance);
    EXPECT_NEAR(w.exact({0.1, 0.2, 0.3}), -1.0, 1e-12);
}

TEST(WindingNumber, OverlappingSpheresCountTwice) {
    const WindingNumber w =
        make(merged(translated(cases::icosphere(4, 1.0), {-0.5, 0, 0}), translated(cases::icosphere(4, 1.0), {0.5, 0, 0})));
    int both = 0;
    for (const Vec3& p : random_points(3000, {-2, -1.5, -1.5}, {2, 1.5, 1.5})) {
        const double left = length(p - Vec3{-0.5, 0, 0}), right = length(p - Vec3{0.5, 0, 0});
        if (std::abs(left - 1.0) < 0.01 || std::abs(right - 1.0) < 0.01) continue;  // near a surface
        const double expected = (left < 1.0 ? 1.0 : 0.0) + (right < 1.0 ? 1.0 : 0.0);
        both += expected == 2.0;
        EXPECT_NEAR(w.at(p), expected, 2 * tolerance) << expected;  // two surfaces, two errors
    }
    EXPECT_GT(both, 50);
}

TEST(WindingNumber, SoupWithoutSharedVerticesDuplicatesAndCancellingPairs) {
    const Surface sphere = cases::icosphere(4, 1.0);
    std::mt19937_64 rng(3);
    auto soup_of = [&](const Surface& s, int copies, std::size_t cancelling_pairs) {
        Surface soup;
        auto add = [&](const std::array<std::int32_t, 3>& t, bool reverse) {
            const auto base = static_cast<std::int32_t>(soup.points.size());
            for (std::int32_t v : t) soup.points.push_back(s.points[static_cast<std::size_t>(v)]);
            soup.triangles.push_back(reverse ? std::array{base, base + 2, base + 1} : std::array{base, base + 1, base + 2});
        };
        for (int copy = 0; copy < copies; ++copy)
            for (const auto& t : s.triangles) add(t, false);
        for (std::size_t i = 0; i < cancelling_pairs; ++i) {
            const auto& t = s.triangles[rng() % s.triangles.size()];
            add(t, false);
            add(t, true);
        }
        std::shuffle(soup.triangles.begin(), soup.triangles.end(), rng);
        return soup;
    };
    const WindingNumber once = make(soup_of(sphere, 1, 500)), twice = make(soup_of(sphere, 2, 0));
    for (const Vec3& p : random_points(2000, {-1.5, -1.5, -1.5}, {1.5, 1.5, 1.5})) {
        const double r = length(p);
        if (r > 0.99 && r < 1.0) continue;
        const double expected = r < 1.0 ? 1.0 : 0.0;
        EXPECT_NEAR(once.at(p), expected, tolerance);
        EXPECT_NEAR(twice.at(p), 2 * expected, 2 * tolerance);
    }
}

TEST(WindingNumber, HoleGivesTheSolidAngleOfWhatIsLeft) {
    Surface s = cases::icosphere(3, 1.0);
    Surface removed{s.points, {}};
    Triangles kept;
    for (const auto& t : s.triangles) {
        const Vec3 centroid = (s.points[static_cast<std::size_t>(t[0])] + s.points[static_cast<std::size_t>(t[1])] +
                               s.points[static_cast<std::size_t>(t[2])]) /
                              3.0;
        (centroid.z > 0.9 ? removed.triangles : kept).push_back(t);
    }
    ASSERT_GT(removed.triangles.size(), 5u);
    ASSERT_LT(removed.triangles.size(), 80u);
    s.triangles = kept;
    const WindingNumber w = make(s);
    // At the centre the missing triangles subtend their spherical area.
    const double expected = 1.0 - lhuilier_winding_number(removed, {0, 0, 0});
    EXPECT_LT(expected, 0.99);
    EXPECT_NEAR(w.exact({0, 0, 0}), expected, 1e-10);
    EXPECT_NEAR(w.at({0, 0, 0}), expected, tolerance);
    // Up the axis through the hole it falls steadily from about 1 to about 0.
    double previous = w.exact({0, 0, -0.9});
    EXPECT_GT(previous, 0.9);
    for (double z = -0.8; z <= 3.0; z += 0.1) {
        const double value = w.exact({0, 0, z});
        EXPECT_LT(value, previous) << z;
        EXPECT_GT(value, 0.0) << z;
        EXPECT_NEAR(w.at({0, 0, z}), value, tolerance) << z;
        previous = value;
    }
    EXPECT_LT(previous, 0.05);
    const double in_the_hole = w.exact({0, 0, 0.97});
    EXPECT_GT(in_the_hole, 0.2);
    EXPECT_LT(in_the_hole, 0.8);
}

// --- Fast against exact --------------------------------------------------------------------------

struct NamedSurface {
    std::string name;
    Surface surface;
    Vec3 low, high;
};

std::vector<NamedSurface> test_surfaces() {
    Surface holed = cases::icosphere(4, 1.0);
    std::erase_if(holed.triangles, [&](const auto& t) { return holed.points[static_cast<std::size_t>(t[0])].x > 0.8; });
    return {{"sphere", cases::icosphere(4, 1.0), {-1.5, -1.5, -1.5}, {1.5, 1.5, 1.5}},
            {"torus", cases::torus(1.0, 0.4, 96, 48), {-1.6, -1.6, -0.6}, {1.6, 1.6, 0.6}},
            {"cube", cube(24), {-0.3, -0.3, -0.3}, {1.3, 1.3, 1.3}},
            {"holed sphere", holed, {-1.5, -1.5, -1.5}, {1.5, 1.5, 1.5}}};
}

TEST(WindingNumber, FastMatchesExactAndImprovesWithAccuracy) {
    // Bounds on max |at - exact| over 2000 points in and around each surface, near it included
    // (measured: up to 0.30, 8.5e-3 and 1.3e-3, the torus being the worst).
    const std::pair<double, double> accuracy_and_bound[] = {{1.0, 0.5}, {2.0, tolerance}, {3.0, 2.5e-3}};
    for (const NamedSurface& s : test_surfaces()) {
        const auto points = random_points(2000, s.low, s.high);
        std::vector<double> exact;
        const WindingNumber reference = make(s.surface);
        for (const Vec3& p : points) exact.push_back(reference.exact(p));
        double previous = std::numeric_limits<double>::infinity();
        for (const auto& [accuracy, bound] : accuracy_and_bound) {
            WindingNumberOptions options;
            options.accuracy = accuracy;
            const WindingNumber w = make(s.surface, options);
            double error = 0.0;
            for (std::size_t i = 0; i < points.size(); ++i) error = std::max(error, std::abs(w.at(points[i]) - exact[i]));
            EXPECT_LT(error, bound) << s.name << " at accuracy " << accuracy;
            EXPECT_LT(error, previous) << s.name << " at accuracy " << accuracy;
            previous = error;
        }
    }
}

TEST(WindingNumber, HigherOrdersAreMoreAccurate) {
    const Surface s = cases::icosphere(4, 1.0);
    const auto points = random_points(2000, {-1.5, -1.5, -1.5}, {1.5, 1.5, 1.5});
    std::vector<double> exact;
    const WindingNumber reference = make(s);
    for (const Vec3& p : points) exact.push_back(reference.exact(p));
    double previous = std::numeric_limits<double>::infinity();
    for (int order = 0; order <= 2; ++order) {
        WindingNumberOptions options;
        options.order = order;
        const WindingNumber w = make(s, options);
        double error = 0.0;
        for (std::size_t i = 0; i < points.size(); ++i) error = std::max(error, std::abs(w.at(points[i]) - exact[i]));
        EXPECT_LT(error, previous) << "order " << order;
        previous = error;
    }
}

TEST(WindingNumber, InfiniteAccuracyIsExact) {
    const Surface s = cases::torus(1.0, 0.4, 32, 16);
    WindingNumberOptions options;
    options.accuracy = std::numeric_limits<double>::infinity();
    const WindingNumber w = make(s, options);
    EXPECT_LT(max_error_against_exact(w, random_points(500, {-1.6, -1.6, -0.6}, {1.6, 1.6, 0.6})), 1e-12);
}

TEST(WindingNumber, AnyLeafSize) {
    const Surface s = cases::icosphere(3, 1.0);
    const auto points = random_points(500, {-1.5, -1.5, -1.5}, {1.5, 1.5, 1.5});
    for (int leaf_size : {1, 2, 3, 64, 100000}) {
        WindingNumberOptions options;
        options.leaf_size = leaf_size;
        EXPECT_LT(max_error_against_exact(make(s, options), points), tolerance) << leaf_size;
    }
}

TEST(WindingNumber, ScaleInvariant) {
    const Surface s = cases::icosphere(4, 1.0);
    const WindingNumber unit = make(s);
    const auto points = random_points(1000, {-1.5, -1.5, -1.5}, {1.5, 1.5, 1.5});
    for (double factor : {1e3, 1e-3}) {
        const WindingNumber w = make(scaled(s, factor));
        for (const Vec3& p : points) {
            const double value = w.at(p * factor), reference = w.exact(p * factor);
            EXPECT_NEAR(reference, unit.exact(p), 1e-10) << factor;
            EXPECT_NEAR(value, reference, tolerance) << factor;
            const double r = length(p);
            if (r < 0.99 || r > 1.0) {
                EXPECT_EQ(value > 0.5, r < 1.0) << factor;
            }
        }
    }
    // Scaling by a power of two is exact, and the tree and the far-field decisions only depend on
    // ratios of lengths, so the answers are the same to the last bit. (Other factors round the
    // centroids differently, which can break ties between median splits the other way: a
    // different tree, different far-field errors within the tolerance.)
    for (double factor : {1024.0, 1.0 / 1024.0}) {
        const WindingNumber w = make(scaled(s, factor));
        for (const Vec3& p : points) EXPECT_EQ(w.at(p * factor), unit.at(p)) << factor;
    }
}

TEST(WindingNumber, FarAwayIsZero) {
    const WindingNumber w = make(cases::icosphere(3, 1.0));
    EXPECT_NEAR(w.at({1e6, -2e6, 3e6}), 0.0, 1e-12);
    EXPECT_NEAR(w.at({0, 0, 1e300}), 0.0, 1e-12);
}

// --- Batches ---------------------------------------------------------------------------------------

TEST(WindingNumber, ParallelBatchEqualsSerialCalls) {
    const WindingNumber w = make(cases::torus(1.0, 0.4, 64, 32));
    const auto points = random_points(20000, {-1.6, -1.6, -0.6}, {1.6, 1.6, 0.6});
    std::vector<double> serial;
    for (const Vec3& p : points) serial.push_back(w.at(p));
    for (int threads : {0, 1, 2, 7}) {
        const std::vector<double> batch = w.at(points, threads);
        ASSERT_EQ(batch.size(), points.size());
        for (std::size_t i = 0; i < points.size(); ++i) ASSERT_EQ(batch[i], serial[i]) << "point " << i << ", " << threads << " threads";
    }
    std::vector<double> out(points.size());
    w.at(points, out);
    EXPECT_EQ(out, serial);
    EXPECT_TRUE(w.at(std::span<const Vec3>{}).empty());
    std::vector<double> too_short(points.size() - 1);
    EXPECT_THROW(w.at(points, too_short), std::invalid_argument);
}

// --- Input errors and degenerate input ---------------------------------------------------------------

TEST(WindingNumber, RefusesBadIndicesCoordinatesAndOptions) {
    const std::vector<Vec3> points{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    EXPECT_THROW(WindingNumber(points, Triangles{{0, 1, 4}}), std::invalid_argument);
    EXPECT_THROW(WindingNumber(points, Triangles{{0, 1, 2}, {-1, 1, 2}}), std::invalid_argument);
    try {
        WindingNumber(points, Triangles{{0, 1, 2}, {0, 2, 3}, {3, 9, 1}});
        ADD_FAILURE() << "no throw";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("triangle 2"), std::string::npos) << e.what();
    }
    std::vector<Vec3> with_nan = points;
    with_nan[3].y = std::numeric_limits<double>::quiet_NaN();
    EXPECT_THROW(WindingNumber(with_nan, Triangles{{0, 1, 3}}), std::invalid_argument);
    EXPECT_NO_THROW(WindingNumber(with_nan, Triangles{{0, 1, 2}}));  // the NaN point is not used
    for (double accuracy : {0.5, 0.0, -2.0, std::numeric_limits<double>::quiet_NaN()})
        EXPECT_THROW(WindingNumber(points, Triangles{{0, 1, 2}}, WindingNumberOptions{accuracy, 8, 2}), std::invalid_argument) << accuracy;
    EXPECT_THROW(WindingNumber(points, Triangles{{0, 1, 2}}, WindingNumberOptions{2.0, 0, 2}), std::invalid_argument);
    EXPECT_THROW(WindingNumber(points, Triangles{{0, 1, 2}}, WindingNumberOptions{2.0, 8, 3}), std::invalid_argument);
    EXPECT_THROW(WindingNumber(points, Triangles{{0, 1, 2}}, WindingNumberOptions{2.0, 8, -1}), std::invalid_argument);
}

TEST(WindingNumber, EmptyAndDegenerateInputIsZero) {
    const std::vector<Vec3> points{{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {0, 1, 0}};
    const WindingNumber empty(points, Triangles{});
    EXPECT_EQ(empty.node_count(), 0u);
    EXPECT_EQ(empty.at({0.5, 0.5, 0.5}), 0.0);
    EXPECT_EQ(empty.exact({0.5, 0.5, 0.5}), 0.0);
    const WindingNumber degenerate(points, Triangles{{0, 1, 2}, {0, 0, 3}, {3, 1, 3}, {2, 2, 2}});
    EXPECT_EQ(degenerate.triangle_count(), 0u);
    EXPECT_EQ(degenerate.at({1.0, 0.0, 0.0}), 0.0);
    EXPECT_EQ(degenerate.at({0.5, 0.5, 0.5}), 0.0);
    EXPECT_EQ(empty.at(points, 2), std::vector<double>(points.size(), 0.0));
}

TEST(WindingNumber, DegenerateTrianglesDoNotChangeASphere) {
    Surface s = cases::icosphere(3, 1.0);
    const WindingNumber clean = make(s);
    const auto n = static_cast<std::int32_t>(s.points.size());
    s.points.push_back({0.2, 0.0, 0.0});  // collinear with the centre-ish points below
    s.points.push_back({0.4, 0.0, 0.0});
    s.points.push_back({0.6, 0.0, 0.0});
    for (int i = 0; i < 50; ++i) s.triangles.push_back({n, n + 1, n + 2});
    s.triangles.push_back({0, 0, 1});
    s.triangles.push_back({5, 7, 5});
    const WindingNumber dirty = make(s);
    EXPECT_EQ(dirty.triangle_count(), clean.triangle_count());
    for (const Vec3& p : random_points(300, {-1.5, -1.5, -1.5}, {1.5, 1.5, 1.5})) EXPECT_EQ(dirty.at(p), clean.at(p));
    EXPECT_EQ(dirty.at({0.4, 0.0, 0.0}), clean.at({0.4, 0.0, 0.0}));  // on the degenerate ones
}

TEST(WindingNumber, MovedToObjectAnswers) {
    WindingNumber w = make(cases::icosphere(2, 1.0));
    WindingNumber moved = std::move(w);
    EXPECT_NEAR(moved.at({0, 0, 0}), 1.0, tolerance);
    w = make(cube(2));
    EXPECT_NEAR(w.at({0.5, 0.5, 0.5}), 1.0, tolerance);
}

}  // namespace
}  // namespace hexsheet
