// The optimiser's benchmark cases (opt_cases.h): sizes, boundaries, validity, reproducibility.
#include "opt/opt_cases.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <map>
#include <stdexcept>
#include <utility>

#include "hexsheet/hex/check.h"
#include "hexsheet/hex/grid.h"

namespace hexsheet {
namespace {

bool same_positions(const HexMesh& a, const HexMesh& b) {
    if (a.vertex_slots() != b.vertex_slots()) return false;
    for (Vertex v : a.vertices())
        if (!(a.position(v) == b.position(v))) return false;
    return true;
}

void expect_topologically_valid(const HexMesh& mesh, const char* what) {
    CheckReport report = check(mesh, CheckOptions{false});
    EXPECT_TRUE(report.ok()) << what << ": " << report.issue_count
                             << " issues, first: " << (report.issues.empty() ? "" : report.issues.front().message);
}

TEST(OptCases, PillowedBallHasTheIssuesHexCounts) {
    EXPECT_EQ(cases::pillowed_ball(16, 0.0).cell_count(), 2048u);
    EXPECT_EQ(cases::pillowed_ball(30, 0.0).cell_count(), 12152u);
}

TEST(OptCases, PillowedBallOuterVerticesLieOnTheSphere) {
    for (double amplitude : {0.0, 0.3}) {
        HexMesh mesh = cases::pillowed_ball(16, amplitude);
        std::size_t on_boundary = 0;
        for (Vertex v : mesh.vertices()) {
            if (!mesh.is_boundary(v)) {
                // Unperturbed, the shrunken staircase stays inside; jittered, a few of its nodes
                // poke through the sphere (part of the tangle to undo).
                if (amplitude == 0.0) {
                    EXPECT_LT(length(mesh.position(v)), cases::pillowed_ball_radius) << v;
                }
                continue;
            }
            ++on_boundary;
            EXPECT_NEAR(length(mesh.position(v)), cases::pillowed_ball_radius, 1e-12) << v;
        }
        EXPECT_GT(on_boundary, 0u);
    }
}

TEST(OptCases, PillowedBallIsValid) {
    HexMesh unperturbed = cases::pillowed_ball(16, 0.0);
    CheckReport report = check(unperturbed);  // geometry too: nothing inverted or degenerate
    EXPECT_TRUE(report.ok()) << report.issue_count << " issues";
    expect_topologically_valid(cases::pillowed_ball(16, 0.3), "pillowed ball, a = 0.3");
    // Every hex of the pillow layer has its outer face on the sphere: one boundary quad per
    // layer hex, and the boundary is a closed manifold (check above).
    std::size_t boundary_faces = 0;
    for (Face f : unperturbed.faces()) boundary_faces += unperturbed.is_boundary(f) ? 1 : 0;
    EXPECT_EQ(boundary_faces, 840u);  // 1,208 kept hexes + 840 layer hexes = 2,048
}

TEST(OptCases, UnperturbedCasesHaveNoInvertedHexes) {
    EXPECT_EQ(cases::inverted_hex_count(cases::perturbed_grid(10, 0.0)), 0u);
    EXPECT_EQ(cases::inverted_hex_count(cases::ball_mapped_grid(12, 0.0)), 0u);
    EXPECT_EQ(cases::inverted_hex_count(cases::pillowed_ball(16, 0.0)), 0u);
    EXPECT_EQ(cases::inverted_hex_count(cases::pillowed_ball(30, 0.0)), 0u);
}

TEST(OptCases, PerturbedCasesHaveInvertedHexes) {
    EXPECT_GT(cases::inverted_hex_count(cases::perturbed_grid(12, 0.35)), 0u);
    EXPECT_GT(cases::inverted_hex_count(cases::ball_mapped_grid(12, 0.3)), 0u);
    EXPECT_GT(cases::inverted_hex_count(cases::pillowed_ball(16, 0.3)), 0u);
}

TEST(OptCases, PerturbationIsReproducibleAndDependsOnTheSeed) {
    EXPECT_TRUE(same_positions(cases::perturbed_grid(6, 0.3, 7), cases::perturbed_grid(6, 0.3, 7)));
    EXPECT_FALSE(same_positions(cases::perturbed_grid(6, 0.3, 7), cases::perturbed_grid(6, 0.3, 8)));
    EXPECT_TRUE(same_positions(cases::ball_mapped_grid(6, 0.3, 7), cases::ball_mapped_grid(6, 0.3, 7)));
    EXPECT_FALSE(same_positions(cases::ball_mapped_grid(6, 0.3, 7), cases::ball_mapped_grid(6, 0.3, 8)));
    EXPECT_TRUE(same_positions(cases::pillowed_ball(10, 0.3, 7), cases::pillowed_ball(10, 0.3, 7)));
    EXPECT_FALSE(same_positions(cases::pillowed_ball(10, 0.3, 7), cases::pillowed_ball(10, 0.3, 8)));
    // Amplitude 0 ignores the seed.
    EXPECT_TRUE(same_positions(cases::pillowed_ball(10, 0.0, 7), cases::pillowed_ball(10, 0.0, 8)));
}

TEST(OptCases, PerturbedGridKeepsItsBoundaryAndBoundsTheJitter) {
    const int n = 8;
    const double amplitude = 0.35, h = 1.0 / n;
    HexMesh reference = make_grid(n, n, n);
    HexMesh mesh = cases::perturbed_grid(n, amplitude, 3);
    ASSERT_EQ(mesh.vertex_slots(), reference.vertex_slots());
    ASSERT_EQ(mesh.cell_count(), static_cast<std::size_t>(n * n * n));
    std::size_t moved = 0;
    for (Vertex v : mesh.vertices()) {
        const Vec3 &p = mesh.position(v), &q = reference.position(v);
        if (reference.is_boundary(v)) {
            EXPECT_EQ(p, q) << v;
            continue;
        }
        for (int i = 0; i < 3; ++i) EXPECT_LE(std::fabs(p[i] - q[i]), amplitude * h) << v;
        moved += p == q ? 0 : 1;
    }
    EXPECT_EQ(moved, static_cast<std::size_t>((n - 1) * (n - 1) * (n - 1)));
    expect_topologically_valid(mesh, "perturbed grid");
}

TEST(OptCases, BallMappedGridHasItsBoundaryOnTheUnitSphere) {
    HexMesh mesh = cases::ball_mapped_grid(10, 0.2, 5);
    EXPECT_EQ(mesh.cell_count(), 1000u);
    for (Vertex v : mesh.vertices()) {
        double r = length(mesh.position(v));
        if (mesh.is_boundary(v)) {
            EXPECT_NEAR(r, 1.0, 1e-12) << v;
        }
    }
    expect_topologically_valid(mesh, "ball-mapped grid");
    // Unperturbed, the interior lies strictly inside (jitter may push a vertex near the sphere out).
    HexMesh smooth = cases::ball_mapped_grid(10, 0.0, 5);
    for (Vertex v : smooth.vertices())
        if (!smooth.is_boundary(v)) {
            EXPECT_LT(length(smooth.position(v)), 1.0) << v;
        }
    EXPECT_EQ(cases::inverted_hex_count(smooth), 0u);
}

TEST(OptCases, IcosphereIsClosedAndOutward) {
    for (int s : {0, 1, 3}) {
        const double radius = 0.9;
        cases::TriangleArrays sphere = cases::icosphere(s, radius);
        const std::size_t faces = 20u << (2 * s);
        ASSERT_EQ(sphere.triangles.size(), faces);
        EXPECT_EQ(sphere.points.size(), faces / 2 + 2);
        for (const Vec3& p : sphere.points) EXPECT_NEAR(length(p), radius, 1e-12);
        // Closed and consistently oriented: each directed edge once, always with its reverse.
        std::map<std::pair<std::int32_t, std::int32_t>, int> directed;
        for (const auto& t : sphere.triangles) {
            for (int i = 0; i < 3; ++i) {
                ASSERT_GE(t[i], 0);
                ASSERT_LT(static_cast<std::size_t>(t[i]), sphere.points.size());
                ++directed[{t[i], t[(i + 1) % 3]}];
            }
            const Vec3 &a = sphere.points[static_cast<std::size_t>(t[0])], &b = sphere.points[static_cast<std::size_t>(t[1])],
                       &c = sphere.points[static_cast<std::size_t>(t[2])];
            EXPECT_GT(dot(cross(b - a, c - a), a + b + c), 0.0) << "subdivisions " << s;
        }
        EXPECT_EQ(directed.size(), 3 * faces);
        for (const auto& [edge, count] : directed) {
            EXPECT_EQ(count, 1);
            EXPECT_EQ(directed.count({edge.second, edge.first}), 1u) << edge.first << "-" << edge.second;
        }
    }
}

TEST(OptCases, RejectsBadArguments) {
    EXPECT_THROW(cases::perturbed_grid(0, 0.1), std::invalid_argument);
    EXPECT_THROW(cases::perturbed_grid(4, -0.1), std::invalid_argument);
    EXPECT_THROW(cases::ball_mapped_grid(4, std::nan("")), std::invalid_argument);
    EXPECT_THROW(cases::pillowed_ball(2, 0.0), std::invalid_argument);
    EXPECT_THROW(cases::icosphere(-1, 1.0), std::invalid_argument);
    EXPECT_THROW(cases::icosphere(2, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace hexsheet
