#include "surface_coverage.h"

#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>

namespace hexsheet::opt_detail {
namespace {

// Barycentric weights of p (a point of triangle abc, or near it) in abc, clamped to the triangle.
std::array<double, 3> barycentric(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
    const Vec3 e0 = b - a, e1 = c - a, d = p - a;
    const double d00 = dot(e0, e0), d01 = dot(e0, e1), d11 = dot(e1, e1), d20 = dot(d, e0), d21 = dot(d, e1);
    const double den = d00 * d11 - d01 * d01;
    if (!(std::abs(den) > 0.0)) return {1.0, 0.0, 0.0};
    double v = (d11 * d20 - d01 * d21) / den, w = (d00 * d21 - d01 * d20) / den;
    v = std::clamp(v, 0.0, 1.0);
    w = std::clamp(w, 0.0, 1.0 - v);
    return {1.0 - v - w, v, w};
}

}  // namespace

SurfaceSamples surface_samples(const TriangleSurface& surface, double spacing) {
    const auto sp = surface.points();
    const auto st = surface.triangles();
    auto point = [&](std::int32_t k) { return sp[static_cast<std::size_t>(k)]; };

    // The triangles' sides longer than the spacing, sorted by their two vertices: an edge's sides
    // are neighbours, and an edge of exactly two whose normals bend by more than
    // sharp_edge_degrees is a sharp edge to sample.
    struct Side {
        std::array<std::int32_t, 2> vertices;
        std::size_t triangle;
    };
    std::vector<Side> sides;
    if (spacing > 0.0 && std::isfinite(spacing)) {
        sides.reserve(3 * st.size());
        for (std::size_t t = 0; t < st.size(); ++t)
            for (int k = 0; k < 3; ++k) {
                const std::int32_t a = st[t][static_cast<std::size_t>(k)], b = st[t][static_cast<std::size_t>((k + 1) % 3)];
                if (length(point(b) - point(a)) > spacing) sides.push_back({{std::min(a, b), std::max(a, b)}, t});
            }
        std::sort(sides.begin(), sides.end(), [](const Side& x, const Side& y) {
            return x.vertices != y.vertices ? x.vertices < y.vertices : x.triangle < y.triangle;
        });
    }
    auto unit_normal = [&](std::size_t t) {
        const Vec3 n = cross(point(st[t][1]) - point(st[t][0]), point(st[t][2]) - point(st[t][0]));
        const double len = length(n);
        return len > 0.0 ? n / len : Vec3{};
    };
    const double cos_sharp = std::cos(sharp_edge_degrees * std::numbers::pi / 180.0);
    struct SharpEdge {
        std::array<std::int32_t, 2> vertices;
        std::array<std::size_t, 2> triangles;
        Vec3 bisector;  // unit
    };
    std::vector<SharpEdge> sharp;
    std::vector<std::int32_t> sharp_sides(st.size(), 0);
    for (std::size_t i = 0; i + 1 < sides.size(); ++i) {
        const Side& x = sides[i];
        const Side& y = sides[i + 1];
        if (x.vertices != y.vertices || (i + 2 < sides.size() && sides[i + 2].vertices == x.vertices)) continue;  // manifold edges only
        if (i > 0 && sides[i - 1].vertices == x.vertices) continue;
        const Vec3 nx = unit_normal(x.triangle), ny = unit_normal(y.triangle);
        if (length(nx) == 0.0 || length(ny) == 0.0 || !(dot(nx, ny) < cos_sharp)) continue;
        // Two triangles folded (nearly) flat onto each other, or wound against each other, have
        // no bisector to face along: left out, their centres keeping their shares.
        const Vec3 bisector = nx + ny;
        if (!(length(bisector) > 1e-6)) continue;
        sharp.push_back({x.vertices, {x.triangle, y.triangle}, bisector / length(bisector)});
        ++sharp_sides[x.triangle];
        ++sharp_sides[y.triangle];
    }

    SurfaceSamples out;
    std::vector<Vec3> vertex_normal(sp.size());
    std::vector<double> vertex_area(sp.size(), 0.0);
    out.points.reserve(sp.size() + st.size());
    for (std::size_t t = 0; t < st.size(); ++t) {
        const auto& tri = st[t];
        const Vec3 n = cross(point(tri[1]) - point(tri[0]), point(tri[2]) - point(tri[0]));  // twice the area
        const double area = 0.5 * length(n);
        if (!(area > 0.0)) continue;
        for (std::int32_t k : tri) {
            vertex_normal[static_cast<std::size_t>(k)] = vertex_normal[static_cast<std::size_t>(k)] + n;
            vertex_area[static_cast<std::size_t>(k)] += area / 6.0;
        }
        // The centre keeps half the area less a sixth for each sharp edge sampled along (nothing,
        // and no sample, where all three are).
        if (sharp_sides[t] == 3) continue;
        out.points.push_back((point(tri[0]) + point(tri[1]) + point(tri[2])) / 3.0);
        out.normals.push_back(n / (2.0 * area));
        out.areas.push_back(area * (0.5 - static_cast<double>(sharp_sides[t]) / 6.0));
    }
    for (std::size_t i = 0; i < sp.size(); ++i) {
        const double len = length(vertex_normal[i]);
        if (!(vertex_area[i] > 0.0) || !(len > 0.0)) continue;
        out.points.push_back(sp[i]);
        out.normals.push_back(vertex_normal[i] / len);
        out.areas.push_back(vertex_area[i]);
    }
    // Along a sharp edge, points a spacing apart or less facing out along its bisector (as a
    // corner's vertex faces out along its triangles' mean), sharing a sixth of each triangle's area.
    for (const SharpEdge& e : sharp) {
        const Vec3 p0 = point(e.vertices[0]), p1 = point(e.vertices[1]);
        const double parts = std::min(std::ceil(length(p1 - p0) / spacing), 1e4);
        double area = 0.0;
        for (std::size_t t : e.triangles)
            area += 0.5 * length(cross(point(st[t][1]) - point(st[t][0]), point(st[t][2]) - point(st[t][0]))) / 6.0;
        for (double k = 1.0; k < parts; k += 1.0) {
            out.points.push_back(p0 + (p1 - p0) * (k / parts));
            out.normals.push_back(e.bisector);
            out.areas.push_back(area / (parts - 1.0));
        }
    }
    return out;
}

std::vector<PlaneTie> coverage_ties(const HexMesh& mesh, const VertexConstraints& constraints, double reach, int threads) {
    if (!constraints.surface()) return {};
    return coverage_ties(mesh, constraints, surface_samples(*constraints.surface(), 0.0), reach, threads);
}

std::vector<PlaneTie> coverage_ties(const HexMesh& mesh, const VertexConstraints& constraints, const SurfaceSamples& samples, double reach,
                                    int threads) {
    const auto& quads = constraints.coverage_quads();
    if (quads.empty() || constraints.coverage_weight() <= 0.0) return {};

    // The quads as triangles over the mesh's vertex slots.
    std::vector<Vec3> points(mesh.vertex_slots());
    for (Vertex v : mesh.vertices()) points[static_cast<std::size_t>(v.idx())] = mesh.position(v);
    std::vector<std::array<std::int32_t, 3>> triangles;
    triangles.reserve(2 * quads.size());
    for (const auto& q : quads) {
        triangles.push_back({q[0].idx(), q[1].idx(), q[2].idx()});
        triangles.push_back({q[0].idx(), q[2].idx(), q[3].idx()});
    }
    auto faces = TriangleSurface::from_triangles(points, triangles);
    if (!faces) return {};
    const std::vector<Vec3>& sample_point = samples.points;
    const std::vector<Vec3>& sample_normal = samples.normals;
    const std::vector<double>& sample_area = samples.areas;

    std::unique_ptr<tbb::global_control> limit;
    if (threads > 0)
        limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
    std::vector<PlaneTie> ties(sample_point.size());
    std::vector<std::uint8_t> keep(sample_point.size(), 0);
    tbb::parallel_for(std::size_t{0}, sample_point.size(), [&](std::size_t i) {
        const SurfacePoint q = faces->closest(sample_point[i]);
        if (q.triangle < 0 || !(q.distance <= reach) || !(dot(q.normal, sample_normal[i]) > 0.0)) return;
        const auto& t = triangles[static_cast<std::size_t>(q.triangle)];
        // A vertex let off the surface (free) is not pulled back to it: it was freed to untangle.
        for (std::int32_t slot : t)
            if (constraints.role(Vertex(slot)) == VertexRole::free && !constraints.keeps_covering(Vertex(slot))) return;
        PlaneTie& tie = ties[i];
        tie.slots = t;
        tie.weights = barycentric(q.point, points[static_cast<std::size_t>(t[0])], points[static_cast<std::size_t>(t[1])],
                                  points[static_cast<std::size_t>(t[2])]);
        tie.point = sample_point[i];
        tie.normal = sample_normal[i];
        tie.area = sample_area[i];
        // Judged by the normal of the quad's triangle. The sample's own normal is the other
        // choice (where the closest point lies on an edge of the quads at a sharp tip, the
        // triangle's normal can face away from the sample): measured, it left bull with 5
        // inverted hexes at 30k (docs/benchmarks.md).
        tie.outside = dot(q.normal, sample_point[i] - q.point) > 0.0;
        keep[i] = 1;
    });
    std::size_t n = 0;
    for (std::size_t i = 0; i < ties.size(); ++i)
        if (keep[i]) ties[n++] = ties[i];
    ties.resize(n);

    // A vertex let off the surface but kept covering: the sample ties pull only the points of its
    // quads closest to the samples, so its corner could bulge off the surface unseen (the other
    // side of the Hausdorff distance). It is tied too, to its own closest point of the surface,
    // with a quarter of its quads' areas, if that point lies within `reach` and faces the way its
    // quads do (in a thin part, not the other side's).
    if (const TriangleSurface* surface = constraints.surface()) {
        std::vector<double> loose_area(mesh.vertex_slots(), 0.0);
        std::vector<Vec3> loose_normal(mesh.vertex_slots());
        for (const auto& q : quads) {
            const Vec3 p0 = points[static_cast<std::size_t>(q[0].idx())], p1 = points[static_cast<std::size_t>(q[1].idx())],
                       p2 = points[static_cast<std::size_t>(q[2].idx())], p3 = points[static_cast<std::size_t>(q[3].idx())];
            const Vec3 n = cross(p2 - p0, p3 - p1);  // twice the area, along the quad's outward normal
            for (Vertex v : q)
                if (constraints.role(v) == VertexRole::free && constraints.keeps_covering(v)) {
                    const std::size_t k = static_cast<std::size_t>(v.idx());
                    loose_area[k] += 0.125 * length(n);
                    loose_normal[k] = loose_normal[k] + n;
                }
        }
        for (std::size_t slot = 0; slot < loose_area.size(); ++slot) {
            if (!(loose_area[slot] > 0.0)) continue;
            const SurfacePoint c = surface->closest(points[slot]);
            if (c.triangle < 0 || !(c.distance <= reach) || !(dot(c.normal, loose_normal[slot]) > 0.0)) continue;
            PlaneTie tie;
            tie.slots = {static_cast<std::int32_t>(slot), static_cast<std::int32_t>(slot), static_cast<std::int32_t>(slot)};
            tie.weights = {1.0, 0.0, 0.0};
            tie.point = c.point;
            tie.normal = c.normal;
            tie.area = loose_area[slot];
            ties.push_back(tie);
        }
    }
    return ties;
}

}  // namespace hexsheet::opt_detail
