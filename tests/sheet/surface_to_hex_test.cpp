// The surface -> hex pipeline on generated surfaces, judged from outside: check(), Verdict's
// scaled Jacobian recomputed here, volumes against the analytic solids, node distances against the
// analytic surfaces, the topology of the boundary.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <set>
#include <string>

#include "hexsheet/hex/check.h"
#include "hexsheet/hex/quality_hex.h"
#include "hexsheet/sheet/surface_to_hex.h"
#include "opt/opt_cases.h"
#include "sheet/sheet_test_support.h"

namespace hexsheet {
namespace {

using cases::TriangleArrays;

TriangleSurface surface_of(TriangleArrays t) {
    auto s = TriangleSurface::from_triangles(std::move(t.points), std::move(t.triangles));
    EXPECT_TRUE(static_cast<bool>(s));
    return std::move(*s);
}

double exact_hex_volume(const HexMesh& mesh, Cell c) {
    // Independent of the library: 2x2x2 Gauss points of the trilinear map's determinant.
    const auto p = mesh.cell_points(c);
    const double g = 0.5 / std::sqrt(3.0);
    double v = 0;
    for (double a : {0.5 - g, 0.5 + g})
        for (double b : {0.5 - g, 0.5 + g})
            for (double w : {0.5 - g, 0.5 + g}) {
                const double s[3] = {a, b, w};
                Vec3 d[3];
                // VTK order: 0 (0,0,0) 1 (1,0,0) 2 (1,1,0) 3 (0,1,0) 4..7 the same at z = 1.
                const int corner[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
                for (int k = 0; k < 8; ++k)
                    for (int axis = 0; axis < 3; ++axis) {
                        double weight = 1.0;
                        for (int other = 0; other < 3; ++other) {
                            if (other == axis) continue;
                            weight *= corner[k][other] ? s[other] : 1 - s[other];
                        }
                        d[axis] += p[k] * (corner[k][axis] ? weight : -weight);
                    }
                v += triple_product(d[0], d[1], d[2]) / 8.0;
            }
    return v;
}

struct Judged {
    std::size_t hexes = 0, inverted = 0;
    double min_sj = 2, volume = 0;
};

Judged judge(const HexMesh& mesh) {
    Judged j;
    for (Cell c : mesh.cells()) {
        ++j.hexes;
        const double sj = hex_scaled_jacobian(mesh.cell_points(c));
        if (!(sj > 0) || sj > 1 + 1e-9) ++j.inverted;
        j.min_sj = std::min(j.min_sj, sj);
        j.volume += exact_hex_volume(mesh, c);
    }
    return j;
}

// Euler characteristic of the mesh's boundary quad surface: 2 - 2 genus for one closed surface.
long boundary_euler_characteristic(const HexMesh& mesh) {
    std::set<std::int32_t> vertices, edges;
    long faces = 0;
    for (Face f : mesh.faces()) {
        if (!mesh.is_boundary(f)) continue;
        ++faces;
        for (Vertex v : mesh.face_vertices(f)) vertices.insert(v.idx());
        for (Edge e : mesh.face_edges(f)) edges.insert(e.idx());
    }
    return static_cast<long>(vertices.size()) - static_cast<long>(edges.size()) + faces;
}

TEST(SurfaceToHex, SphereIsMeshedValidWithTheVolumeAndTheNodesOnTheSurface) {
    const TriangleSurface sphere = surface_of(cases::icosphere(5, 1.0));
    SurfaceToHexOptions options;
    options.target_hexes = 4000;
    options.correct_volume = false;  // so every boundary node stays on the surface,
    options.quality_floor = 0.0;     // and none is let off it for quality
    options.loosen_reach = 0.0;      // or to reach the surface
    auto result = surface_to_hex(sphere, options);
    ASSERT_TRUE(static_cast<bool>(result)) << result.error().message;
    const HexMesh& mesh = result->mesh;
    test::expect_valid(mesh, "sphere");
    const Judged j = judge(mesh);
    EXPECT_GT(j.hexes, 2500u);
    EXPECT_LT(j.hexes, 6000u);
    EXPECT_EQ(j.inverted, 0u);
    EXPECT_GE(j.min_sj, 0.3);
    // The icosphere's own volume is below the ball's by its chord error; both within 1 %.
    EXPECT_NEAR(j.volume, 4.0 / 3.0 * std::numbers::pi, 0.01 * 4.0 / 3.0 * std::numbers::pi);
    EXPECT_NEAR(result->report.fidelity.mesh_volume, j.volume, 1e-9 * j.volume);
    // Every boundary node on the unit sphere, up to the triangulation's chord error (5 subdivisions:
    // the deepest point of a flat triangle lies about 1 - cos(edge / sqrt 3) ~ 3e-4 inside).
    for (Vertex v : mesh.vertices())
        if (mesh.is_boundary(v)) {
            EXPECT_NEAR(length(mesh.position(v)), 1.0, 1e-3) << "vertex " << v.idx();
        }
    EXPECT_EQ(boundary_euler_characteristic(mesh), 2);
    // The report agrees with what we measured.
    EXPECT_EQ(result->report.hexes, j.hexes);
    EXPECT_EQ(result->report.quality.inverted, 0u);
    EXPECT_NEAR(result->report.quality.min_scaled_jacobian, j.min_sj, 1e-12);
    EXPECT_LT(result->report.fidelity.hausdorff_relative(), 0.015);
    auto material = mesh.find_property<Cell, int>("material");
    ASSERT_TRUE(material.has_value());
    for (Cell c : mesh.cells()) EXPECT_EQ((*material)[c], 1);
    ASSERT_TRUE((mesh.find_property<Cell, double>("scaled_jacobian").has_value()));
    const std::vector<std::string> stages = {"diagnose", "grid", "classify", "repair", "sheets", "place", "optimize", "lift", "measure"};
    // Without the volume correction the faces are chords of the sphere: the mesh is smaller.
    EXPECT_LT(result->report.fidelity.volume_change, 0.0);
    ASSERT_EQ(result->report.stages.size(), stages.size());
    for (std::size_t i = 0; i < stages.size(); ++i) EXPECT_EQ(result->report.stages[i].name, stages[i]);
}

// The lift moves only nodes off the surface: the same run without it has the same boundary to
// the last bit (so the same volume and Hausdorff distance) and a minimum no higher. Not once the
// optimiser's time limit is spent.
TEST(SurfaceToHex, TheLiftRaisesTheMinimumAndLeavesTheBoundary) {
    const TriangleSurface sphere = surface_of(cases::icosphere(5, 1.0));
    SurfaceToHexOptions options;
    options.target_hexes = 4000;
    options.threads = 1;
    options.optimizer.lift_threshold = 0.9;  // above the sphere's minimum (0.70), so there is work
    auto lifted = surface_to_hex(sphere, options);
    ASSERT_TRUE(static_cast<bool>(lifted)) << lifted.error().message;
    options.optimizer.lift_rounds = 0;
    auto plain = surface_to_hex(sphere, options);
    ASSERT_TRUE(static_cast<bool>(plain)) << plain.error().message;
    const HexMesh& a = lifted->mesh;
    const HexMesh& b = plain->mesh;
    ASSERT_EQ(a.vertex_count(), b.vertex_count());
    ASSERT_EQ(a.cell_count(), b.cell_count());
    std::size_t moved = 0;
    for (Vertex v : a.vertices()) {
        if (a.is_boundary(v)) {
            EXPECT_EQ(a.position(v), b.position(v)) << "boundary vertex " << v.idx();
        } else {
            moved += !(a.position(v) == b.position(v));
        }
    }
    EXPECT_GT(moved, 0u);
    EXPECT_GT(lifted->report.quality.min_scaled_jacobian, plain->report.quality.min_scaled_jacobian);
    EXPECT_EQ(lifted->report.fidelity.hausdorff, plain->report.fidelity.hausdorff);
    // The mesh's volume sums its hexes', so inner nodes move it by round-off only.
    EXPECT_NEAR(lifted->report.fidelity.volume_change, plain->report.fidelity.volume_change, 1e-12);
    const auto has_stage = [](const SurfaceToHexReport& r, const std::string& name) {
        return std::any_of(r.stages.begin(), r.stages.end(), [&](const StageReport& s) { return s.name == name; });
    };
    EXPECT_TRUE(has_stage(lifted->report, "lift"));
    EXPECT_FALSE(has_stage(plain->report, "lift"));

    options.optimizer.lift_rounds = 10;
    options.optimizer.time_limit_seconds = 1e-9;
    auto spent = surface_to_hex(sphere, options);
    ASSERT_TRUE(static_cast<bool>(spent)) << spent.error().message;
    EXPECT_FALSE(has_stage(spent->report, "lift"));
    const auto& notes = spent->report.notes;
    EXPECT_TRUE(std::any_of(notes.begin(), notes.end(), [](const std::string& n) { return n.find("not lifted") != std::string::npos; }));
}

TEST(SurfaceToHex, QualityFloorLetsTheNodesOfThePoorHexesOffTheSurface) {
    // A floor above the minimum the run reaches without one: the nodes of the hexes below it leave
    // the surface (still tied to it) and the minimum does not drop; without a floor none leaves.
    // The minima compared are the optimiser's (before the volume correction, which may lower a hex).
    const TriangleSurface sphere = surface_of(cases::icosphere(4, 1.0));
    SurfaceToHexOptions options;
    options.target_hexes = 2000;
    options.quality_floor = 0.0;
    options.loosen_reach = 0.0;
    options.correct_volume = false;
    options.threads = 1;
    auto plain = surface_to_hex(sphere, options);
    ASSERT_TRUE(static_cast<bool>(plain)) << plain.error().message;
    EXPECT_EQ(plain->report.loosened_nodes, 0u);
    ASSERT_TRUE(plain->report.optimizer.has_value());
    const double plain_min = plain->report.optimizer->after.min_scaled_jacobian;
    EXPECT_NEAR(judge(plain->mesh).min_sj, plain_min, 1e-12);
    options.quality_floor = std::min(plain_min + 0.1, 0.95);
    auto floored = surface_to_hex(sphere, options);
    ASSERT_TRUE(static_cast<bool>(floored)) << floored.error().message;
    test::expect_valid(floored->mesh, "sphere with a quality floor");
    const Judged j = judge(floored->mesh);
    EXPECT_EQ(j.inverted, 0u);
    EXPECT_GT(floored->report.loosened_nodes, 0u);
    EXPECT_GT(j.min_sj, plain_min);
    EXPECT_LT(floored->report.fidelity.hausdorff_relative(), 0.015);
    EXPECT_LT(std::abs(floored->report.fidelity.volume_change), 0.005);
    const auto& notes = floored->report.notes;
    EXPECT_TRUE(std::any_of(notes.begin(), notes.end(), [](const std::string& n) { return n.find("still tied to it") != std::string::npos; }));
}

TEST(SurfaceToHex, NodesShortOfASpikeAreLetOffTheSurface) {
    // A sphere with one vertex pulled out to a spike 0.6 long and about a cell wide: the hexes end
    // more than a cell short of its tip. With the loosening, nodes there leave the surface (the
    // quality floor off, so it is only this) and the mesh ends closer to the tip.
    cases::TriangleArrays spiky = cases::icosphere(3, 1.0);
    spiky.points[0] = spiky.points[0] * 1.6;
    const TriangleSurface surface = surface_of(spiky);
    SurfaceToHexOptions options;
    options.target_hexes = 2000;
    options.quality_floor = 0.0;
    options.correct_volume = false;
    options.threads = 1;
    options.retry_missed = 0.0;  // no refined retry, which brings the mesh to the tip another way
    options.loosen_reach = 0.0;
    auto plain = surface_to_hex(surface, options);
    ASSERT_TRUE(static_cast<bool>(plain)) << plain.error().message;
    EXPECT_EQ(plain->report.loosened_nodes, 0u);
    const double h = plain->report.size;
    ASSERT_GT(plain->report.fidelity.surface_to_mesh, 1.0 * h);  // the case holds: the mesh falls short
    options.loosen_reach = 1.0;
    auto loosened = surface_to_hex(surface, options);
    ASSERT_TRUE(static_cast<bool>(loosened)) << loosened.error().message;
    test::expect_valid(loosened->mesh, "spiky sphere");
    EXPECT_EQ(judge(loosened->mesh).inverted, 0u);
    EXPECT_GT(loosened->report.loosened_nodes, 0u);
    EXPECT_LT(loosened->report.fidelity.surface_to_mesh, plain->report.fidelity.surface_to_mesh);
}

TEST(SurfaceToHex, VolumeCorrectionKeepsTheVolumeWithinTheChordGap) {
    const TriangleArrays arrays = cases::icosphere(5, 1.0);
    // The icosphere's own enclosed volume, summed here from its triangles.
    double enclosed = 0;
    for (const auto& t : arrays.triangles) enclosed += triple_product(arrays.points[t[0]], arrays.points[t[1]], arrays.points[t[2]]) / 6.0;
    SurfaceToHexOptions options;
    options.target_hexes = 4000;
    options.quality_floor = 0.0;  // no node let off the surface but by the volume correction
    options.loosen_reach = 0.0;
    auto result = surface_to_hex(surface_of(arrays), options);
    ASSERT_TRUE(static_cast<bool>(result)) << result.error().message;
    const Judged j = judge(result->mesh);
    EXPECT_EQ(j.inverted, 0u);
    EXPECT_GE(j.min_sj, 0.3);
    EXPECT_NEAR(j.volume, enclosed, 1e-3 * enclosed);
    EXPECT_GT(result->report.volume_correction_scale, 0.0);
    // Nodes moved off the sphere by a share of the chord gap only: a quad of diagonal
    // d = h sqrt 2 sags d^2 / 8 below the unit sphere.
    const double h = result->report.size, band = 2.0 * (2.0 * h * h / 8.0) + 1e-3;
    for (Vertex v : result->mesh.vertices())
        if (result->mesh.is_boundary(v)) {
            EXPECT_NEAR(length(result->mesh.position(v)), 1.0, band) << "vertex " << v.idx();
        }
    EXPECT_EQ(result->report.stages.back().name, "measure");
    EXPECT_EQ(result->report.stages[result->report.stages.size() - 2].name, "lift");
    EXPECT_EQ(result->report.stages[result->report.stages.size() - 3].name, "volume");
}

// A prism 2 long whose cross-section is a triangle of base 1 and apex angle 40 degrees: one ridge
// of 40 degrees and two edges of 70, each a single long triangle edge. At 3,000 hexes the mesh cut
// the ridge off by 7.1 % of the diagonal, and lost more than 0.5 % of the volume, while the coverage
// ties had samples only at the prism's corners and its triangles' centres; with samples along the
// sharp edges, 2.2 % (2.7 % on one thread) and 0.0 %.
TEST(SurfaceToHex, AWedgesSharpEdgesAreNotCutOff) {
    const double height = 0.5 / std::tan(20.0 * std::numbers::pi / 180.0), length = 2.0;
    TriangleArrays wedge;
    wedge.points = {{-0.5, 0, 0}, {0.5, 0, 0}, {0, 0, height}, {-0.5, length, 0}, {0.5, length, 0}, {0, length, height}};
    wedge.triangles = {{0, 1, 2}, {3, 5, 4}, {0, 4, 1}, {0, 3, 4}, {1, 5, 2}, {1, 4, 5}, {2, 3, 0}, {2, 5, 3}};
    SurfaceToHexOptions options;
    options.target_hexes = 3000;
    auto result = surface_to_hex(surface_of(wedge), options);
    ASSERT_TRUE(static_cast<bool>(result)) << result.error().message;
    EXPECT_FALSE(result->report.flipped);  // wound counter-clockwise seen from outside
    const Judged j = judge(result->mesh);
    EXPECT_EQ(j.inverted, 0u);
    EXPECT_GE(j.min_sj, 0.3);
    EXPECT_LE(result->report.fidelity.hausdorff_relative(), 0.035);
    const double enclosed = height * length / 2.0;
    EXPECT_NEAR(j.volume, enclosed, 0.005 * enclosed);
}

TEST(SurfaceToHex, ConditionObjectiveStillUntanglesTheFreshSheets) {
    // A lumpy sphere (examples/surfaces/make_surface.py's blob) whose placed sheets hold inverted
    // hexes. The case that needs the mean-ratio untangling first is bunny00.off at 30k hexes (80
    // placed inverted hexes stayed inverted with the condition barrier, 141 s): too slow for this
    // suite; this one passes either way and guards the path.
    TriangleArrays blob = cases::icosphere(4, 1.0);
    for (Vec3& p : blob.points) {
        const double t = std::acos(std::clamp(p.z, -1.0, 1.0)), f = std::atan2(p.y, p.x);
        p = p * (1.0 + 0.2 * std::sin(3 * t) * std::cos(4 * f) + 0.1 * std::cos(5 * t));
    }
    SurfaceToHexOptions options;
    options.target_hexes = 2000;
    options.optimizer.objective = ShapeObjective::condition;
    auto result = surface_to_hex(surface_of(std::move(blob)), options);
    ASSERT_TRUE(static_cast<bool>(result)) << result.error().message;
    EXPECT_GT(result->report.placed_inverted, 0u);
    test::expect_valid(result->mesh, "blob");
    EXPECT_EQ(judge(result->mesh).inverted, 0u);
}

TEST(SurfaceToHex, TorusKeepsItsGenus) {
    const TriangleSurface t = surface_of(cases::torus(1.0, 0.4, 96, 48));
    SurfaceToHexOptions options;
    options.target_hexes = 5000;
    options.correct_volume = false;  // every boundary node stays on the torus
    options.quality_floor = 0.0;
    options.loosen_reach = 0.0;
    auto result = surface_to_hex(t, options);
    ASSERT_TRUE(static_cast<bool>(result)) << result.error().message;
    test::expect_valid(result->mesh, "torus");
    const Judged j = judge(result->mesh);
    EXPECT_EQ(j.inverted, 0u);
    EXPECT_GE(j.min_sj, 0.3);
    EXPECT_EQ(boundary_euler_characteristic(result->mesh), 0);  // genus 1
    EXPECT_EQ(result->report.boundary_genus, 1);
    EXPECT_EQ(result->report.boundary_components, 1u);
    const double exact = 2 * std::numbers::pi * std::numbers::pi * 1.0 * 0.4 * 0.4;
    // Uncorrected, the faces are chords: about 3 x the mean sag / tube radius is lost (~1.5 %).
    EXPECT_NEAR(j.volume, exact, 0.025 * exact);
    EXPECT_LT(j.volume, exact);
    // Nodes on the torus: distance from the core circle equals the tube radius.
    for (Vertex v : result->mesh.vertices()) {
        if (!result->mesh.is_boundary(v)) continue;
        const Vec3 p = result->mesh.position(v);
        const double ring = std::hypot(p.x, p.y) - 1.0;
        EXPECT_NEAR(std::hypot(ring, p.z), 0.4, 2e-3) << "vertex " << v.idx();
    }
}

TEST(SurfaceToHex, InsideOutSurfaceIsFlippedWithANote) {
    TriangleArrays s = cases::icosphere(4, 1.0);
    for (auto& t : s.triangles) std::swap(t[1], t[2]);
    SurfaceToHexOptions options;
    options.target_hexes = 1500;
    auto result = surface_to_hex(surface_of(std::move(s)), options);
    ASSERT_TRUE(static_cast<bool>(result)) << result.error().message;
    EXPECT_TRUE(result->report.flipped);
    ASSERT_FALSE(result->report.notes.empty());
    EXPECT_NE(result->report.notes[0].find("inside out"), std::string::npos);
    const Judged j = judge(result->mesh);
    EXPECT_EQ(j.inverted, 0u);
    EXPECT_NEAR(j.volume, 4.0 / 3.0 * std::numbers::pi, 0.02 * 4.0 / 3.0 * std::numbers::pi);
}

TEST(SurfaceToHex, KeepBothGivesTwoConformalMaterialsFillingTheBox) {
    const TriangleSurface sphere = surface_of(cases::icosphere(4, 1.0));
    SurfaceToHexOptions options;
    options.keep = KeepSides::both;
    options.size = 0.25;
    options.correct_volume = false;
    auto result = surface_to_hex(sphere, options);
    ASSERT_TRUE(static_cast<bool>(result)) << result.error().message;
    const HexMesh& mesh = result->mesh;
    test::expect_valid(mesh, "both");
    const Judged j = judge(mesh);
    EXPECT_EQ(j.inverted, 0u);
    auto material = *mesh.find_property<Cell, int>("material");
    double inner = 0, outer = 0;
    for (Cell c : mesh.cells()) ((material[c] == 1) ? inner : outer) += exact_hex_volume(mesh, c);
    // Uncorrected chords of a sphere at h = 0.25 lose about 3 x (2 h^2 / 8) (2 / 3) = 3 %.
    EXPECT_NEAR(inner, 4.0 / 3.0 * std::numbers::pi, 0.05 * 4.0 / 3.0 * std::numbers::pi);
    // The box: the sphere's bounding box [-1, 1]^3 grown by 5 %, rounded up to whole cells of 0.25.
    const double side = std::ceil(2.0 * 1.05 / 0.25) * 0.25;
    EXPECT_NEAR(inner + outer, side * side * side, 1e-6 * side * side * side);
    // The two materials meet on the sphere: every vertex shared by both lies on it.
    std::map<std::int32_t, int> seen;
    for (Cell c : mesh.cells())
        for (Vertex v : mesh.cell_vertices(c)) seen[v.idx()] |= material[c];
    std::size_t shared = 0;
    for (auto [v, mask] : seen)
        if (mask == 3) {
            ++shared;
            EXPECT_NEAR(length(mesh.position(Vertex(v))), 1.0, 3e-3) << "vertex " << v;
        }
    EXPECT_GT(shared, 100u);
}

TEST(SurfaceToHex, EveryGroupingRuleGivesAValidMesh) {
    const TriangleSurface t = surface_of(cases::torus(1.0, 0.4, 64, 32));
    std::map<GroupRule, std::size_t> inside;
    for (GroupRule rule : {GroupRule::winding, GroupRule::fraction, GroupRule::all_inside, GroupRule::all_outside}) {
        SurfaceToHexOptions options;
        options.size = 0.1;
        options.group = rule;
        auto result = surface_to_hex(t, options);
        ASSERT_TRUE(static_cast<bool>(result)) << to_string(rule) << ": " << result.error().message;
        test::expect_valid(result->mesh, to_string(rule));
        EXPECT_EQ(judge(result->mesh).inverted, 0u) << to_string(rule);
        inside[rule] = result->report.inside_hexes;
    }
    // The paper's modes bracket the per-hex rules.
    EXPECT_GT(inside[GroupRule::all_inside], inside[GroupRule::winding]);
    EXPECT_LT(inside[GroupRule::all_outside], inside[GroupRule::winding]);
    EXPECT_GT(inside[GroupRule::all_inside], inside[GroupRule::fraction]);
    EXPECT_LT(inside[GroupRule::all_outside], inside[GroupRule::fraction]);
}

TEST(SurfaceToHex, GivenBackgroundMeshIsUsed) {
    const TriangleSurface sphere = surface_of(cases::icosphere(4, 1.0));
    const HexMesh background = make_grid(12, 12, 12, {-1.3, -1.3, -1.3}, {1.3, 1.3, 1.3});
    SurfaceToHexOptions options;
    options.background = &background;
    auto result = surface_to_hex(sphere, options);
    ASSERT_TRUE(static_cast<bool>(result)) << result.error().message;
    EXPECT_EQ(result->report.background_hexes, 12u * 12u * 12u);
    EXPECT_NEAR(result->report.size, 2.6 / 12, 1e-9);
    EXPECT_EQ(judge(result->mesh).inverted, 0u);
}

TEST(SurfaceToHex, RefusesASurfaceThinnerThanACell) {
    // Two tiny spheres 10 apart: no cell centre of a grid of 0.7 falls in either.
    TriangleArrays a = cases::icosphere(2, 0.01), b = cases::icosphere(2, 0.01);
    const std::int32_t offset = static_cast<std::int32_t>(a.points.size());
    for (Vec3 p : b.points) a.points.push_back(p + Vec3{10.0, 0, 0});
    for (auto t : b.triangles) a.triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
    const TriangleSurface sphere = surface_of(std::move(a));
    SurfaceToHexOptions options;
    options.size = 0.7;
    auto result = surface_to_hex(sphere, options);
    ASSERT_FALSE(static_cast<bool>(result));
    EXPECT_NE(result.error().message.find("no hex"), std::string::npos) << result.error().message;
}

TEST(SurfaceToHex, RefusesAGridOverTheLimit) {
    const TriangleSurface sphere = surface_of(cases::icosphere(2, 1.0));
    SurfaceToHexOptions options;
    options.size = 1e-4;
    auto result = surface_to_hex(sphere, options);
    ASSERT_FALSE(static_cast<bool>(result));
    EXPECT_NE(result.error().message.find("limit"), std::string::npos) << result.error().message;
}

TEST(SurfaceToHex, OpenSurfaceGivesAValidMeshWithANote) {
    TriangleArrays s = cases::icosphere(4, 1.0);
    s.triangles.resize(s.triangles.size() - 3);  // a small hole
    SurfaceToHexOptions options;
    options.target_hexes = 1500;
    auto result = surface_to_hex(surface_of(std::move(s)), options);
    ASSERT_TRUE(static_cast<bool>(result)) << result.error().message;
    test::expect_valid(result->mesh, "open sphere");
    EXPECT_EQ(judge(result->mesh).inverted, 0u);
    bool noted = false;
    for (const auto& n : result->report.notes) noted = noted || n.find("open") != std::string::npos;
    EXPECT_TRUE(noted);
}

TEST(SurfaceToHex, TrianglesReversedAgainstTheirNeighboursAreReorientedFirst) {
    // A sphere with the triangles of one side (x > 0.3) reversed: their winding numbers cancel
    // the rest's, and classified as it is the inside there would be empty.
    TriangleArrays s = cases::icosphere(4, 1.0);
    std::size_t reversed = 0;
    for (auto& t : s.triangles)
        if (s.points[static_cast<std::size_t>(t[0])].x + s.points[static_cast<std::size_t>(t[1])].x + s.points[static_cast<std::size_t>(t[2])].x > 0.9) {
            std::swap(t[1], t[2]);
            ++reversed;
        }
    ASSERT_GT(reversed, 100u);
    SurfaceToHexOptions options;
    options.target_hexes = 1500;
    auto result = surface_to_hex(surface_of(std::move(s)), options);
    ASSERT_TRUE(static_cast<bool>(result)) << result.error().message;
    EXPECT_EQ(result->report.reoriented_triangles, reversed);
    EXPECT_EQ(result->report.diagnosis.inconsistent_edges, 0u);  // the diagnosis of the surface meshed
    test::expect_valid(result->mesh, "reoriented sphere");
    const Judged j = judge(result->mesh);
    EXPECT_EQ(j.inverted, 0u);
    EXPECT_NEAR(hex_mesh_volume(result->mesh), 4.0 / 3.0 * std::numbers::pi, 0.01 * 4.0 / 3.0 * std::numbers::pi);
    bool noted = false;
    for (const auto& n : result->report.notes) noted = noted || n.find("reversed to agree") != std::string::npos;
    EXPECT_TRUE(noted);
}

TEST(SurfaceToHex, AHoleWiderThanACellIsSpannedByAValidMesh) {
    // A sphere without its cap above z = 0.6: a hole 1.6 across, about ten cells. Placed on its
    // closest points, the nodes over the hole would fold onto the rim; they stay off the surface.
    TriangleArrays s = cases::icosphere(4, 1.0);
    std::erase_if(s.triangles, [&](const auto& t) {
        return s.points[static_cast<std::size_t>(t[0])].z + s.points[static_cast<std::size_t>(t[1])].z + s.points[static_cast<std::size_t>(t[2])].z > 1.8;
    });
    SurfaceToHexOptions options;
    options.target_hexes = 1500;
    auto result = surface_to_hex(surface_of(std::move(s)), options);
    ASSERT_TRUE(static_cast<bool>(result)) << result.error().message;
    const HexMesh& mesh = result->mesh;
    test::expect_valid(mesh, "capless sphere");
    EXPECT_EQ(judge(mesh).inverted, 0u);
    EXPECT_GT(result->report.hole_nodes, 0u);
    bool spanned = false, uncorrected = false;
    for (const auto& n : result->report.notes) {
        spanned = spanned || n.find("span holes") != std::string::npos;
        uncorrected = uncorrected || n.find("volume is not corrected") != std::string::npos;
    }
    EXPECT_TRUE(spanned);
    EXPECT_TRUE(uncorrected);
    // The mesh spans the hole near the cap's plane (where the winding number is 1/2), its
    // boundary not pulled onto the rim 0.8 from the axis, and stays below where the cap was.
    bool across = false;
    double top = -1.0;
    for (Vertex v : mesh.vertices()) {
        const Vec3 p = mesh.position(v);
        top = std::max(top, p.z);
        across = across || (mesh.is_boundary(v) && p.x * p.x + p.y * p.y < 0.04 && p.z > 0.5);
    }
    EXPECT_TRUE(across);
    EXPECT_LT(top, 0.9);
}

TEST(SurfaceToHex, GridBandGivesTheMeshOfTheWholeGrid) {
    // The band leaves out cells that the cut would remove anyway: the result must be the same mesh,
    // node for node, as from the whole box (on a box mostly far from the surface, a torus, and an
    // open surface, whose winding number passes 1/2 away from its triangles, beside a sphere).
    TriangleArrays spheres = cases::icosphere(3, 1.0), small = cases::icosphere(3, 0.7);
    const std::int32_t offset = static_cast<std::int32_t>(spheres.points.size());
    for (Vec3 p : small.points) spheres.points.push_back(p + Vec3{2.5, 2.5, 2.5});
    for (auto t : small.triangles) spheres.triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
    TriangleArrays open = cases::icosphere(3, 1.0);
    open.triangles.resize(open.triangles.size() - 40);
    const std::int32_t open_offset = static_cast<std::int32_t>(open.points.size());
    for (Vec3 p : small.points) open.points.push_back(p + Vec3{-2.5, 2.5, 2.5});
    for (auto t : small.triangles) open.triangles.push_back({t[0] + open_offset, t[1] + open_offset, t[2] + open_offset});
    const std::pair<const char*, TriangleArrays> surfaces[] = {
        {"two spheres", std::move(spheres)}, {"torus", cases::torus(1.0, 0.35, 40, 16)}, {"open sphere", std::move(open)}};
    for (const auto& [name, arrays] : surfaces) {
        const TriangleSurface surface = surface_of(arrays);
        SurfaceToHexOptions options;
        options.target_hexes = 2000;
        options.threads = 1;
        auto banded = surface_to_hex(surface, options);
        options.grid_band = 0.0;
        auto whole = surface_to_hex(surface, options);
        ASSERT_TRUE(banded && whole) << name;
        EXPECT_LT(banded->report.background_hexes, whole->report.background_hexes) << name;
        ASSERT_EQ(banded->mesh.cell_count(), whole->mesh.cell_count()) << name;
        ASSERT_EQ(banded->mesh.vertex_slots(), whole->mesh.vertex_slots()) << name;
        std::size_t moved = 0;
        for (Vertex v : whole->mesh.vertices()) moved += banded->mesh.position(v) != whole->mesh.position(v);
        EXPECT_EQ(moved, 0u) << name;
        for (Cell c : whole->mesh.cells()) EXPECT_EQ(banded->mesh.cell_vertices(c), whole->mesh.cell_vertices(c)) << name;
    }
}

TEST(SurfaceToHex, TwoSeparateSpheresGiveTwoComponents) {
    TriangleArrays a = cases::icosphere(4, 1.0), b = cases::icosphere(4, 0.8);
    const std::int32_t offset = static_cast<std::int32_t>(a.points.size());
    for (Vec3 p : b.points) a.points.push_back(p + Vec3{3.0, 0, 0});
    for (auto t : b.triangles) a.triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
    SurfaceToHexOptions options;
    options.target_hexes = 3000;
    auto result = surface_to_hex(surface_of(std::move(a)), options);
    ASSERT_TRUE(static_cast<bool>(result)) << result.error().message;
    test::expect_valid(result->mesh, "two spheres");
    const Judged j = judge(result->mesh);
    EXPECT_EQ(j.inverted, 0u);
    const double exact = 4.0 / 3.0 * std::numbers::pi * (1.0 + 0.512);
    EXPECT_NEAR(j.volume, exact, 0.02 * exact);
    EXPECT_EQ(boundary_euler_characteristic(result->mesh), 4);
}

}  // namespace
}  // namespace hexsheet
