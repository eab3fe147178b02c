// Tests of libsheet/src/surface_fidelity.cpp. Every expected value is worked out by hand or by an
// independent computation written here (other quadrature rules, the divergence theorem, distances
// to the analytic sphere, libopt's closest-point queries on a finely triangulated mesh boundary),
// never by the functions under test.
#include "hexsheet/sheet/surface_fidelity.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "hexsheet/hex/grid.h"
#include "hexsheet/hex/hex_tables.h"
#include "hexsheet/hex/mesh.h"
#include "opt/opt_cases.h"

namespace hexsheet {
namespace {

using Triangles = std::vector<std::array<std::int32_t, 3>>;

TriangleSurface make_surface(std::vector<Vec3> points, Triangles triangles) {
    Result<TriangleSurface> surface = TriangleSurface::from_triangles(std::move(points), std::move(triangles));
    if (!surface) throw std::runtime_error(surface.error().message);
    return std::move(surface).value();
}

// The parameter-cube corner of each VTK hex corner.
constexpr std::array<std::array<double, 3>, 8> unit_corners{{
    {0, 0, 0},
    {1, 0, 0},
    {1, 1, 0},
    {0, 1, 0},
    {0, 0, 1},
    {1, 0, 1},
    {1, 1, 1},
    {0, 1, 1},
}};

HexMesh single_hex(const std::array<Vec3, 8>& points) {
    HexMesh mesh;
    std::array<Vertex, 8> vertices;
    for (std::size_t i = 0; i < 8; ++i) vertices[i] = mesh.add_vertex(points[i]);
    mesh.add_cell(vertices);
    return mesh;
}

std::array<Vec3, 8> unit_cube_points() {
    std::array<Vec3, 8> p;
    for (std::size_t i = 0; i < 8; ++i) p[i] = {unit_corners[i][0], unit_corners[i][1], unit_corners[i][2]};
    return p;
}

// The trilinear map by its shape functions (a different formulation from the code's edge vectors).
Vec3 trilinear(const std::array<Vec3, 8>& p, double u, double v, double w) {
    Vec3 x;
    for (std::size_t i = 0; i < 8; ++i) {
        const double n = (unit_corners[i][0] ? u : 1 - u) * (unit_corners[i][1] ? v : 1 - v) * (unit_corners[i][2] ? w : 1 - w);
        x += n * p[i];
    }
    return x;
}

// det J by central differences, exact up to rounding because the map is affine in each parameter.
double jacobian_by_differences(const std::array<Vec3, 8>& p, double u, double v, double w) {
    const double h = 0.25;
    const Vec3 xu = (trilinear(p, u + h, v, w) - trilinear(p, u - h, v, w)) / (2 * h);
    const Vec3 xv = (trilinear(p, u, v + h, w) - trilinear(p, u, v - h, w)) / (2 * h);
    const Vec3 xw = (trilinear(p, u, v, w + h) - trilinear(p, u, v, w - h)) / (2 * h);
    return triple_product(xu, xv, xw);
}

// Simpson's rule on [0, 1] with `panels` panels: exact for cubics, so its tensor product is exact
// for det J (degree <= 2 in each parameter) and for the flux integrand below.
std::vector<std::pair<double, double>> simpson_rule(int panels) {
    std::vector<std::pair<double, double>> rule;
    const double h = 1.0 / panels;
    for (int k = 0; k < panels; ++k) {
        rule.push_back({k * h, h / 6});
        rule.push_back({(k + 0.5) * h, 4 * h / 6});
        rule.push_back({(k + 1) * h, h / 6});
    }
    return rule;
}

double volume_by_simpson(const std::array<Vec3, 8>& p) {
    double sum = 0;
    const auto rule = simpson_rule(2);
    for (auto [u, wu] : rule)
        for (auto [v, wv] : rule)
            for (auto [w, ww] : rule) sum += wu * wv * ww * jacobian_by_differences(p, u, v, w);
    return sum;
}

// The divergence theorem: the volume is a third of the flux of x through the bilinear boundary
// quads (corners counter-clockwise seen from outside), each integral done by Simpson's rule
// (exact: the integrand has degree <= 2 in each parameter).
double flux_volume(const std::vector<std::array<Vec3, 4>>& quads) {
    const auto rule = simpson_rule(1);
    double sum = 0;
    for (const auto& [p0, p1, p2, p3] : quads)
        for (auto [s, ws] : rule)
            for (auto [t, wt] : rule) {
                const Vec3 x = (1 - s) * (1 - t) * p0 + s * (1 - t) * p1 + s * t * p2 + (1 - s) * t * p3;
                const Vec3 xs = (1 - t) * (p1 - p0) + t * (p2 - p3);
                const Vec3 xt = (1 - s) * (p3 - p0) + s * (p2 - p1);
                sum += ws * wt * dot(x, cross(xs, xt));
            }
    return sum / 3;
}

std::vector<std::array<Vec3, 4>> hex_faces(const std::array<Vec3, 8>& p) {
    std::vector<std::array<Vec3, 4>> quads;
    for (const auto& f : hex_tables::face_vertices)
        quads.push_back({p[static_cast<std::size_t>(f[0])], p[static_cast<std::size_t>(f[1])], p[static_cast<std::size_t>(f[2])],
                         p[static_cast<std::size_t>(f[3])]});
    return quads;
}

std::vector<std::array<Vec3, 4>> mesh_boundary_quads(const HexMesh& mesh) {
    std::vector<std::array<Vec3, 4>> quads;
    for (Face f : mesh.faces()) {
        if (!mesh.is_boundary(f)) continue;
        const auto v = mesh.halfface_vertices(mesh.boundary_halfface(f));
        quads.push_back({mesh.position(v[0]), mesh.position(v[1]), mesh.position(v[2]), mesh.position(v[3])});
    }
    return quads;
}

// Quads (counter-clockwise seen from outside) to triangles, appended.
void add_quad(std::vector<Vec3>& points, Triangles& triangles, const std::array<Vec3, 4>& q) {
    const auto base = static_cast<std::int32_t>(points.size());
    points.insert(points.end(), q.begin(), q.end());
    triangles.push_back({base, base + 1, base + 2});
    triangles.push_back({base, base + 2, base + 3});
}

std::array<Vec3, 8> box_corners(const Vec3& lo, const Vec3& hi) {
    return {Vec3{lo.x, lo.y, lo.z}, Vec3{hi.x, lo.y, lo.z}, Vec3{hi.x, hi.y, lo.z}, Vec3{lo.x, hi.y, lo.z},
            Vec3{lo.x, lo.y, hi.z}, Vec3{hi.x, lo.y, hi.z}, Vec3{hi.x, hi.y, hi.z}, Vec3{lo.x, hi.y, hi.z}};
}

// The six faces of the box [lo, hi], two triangles each, outward.
TriangleSurface box_surface(const Vec3& lo, const Vec3& hi) {
    std::vector<Vec3> points;
    Triangles triangles;
    for (const auto& q : hex_faces(box_corners(lo, hi))) add_quad(points, triangles, q);
    return make_surface(std::move(points), std::move(triangles));
}

// ---- hex_volume ----

TEST(HexVolume, UnitCube) {
    HexMesh mesh = single_hex(unit_cube_points());
    EXPECT_NEAR(hex_volume(mesh, Cell(0)), 1.0, 1e-15);
}

TEST(HexVolume, AffineParallelepipedFarFromTheOrigin) {
    // x = A u + t with det A = 2 (1.5 * 0.8 + 0.4 * 0.2) - 0.5 (0 * 0.8 + 0.4 * 0.1) + 0.3 (0 * 0.2 - 1.5 * 0.1)
    //                        = 2.56 - 0.02 - 0.045 = 2.495.
    const double a[3][3] = {{2, 0.5, 0.3}, {0, 1.5, -0.4}, {0.1, 0.2, 0.8}};
    const Vec3 t{1000, -2000, 500};
    std::array<Vec3, 8> p;
    for (std::size_t i = 0; i < 8; ++i) {
        const auto& u = unit_corners[i];
        for (int r = 0; r < 3; ++r) p[i][r] = t[r] + a[r][0] * u[0] + a[r][1] * u[1] + a[r][2] * u[2];
    }
    HexMesh mesh = single_hex(p);
    EXPECT_NEAR(hex_volume(mesh, Cell(0)), 2.495, 1e-9);
}

TEST(HexVolume, OneCornerMovedByHand) {
    // Corner 6 moved by d: x = (u, v, w) + uvw d, J = I + d (vw, uw, uv)^T, det J = 1 + d . (vw, uw, uv),
    // whose integral over the unit cube is 1 + (d.x + d.y + d.z) / 4.
    std::array<Vec3, 8> p = unit_cube_points();
    const Vec3 d{0.5, -0.2, 0.9};
    p[6] += d;
    HexMesh mesh = single_hex(p);
    EXPECT_NEAR(hex_volume(mesh, Cell(0)), 1 + (0.5 - 0.2 + 0.9) / 4, 1e-14);
}

TEST(HexVolume, TrilinearHexMatchesSimpsonAndTheDivergenceTheorem) {
    std::array<Vec3, 8> p = unit_cube_points();
    p[1] += Vec3{0.1, 0.2, -0.3};
    p[2] += Vec3{-0.2, 0.1, 0.3};
    p[6] += Vec3{0.4, 0.3, 0.5};
    p[7] += Vec3{0.3, -0.2, 0.1};
    p[4] += Vec3{-0.1, 0.0, 0.2};
    const double simpson = volume_by_simpson(p);
    const double flux = flux_volume(hex_faces(p));
    ASSERT_NEAR(simpson, flux, 1e-13);  // the two independent references agree
    // The hex is far from affine: a one-point rule (det J at the centre) would be off.
    ASSERT_GT(std::abs(jacobian_by_differences(p, 0.5, 0.5, 0.5) - simpson), 1e-2);
    HexMesh mesh = single_hex(p);
    EXPECT_NEAR(hex_volume(mesh, Cell(0)), simpson, 1e-13);
}

TEST(HexVolume, InvertedHexIsNegative) {
    // The unit cube mirrored in z (top and bottom swapped), scaled by 2 in x: volume -2.
    std::array<Vec3, 8> p = unit_cube_points();
    for (Vec3& q : p) {
        q.z = 1 - q.z;
        q.x *= 2;
    }
    HexMesh mesh = single_hex(p);
    EXPECT_NEAR(hex_volume(mesh, Cell(0)), -2.0, 1e-14);
}

TEST(HexVolume, MeshVolumeOfAGridAndOfASubset) {
    HexMesh mesh = make_grid(3, 4, 5, {-1, 0, 2}, {2, 2, 7});
    EXPECT_NEAR(hex_mesh_volume(mesh), 3.0 * 2.0 * 5.0, 1e-12);
    const std::vector<Cell> two{Cell(0), Cell(5)};
    EXPECT_NEAR(hex_mesh_volume(mesh, two), 2 * (1.0 * 0.5 * 1.0), 1e-14);
}

TEST(HexVolume, RefusesADeletedCell) {
    HexMesh mesh = make_grid(2, 1, 1);
    mesh.delete_cell(Cell(1));
    EXPECT_THROW(hex_volume(mesh, Cell(1)), std::invalid_argument);
    const std::vector<Cell> cells{Cell(0), Cell(1)};
    EXPECT_THROW(hex_mesh_volume(mesh, cells), std::invalid_argument);
    EXPECT_NEAR(hex_mesh_volume(mesh), 0.5, 1e-15);  // all live cells
}

// ---- enclosed_volume ----

TEST(SurfaceFidelity, EnclosedVolumeOfABoxByHand) {
    EXPECT_NEAR(enclosed_volume(box_surface({0, 0, 0}, {2, 3, 1})), 6.0, 1e-14);
    EXPECT_NEAR(enclosed_volume(box_surface({100, -50, 20}, {100.5, -49, 24})), 2.0, 1e-11);
    // Inside out: every triangle reversed.
    std::vector<Vec3> points;
    Triangles triangles;
    for (const auto& q : hex_faces(box_corners({0, 0, 0}, {2, 3, 1}))) add_quad(points, triangles, {q[3], q[2], q[1], q[0]});
    EXPECT_NEAR(enclosed_volume(make_surface(points, triangles)), -6.0, 1e-14);
}

TEST(SurfaceFidelity, EnclosedVolumeOfAFineIcosphere) {
    const double r = 1.7;
    const Vec3 centre{5, -3, 2};
    cases::TriangleArrays sphere = cases::icosphere(5, r);
    // The divergence theorem face by face: V = sum(area * distance of the plane from the centre) / 3,
    // and the polyhedron lies between the ball through its vertices and the ball its face planes touch.
    double by_faces = 0, inner_radius = r;
    for (const auto& t : sphere.triangles) {
        const Vec3 a = sphere.points[static_cast<std::size_t>(t[0])], b = sphere.points[static_cast<std::size_t>(t[1])],
                   c = sphere.points[static_cast<std::size_t>(t[2])];
        const Vec3 n = cross(b - a, c - a);
        const double height = dot(a, n) / length(n);
        by_faces += 0.5 * length(n) * height / 3;
        inner_radius = std::min(inner_radius, height);
    }
    for (Vec3& p : sphere.points) p += centre;
    const double volume = enclosed_volume(make_surface(sphere.points, sphere.triangles));
    const double ball = 4.0 / 3.0 * std::numbers::pi * r * r * r;
    EXPECT_NEAR(volume, by_faces, 1e-12 * ball);
    EXPECT_LT(volume, ball);
    EXPECT_GT(volume, 4.0 / 3.0 * std::numbers::pi * std::pow(inner_radius, 3));
    EXPECT_NEAR(volume / ball, 1.0, 2e-3);  // 20480 triangles: about 0.06 % below the ball
}

// ---- measure_surface_fidelity ----

TEST(SurfaceFidelity, GridAgainstItsOwnBox) {
    const Vec3 lo{-1, 0, 2}, hi{2, 2, 7};
    HexMesh mesh = make_grid(3, 4, 5, lo, hi);
    const SurfaceFidelity f = measure_surface_fidelity(mesh, {}, box_surface(lo, hi));
    EXPECT_NEAR(f.surface_volume, 30.0, 1e-12);
    EXPECT_NEAR(f.mesh_volume, 30.0, 1e-12);
    EXPECT_NEAR(f.volume_change, 0.0, 1e-13);
    EXPECT_NEAR(f.diagonal, std::sqrt(9.0 + 4.0 + 25.0), 1e-14);
    EXPECT_LT(f.mesh_to_surface, 1e-12);
    EXPECT_LT(f.surface_to_mesh, 1e-12);
    EXPECT_LT(f.hausdorff, 1e-12);
    EXPECT_LT(f.mean_mesh_to_surface, 1e-12);
    EXPECT_EQ(f.quad_fan_deviation, 0.0);  // planar parallelograms
    const std::size_t quads = 2 * (3 * 4 + 4 * 5 + 3 * 5);
    EXPECT_EQ(f.boundary_quads, quads);
    EXPECT_EQ(f.mesh_samples, quads * 25);   // (3 + 2)^2 per quad
    EXPECT_EQ(f.surface_samples, 12u * 15);  // (3 + 2)(3 + 3) / 2 per triangle
}

TEST(SurfaceFidelity, SubsetOfAGridAgainstItsBox) {
    HexMesh mesh = make_grid(4, 4, 4);
    std::vector<Cell> left;  // the cells with x < 0.5 (cell (i, j, k) is i + 4 (j + 4 k))
    for (int k = 0; k < 4; ++k)
        for (int j = 0; j < 4; ++j)
            for (int i = 0; i < 2; ++i) left.push_back(Cell(i + 4 * (j + 4 * k)));
    std::vector<Cell> twice = left;  // duplicates count once, in the volume as in the boundary
    twice.insert(twice.end(), left.begin(), left.begin() + 5);
    const SurfaceFidelity f = measure_surface_fidelity(mesh, twice, box_surface({0, 0, 0}, {0.5, 1, 1}));
    EXPECT_EQ(f.boundary_quads, 16u + 16u + 8u + 8u + 8u + 8u);
    EXPECT_NEAR(f.mesh_volume, 0.5, 1e-14);
    EXPECT_NEAR(f.volume_change, 0.0, 1e-13);
    EXPECT_LT(f.hausdorff, 1e-12);
}

TEST(SurfaceFidelity, BoxWithItsTopRaisedByD) {
    // The surface is the mesh's box with the top face moved up by d. Mesh -> surface: a point of the
    // mesh's top face at (x, y, 1) is min(d, x, 1 - x, y, 1 - y) from the surface (its sides reach
    // the mesh's top edges), so the maximum is d; every other mesh point lies on the surface.
    // Surface -> mesh: the raised top is d above the mesh, the sides at most d. Hausdorff = d.
    // The area-weighted mean over the mesh: the integral of min(d, x, 1 - x, y, 1 - y) over the top,
    // d (1 - 2d)^2 + int_0^d r 4 (1 - 2r) dr = d (1 - 2d)^2 + 2 d^2 - 8 d^3 / 3, over the area 6, less
    // what the trapezoidal rule on the samples (spacing h = 1/16; d = 2h puts the kinks at x = d on
    // sample lines) misses: on the 8 sample cells the diagonal kinks of min(x, y) cross, it takes
    // the corners' mean a + h/4 of min(x, y) on [a, a + h]^2 for the true a + h/3, h^3 / 12 each.
    const double d = 0.125, h = 1.0 / 16;
    HexMesh mesh = make_grid(4, 4, 4);
    const SurfaceFidelity f = measure_surface_fidelity(mesh, {}, box_surface({0, 0, 0}, {1, 1, 1 + d}));
    EXPECT_NEAR(f.mesh_to_surface, d, 1e-12);
    EXPECT_NEAR(f.surface_to_mesh, d, 1e-12);
    EXPECT_NEAR(f.hausdorff, d, 1e-12);
    EXPECT_NEAR(f.hausdorff_relative(), d / std::sqrt(2 + (1 + d) * (1 + d)), 1e-12);
    EXPECT_NEAR(f.surface_volume, 1 + d, 1e-14);
    EXPECT_NEAR(f.volume_change, (1 - (1 + d)) / (1 + d), 1e-13);
    EXPECT_GE(f.hausdorff_bound, d);
    EXPECT_GT(f.surface_to_mesh_at.z, 1 + d - 1e-12);  // found on the raised top
    const double top_integral = d * (1 - 2 * d) * (1 - 2 * d) + 2 * d * d - 8 * d * d * d / 3;
    EXPECT_NEAR(f.mean_mesh_to_surface, (top_integral - 8 * h * h * h / 12) / 6, 1e-12);
}

TEST(SurfaceFidelity, BoxOffsetByDOnEverySide) {
    // The surface is the box grown by d on every side (sharp corners). Every point of the mesh's
    // boundary is exactly d inside the surface; the surface's corners are sqrt(3) d from the mesh's.
    const double d = 0.05;
    const Vec3 lo{0, 0, 0}, hi{1, 2, 3};
    HexMesh mesh = make_grid(3, 4, 5, lo, hi);
    for (int samples : {0, 3}) {
        SurfaceFidelityOptions options;
        options.samples_per_edge = samples;
        const SurfaceFidelity f = measure_surface_fidelity(mesh, {}, box_surface(lo - Vec3{d, d, d}, hi + Vec3{d, d, d}), options);
        EXPECT_NEAR(f.mesh_to_surface, d, 1e-12);
        EXPECT_NEAR(f.mean_mesh_to_surface, d, 1e-12);
        EXPECT_NEAR(f.surface_to_mesh, std::sqrt(3.0) * d, 1e-12);
        EXPECT_NEAR(f.hausdorff, std::sqrt(3.0) * d, 1e-12);
        EXPECT_NEAR(f.surface_volume, (1 + 2 * d) * (2 + 2 * d) * (3 + 2 * d), 1e-12);
        EXPECT_NEAR(f.volume_change, 6.0 / ((1 + 2 * d) * (2 + 2 * d) * (3 + 2 * d)) - 1, 1e-13);
        // The certified bounds hold the true values (d and sqrt(3) d).
        EXPECT_GE(f.mesh_to_surface_bound, d - 1e-12);
        EXPECT_GE(f.surface_to_mesh_bound, std::sqrt(3.0) * d - 1e-12);
    }
}

TEST(SurfaceFidelity, SpikeTheMeshLacksIsSeenFromTheSurfaceOnly) {
    // The unit box whose top face has a thin square pyramid: base [0.5 - e, 0.5 + e]^2, tip s above
    // the face centre. The tip is s from the mesh's top face. The mesh's samples under the spike's
    // base: only the face centre (samples are 1/16 apart), which is s e / sqrt(s^2 + e^2) from the
    // pyramid's sides (the distance to their planes; the feet lie on the sides); the rest of the
    // mesh's boundary lies on the surface.
    const double e = 0.01, s = 0.3;
    std::vector<Vec3> points;
    Triangles triangles;
    const auto faces = hex_faces(box_corners({0, 0, 0}, {1, 1, 1}));
    for (std::size_t k = 0; k < faces.size(); ++k)
        if (k != 1) add_quad(points, triangles, faces[k]);  // all but the top
    const std::array<Vec3, 4> outer{Vec3{0, 0, 1}, Vec3{1, 0, 1}, Vec3{1, 1, 1}, Vec3{0, 1, 1}};
    const std::array<Vec3, 4> inner{Vec3{0.5 - e, 0.5 - e, 1}, Vec3{0.5 + e, 0.5 - e, 1}, Vec3{0.5 + e, 0.5 + e, 1},
                                    Vec3{0.5 - e, 0.5 + e, 1}};
    for (std::size_t k = 0; k < 4; ++k) add_quad(points, triangles, {outer[k], outer[(k + 1) % 4], inner[(k + 1) % 4], inner[k]});
    const auto tip = static_cast<std::int32_t>(points.size());
    points.push_back({0.5, 0.5, 1 + s});
    for (std::size_t k = 0; k < 4; ++k) {
        const auto base = static_cast<std::int32_t>(points.size());
        points.push_back(inner[k]);
        points.push_back(inner[(k + 1) % 4]);
        triangles.push_back({base, base + 1, tip});
    }
    HexMesh mesh = make_grid(4, 4, 4);
    const SurfaceFidelity f = measure_surface_fidelity(mesh, {}, make_surface(points, triangles));
    EXPECT_NEAR(f.surface_to_mesh, s, 1e-12);
    EXPECT_NEAR(f.surface_to_mesh_at.z, 1 + s, 1e-12);
    EXPECT_NEAR(f.mesh_to_surface, s * e / std::sqrt(s * s + e * e), 1e-12);
    EXPECT_NEAR(f.hausdorff, s, 1e-12);
    EXPECT_NEAR(f.surface_volume, 1 + (2 * e) * (2 * e) * s / 3, 1e-14);
}

TEST(SurfaceFidelity, BallAgainstAnIcosphere) {
    // n^3 hexes mapped onto the unit ball (boundary vertices on the unit sphere, bilinear quads
    // inside it), against a fine icosphere of radius 1.
    HexMesh mesh = cases::ball_mapped_grid(8, 0.0);
    cases::TriangleArrays sphere = cases::icosphere(5, 1.0);
    // The icosphere lies within `icosphere_sag` of the unit sphere (its Hausdorff distance to it: the
    // face planes' smallest distance from the centre), so distances to it and to the sphere differ
    // by at most that.
    double icosphere_sag = 0, by_faces = 0;
    for (const auto& t : sphere.triangles) {
        const Vec3 a = sphere.points[static_cast<std::size_t>(t[0])], b = sphere.points[static_cast<std::size_t>(t[1])],
                   c = sphere.points[static_cast<std::size_t>(t[2])];
        const Vec3 n = cross(b - a, c - a);
        icosphere_sag = std::max(icosphere_sag, 1 - dot(a, n) / length(n));
        by_faces += 0.5 * length(n) * (dot(a, n) / length(n)) / 3;
    }
    const TriangleSurface surface = make_surface(sphere.points, sphere.triangles);
    const SurfaceFidelity f = measure_surface_fidelity(mesh, {}, surface);

    // Volumes: the mesh's by the divergence theorem over its boundary quads, the icosphere's face by face.
    const auto quads = mesh_boundary_quads(mesh);
    const double mesh_volume = flux_volume(quads);
    EXPECT_NEAR(f.mesh_volume, mesh_volume, 1e-12);
    EXPECT_NEAR(f.surface_volume, by_faces, 1e-12);
    EXPECT_NEAR(f.volume_change, (mesh_volume - by_faces) / by_faces, 1e-12);
    EXPECT_LT(f.volume_change, 0.0);  // the bilinear quads cut inside the sphere

    // Mesh -> surface against the distance to the unit sphere (1 - |x|: every boundary point is
    // inside it), at the samples the options ask for ((i/4, j/4) on each quad) and on a fine grid.
    double at_samples = 0, fine = 0, fan_deviation = 0;
    for (const auto& [p0, p1, p2, p3] : quads) {
        fan_deviation = std::max(fan_deviation, length(p0 - p1 + p2 - p3) / 16);
        for (int j = 0; j <= 32; ++j)
            for (int i = 0; i <= 32; ++i) {
                const double s = i / 32.0, t = j / 32.0;
                const Vec3 x = (1 - s) * (1 - t) * p0 + s * (1 - t) * p1 + s * t * p2 + (1 - s) * t * p3;
                const double gap = 1 - length(x);
                fine = std::max(fine, gap);
                if (i % 8 == 0 && j % 8 == 0) at_samples = std::max(at_samples, gap);
            }
    }
    ASSERT_GT(fine, 10 * icosphere_sag);  // the test resolves the mesh's own error
    EXPECT_NEAR(f.mesh_to_surface, at_samples, icosphere_sag + 1e-12);
    EXPECT_LE(f.mesh_to_surface, fine + icosphere_sag + 1e-12);
    EXPECT_GE(f.mesh_to_surface_bound, fine - icosphere_sag - 1e-12);  // the bound holds the true value
    EXPECT_NEAR(f.quad_fan_deviation, fan_deviation, 1e-15);

    // Surface -> mesh against libopt's distance from 20,000 points spread over the unit sphere
    // (a Fibonacci lattice) to the mesh's boundary triangulated 32 x 32 per quad (its own error
    // is below fan_deviation / 64).
    std::vector<Vec3> fine_points;
    Triangles fine_triangles;
    const int n = 32;
    for (const auto& [p0, p1, p2, p3] : quads) {
        const auto base = static_cast<std::int32_t>(fine_points.size());
        for (int j = 0; j <= n; ++j)
            for (int i = 0; i <= n; ++i) {
                const double s = static_cast<double>(i) / n, t = static_cast<double>(j) / n;
                fine_points.push_back((1 - s) * (1 - t) * p0 + s * (1 - t) * p1 + s * t * p2 + (1 - s) * t * p3);
            }
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i) {
                const std::int32_t a = base + j * (n + 1) + i;
                fine_triangles.push_back({a, a + 1, a + n + 2});
                fine_triangles.push_back({a, a + n + 2, a + n + 1});
            }
    }
    const TriangleSurface fine_boundary = make_surface(std::move(fine_points), std::move(fine_triangles));
    double lattice = 0;
    const int lattice_points = 20000;
    const double golden_angle = std::numbers::pi * (3 - std::sqrt(5.0));
    for (int i = 0; i < lattice_points; ++i) {
        const double z = 1 - (2 * i + 1.0) / lattice_points, r = std::sqrt(1 - z * z);
        const Vec3 x{r * std::cos(i * golden_angle), r * std::sin(i * golden_angle), z};
        lattice = std::max(lattice, fine_boundary.closest(x).distance);
    }
    // The code samples the icosphere (within icosphere_sag of the sphere) against the four-triangle
    // fans. The largest gaps are above the quads' centres, which the fans interpolate exactly, and
    // are smooth maxima, so the lattice and the code's samples (both much finer than the quads) find
    // them to well within 1 %.
    EXPECT_NEAR(f.surface_to_mesh, lattice, icosphere_sag + 0.01 * lattice);
    EXPECT_GE(f.surface_to_mesh_bound, lattice - icosphere_sag);
    EXPECT_EQ(f.hausdorff, std::max(f.mesh_to_surface, f.surface_to_mesh));
    EXPECT_EQ(f.hausdorff_bound, std::max(f.mesh_to_surface_bound, f.surface_to_mesh_bound));
    EXPECT_GE(f.surface_to_mesh_bound, f.surface_to_mesh + f.quad_fan_deviation);
    // The icosphere's box lies in [-1, 1]^3 and holds the ball of radius 1 - icosphere_sag.
    EXPECT_LE(f.diagonal, 2 * std::sqrt(3.0) + 1e-12);
    EXPECT_GE(f.diagonal, 2 * std::sqrt(3.0) * (1 - icosphere_sag));
    // Area-weighted means are below the maxima and positive.
    EXPECT_GT(f.mean_mesh_to_surface, 0.0);
    EXPECT_LT(f.mean_mesh_to_surface, f.mesh_to_surface);
    EXPECT_GT(f.mean_surface_to_mesh, 0.0);
    EXPECT_LT(f.mean_surface_to_mesh, f.surface_to_mesh);
}

TEST(SurfaceFidelity, ThreadCountDoesNotChangeTheResult) {
    HexMesh mesh = cases::ball_mapped_grid(6, 0.0);
    cases::TriangleArrays sphere = cases::icosphere(3, 1.0);
    const TriangleSurface surface = make_surface(sphere.points, sphere.triangles);
    SurfaceFidelityOptions one;
    one.threads = 1;
    const SurfaceFidelity a = measure_surface_fidelity(mesh, {}, surface, one);
    const SurfaceFidelity b = measure_surface_fidelity(mesh, {}, surface);
    EXPECT_EQ(a.hausdorff, b.hausdorff);
    EXPECT_EQ(a.hausdorff_bound, b.hausdorff_bound);
    EXPECT_EQ(a.mean_mesh_to_surface, b.mean_mesh_to_surface);
    EXPECT_EQ(a.mean_surface_to_mesh, b.mean_surface_to_mesh);
    EXPECT_EQ(a.mesh_to_surface_at, b.mesh_to_surface_at);
}

TEST(SurfaceFidelity, RefusesBadInput) {
    HexMesh mesh = make_grid(2, 2, 2);
    const TriangleSurface surface = box_surface({0, 0, 0}, {1, 1, 1});
    SurfaceFidelityOptions negative;
    negative.samples_per_edge = -1;
    EXPECT_THROW(measure_surface_fidelity(mesh, {}, surface, negative), std::invalid_argument);
    mesh.delete_cell(Cell(3));
    const std::vector<Cell> deleted{Cell(3)};
    EXPECT_THROW(measure_surface_fidelity(mesh, deleted, surface), std::invalid_argument);
    HexMesh moved = make_grid(1, 1, 1);
    moved.set_position(Vertex(0), {std::nan(""), 0, 0});
    EXPECT_THROW(measure_surface_fidelity(moved, {}, surface), std::invalid_argument);
    HexMesh empty;
    EXPECT_THROW(measure_surface_fidelity(empty, {}, surface), std::invalid_argument);
}

}  // namespace
}  // namespace hexsheet
