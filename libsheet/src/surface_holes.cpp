#include "hexsheet/sheet/surface_holes.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "weld_points.h"

namespace hexsheet {
namespace {

using Triangle = std::array<std::int32_t, 3>;

std::uint32_t find_root(std::vector<std::uint32_t>& parent, std::uint32_t x) {
    while (parent[x] != x) {
        parent[x] = parent[parent[x]];
        x = parent[x];
    }
    return x;
}

// Distance from p to the segment a-b.
double distance_to_segment(const Vec3& p, const Vec3& a, const Vec3& b) {
    const Vec3 ab = b - a;
    const double ll = dot(ab, ab);
    const double t = ll > 0.0 ? std::clamp(dot(p - a, ab) / ll, 0.0, 1.0) : 0.0;
    return length(p - (a + t * ab));
}

}  // namespace

double SurfaceHole::width() const { return hexsheet::length(box_max - box_min); }

SurfaceHoles find_surface_holes(std::span<const Vec3> points, std::span<const Triangle> triangles) {
    std::size_t coincident = 0;
    const std::vector<std::int32_t> weld = detail::weld_map(points, coincident);
    std::vector<Triangle> welded(triangles.begin(), triangles.end());
    for (Triangle& t : welded)
        for (std::int32_t& v : t) v = weld[static_cast<std::size_t>(v)];
    // An edge with one side is a boundary edge.
    const std::vector<detail::EdgeSide> sides = detail::edge_sides(welded);

    SurfaceHoles out;
    out.edge_hole.assign(triangles.size(), {-1, -1, -1});
    out.corner_hole.assign(triangles.size(), {-1, -1, -1});
    std::vector<std::uint32_t> parent(points.size());
    std::iota(parent.begin(), parent.end(), std::uint32_t{0});
    std::vector<const detail::EdgeSide*> boundary;
    for (std::size_t begin = 0, end = 0; begin < sides.size(); begin = end) {
        end = begin + 1;
        while (end < sides.size() && sides[end].key == sides[begin].key) ++end;
        if (end - begin != 1) continue;
        boundary.push_back(&sides[begin]);
        const auto [a, b] = detail::edge_vertices(sides[begin].key);
        const std::uint32_t ra = find_root(parent, static_cast<std::uint32_t>(a)), rb = find_root(parent, static_cast<std::uint32_t>(b));
        if (ra != rb) parent[std::max(ra, rb)] = std::min(ra, rb);
    }
    if (boundary.empty()) return out;

    constexpr double inf = std::numeric_limits<double>::infinity();
    std::vector<std::int32_t> hole_of_root(points.size(), -1);
    std::vector<std::int32_t> hole_of_vertex(points.size(), -1);
    for (const detail::EdgeSide* s : boundary) {
        const auto [ea, eb] = detail::edge_vertices(s->key);
        const auto a = static_cast<std::uint32_t>(ea), b = static_cast<std::uint32_t>(eb);
        const std::uint32_t root = find_root(parent, a);
        std::int32_t& h = hole_of_root[root];
        if (h < 0) {
            h = static_cast<std::int32_t>(out.holes.size());
            out.holes.push_back(SurfaceHole{0, 0.0, Vec3{inf, inf, inf}, Vec3{-inf, -inf, -inf}});
        }
        SurfaceHole& hole = out.holes[static_cast<std::size_t>(h)];
        ++hole.edges;
        hole.length += length(points[b] - points[a]);
        for (std::uint32_t v : {a, b}) {
            for (int k = 0; k < 3; ++k) {
                hole.box_min[k] = std::min(hole.box_min[k], points[v][k]);
                hole.box_max[k] = std::max(hole.box_max[k], points[v][k]);
            }
            hole_of_vertex[v] = h;
        }
        out.edge_hole[s->triangle][s->edge] = h;
    }
    for (std::size_t t = 0; t < triangles.size(); ++t)
        for (int i = 0; i < 3; ++i) out.corner_hole[t][static_cast<std::size_t>(i)] = hole_of_vertex[static_cast<std::size_t>(welded[t][static_cast<std::size_t>(i)])];
    return out;
}

std::int32_t SurfaceHoles::hole_at(const SurfacePoint& q, std::span<const Vec3> points, std::span<const Triangle> triangles) const {
    if (holes.empty() || q.triangle < 0 || static_cast<std::size_t>(q.triangle) >= triangles.size()) return -1;
    const auto t = static_cast<std::size_t>(q.triangle);
    const Triangle& tri = triangles[t];
    for (std::size_t i = 0; i < 3; ++i) {
        const Vec3& a = points[static_cast<std::size_t>(tri[i])];
        const Vec3& b = points[static_cast<std::size_t>(tri[(i + 1) % 3])];
        const double tolerance = 1e-6 * length(b - a);
        if (edge_hole[t][i] >= 0 && distance_to_segment(q.point, a, b) <= tolerance) return edge_hole[t][i];
        if (corner_hole[t][i] >= 0 && length(q.point - a) <= tolerance) return corner_hole[t][i];
    }
    return -1;
}

}  // namespace hexsheet
