#include "hexsheet/sheet/thin_gaps.h"

#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <array>
#include <map>

namespace hexsheet {

GapCells find_gap_cells(const HexMesh& mesh, const std::vector<std::uint8_t>& in_set, const TriangleSurface& surface, const WindingNumber& winding,
                        double max_width, double solid_cells, int threads) {
    GapCells out;
    out.in_gap.assign(mesh.cell_slots(), 0);
    // The hexes of the set, bucketed by centre in cubes of their largest extent.
    struct Box {
        Vec3 lo, hi;
        Cell cell;
    };
    std::vector<Box> boxes;
    double h = 0.0;
    for (Cell c : mesh.cells()) {
        if (!in_set[static_cast<std::size_t>(c.idx())]) continue;
        const auto points = mesh.cell_points(c);
        Box b{points[0], points[0], c};
        for (const Vec3& p : points) {
            b.lo = {std::min(b.lo.x, p.x), std::min(b.lo.y, p.y), std::min(b.lo.z, p.z)};
            b.hi = {std::max(b.hi.x, p.x), std::max(b.hi.y, p.y), std::max(b.hi.z, p.z)};
        }
        const Vec3 e = b.hi - b.lo;
        h = std::max({h, e.x, e.y, e.z});
        boxes.push_back(b);
    }
    if (boxes.empty() || !(h > 0.0)) return out;
    auto key = [&](const Vec3& p) {
        return std::array<std::int64_t, 3>{static_cast<std::int64_t>(std::floor(p.x / h)), static_cast<std::int64_t>(std::floor(p.y / h)),
                                            static_cast<std::int64_t>(std::floor(p.z / h))};
    };
    std::map<std::array<std::int64_t, 3>, std::vector<std::uint32_t>> buckets;
    for (std::uint32_t b = 0; b < boxes.size(); ++b) buckets[key((boxes[b].lo + boxes[b].hi) * 0.5)].push_back(b);
    std::unique_ptr<tbb::global_control> limit;
    if (threads > 0) limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
    // Samples of the surface (triangle centres, more on triangles larger than half a cell), each
    // looking across its outward normal for a wall facing back; the middle between the two walls.
    const auto points = surface.points();
    const auto triangles = surface.triangles();
    std::vector<std::vector<Vec3>> middles(triangles.size());
    const double probe_max = max_width * h;
    // Whether the solid below a wall is thinner than `solid_cells` cells: a point below it at
    // that depth, a half or a quarter of it lies nearer than 0.9 of its depth to a part of the
    // surface facing another way. Opening the gap there would take away the hexes of a part too
    // thin to keep without them (the fingers of a hand, the tines of an antler).
    auto thin_below = [&](const Vec3& p, const Vec3& n) {
        for (double d = solid_cells * h; d > 0.2 * solid_cells * h; d *= 0.5) {
            const SurfacePoint other = surface.closest(p - n * d);
            if (other.distance < 0.9 * d && dot(other.normal, n) < 0.0) return true;
        }
        return false;
    };
    tbb::parallel_for(std::size_t{0}, triangles.size(), [&](std::size_t t) {
        const auto& tri = triangles[t];
        const Vec3 a = points[static_cast<std::size_t>(tri[0])], b = points[static_cast<std::size_t>(tri[1])], c = points[static_cast<std::size_t>(tri[2])];
        const Vec3 n = cross(b - a, c - a);
        const double area2 = length(n);
        if (!(area2 > 0.0)) return;
        const Vec3 normal = n / area2;
        const double longest = std::max({length(b - a), length(c - b), length(a - c)});
        const int k = std::clamp(static_cast<int>(std::ceil(longest / (0.5 * h))), 1, 64);
        for (int i = 0; i < k; ++i)
            for (int j = 0; i + j < k; ++j) {
                const double u = (i + 1.0 / 3.0) / k, v = (j + 1.0 / 3.0) / k;
                const Vec3 s = a + (b - a) * u + (c - a) * v;
                // The farthest probe first: no part of the surface lies within its distance r of
                // it, and a nearer probe at d finds a wall only within 0.9 d of itself, a ball
                // inside that empty one when r >= probe_max - 0.1 d (what a flat or convex
                // stretch gives: r = probe_max). Such probes are not made; the result is the same.
                const SurfacePoint farthest = surface.closest(s + normal * probe_max);
                for (double d = 0.125 * probe_max; d <= probe_max * (1.0 + 1e-12); d *= 2.0) {
                    const bool last = d >= probe_max * (1.0 - 1e-12);
                    if (!last && farthest.distance >= probe_max - 0.1 * d) continue;
                    const SurfacePoint other = last ? farthest : surface.closest(s + normal * d);
                    if (!(other.distance < 0.9 * d) || !(dot(other.normal, normal) < -0.8)) continue;
                    if (thin_below(s, normal) || thin_below(other.point, other.normal)) break;
                    middles[t].push_back((s + other.point) * 0.5);
                    break;
                }
            }
    });
    std::vector<Vec3> queries;
    for (const auto& m : middles) queries.insert(queries.end(), m.begin(), m.end());
    middles = {};
    const std::vector<double> w = winding.at(queries, threads);
    for (std::size_t q = 0; q < queries.size(); ++q) {
        if (!(w[q] < 0.5)) continue;
        const Vec3& m = queries[q];
        const auto k = key(m);
        for (std::int64_t dz = -1; dz <= 1; ++dz)
            for (std::int64_t dy = -1; dy <= 1; ++dy)
                for (std::int64_t dx = -1; dx <= 1; ++dx) {
                    const auto it = buckets.find({k[0] + dx, k[1] + dy, k[2] + dz});
                    if (it == buckets.end()) continue;
                    for (std::uint32_t b : it->second) {
                        const Box& box = boxes[b];
                        if (!(m.x >= box.lo.x && m.x < box.hi.x && m.y >= box.lo.y && m.y < box.hi.y && m.z >= box.lo.z && m.z < box.hi.z)) continue;
                        std::uint8_t& flag = out.in_gap[static_cast<std::size_t>(box.cell.idx())];
                        out.count += !flag;
                        flag = 1;
                    }
                }
    }
    return out;
}

namespace {

// Euler characteristic and parts (components through shared nodes) of the union of the closed
// hexes where `in` is set.
struct SetTopology {
    long euler = 0;
    long parts = 0;
    long handles() const { return parts - euler; }
};

SetTopology set_topology(const HexMesh& mesh, const std::vector<std::uint8_t>& in) {
    std::vector<std::uint8_t> vertex(mesh.vertex_slots(), 0), edge(mesh.edge_slots(), 0), face(mesh.face_slots(), 0);
    std::vector<std::int32_t> parent(mesh.cell_slots(), -1);
    auto find = [&](std::int32_t c) {
        while (parent[static_cast<std::size_t>(c)] != c) c = parent[static_cast<std::size_t>(c)] = parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(c)])];
        return c;
    };
    SetTopology t;
    for (Cell c : mesh.cells()) {
        if (!in[static_cast<std::size_t>(c.idx())]) continue;
        parent[static_cast<std::size_t>(c.idx())] = c.idx();
        ++t.parts;
        --t.euler;
        for (Vertex v : mesh.cell_vertices(c)) t.euler += !vertex[static_cast<std::size_t>(v.idx())]++ ? 1 : 0;
        for (Edge e : mesh.cell_edges(c)) t.euler -= !edge[static_cast<std::size_t>(e.idx())]++ ? 1 : 0;
        for (Face f : mesh.cell_faces(c)) t.euler += !face[static_cast<std::size_t>(f.idx())]++ ? 1 : 0;
    }
    for (Vertex v : mesh.vertices()) {
        std::int32_t root = -1;
        for (Cell c : mesh.vertex_cells(v)) {
            if (!in[static_cast<std::size_t>(c.idx())]) continue;
            const std::int32_t r = find(c.idx());
            if (root < 0) {
                root = r;
            } else if (r != root) {
                parent[static_cast<std::size_t>(r)] = root;
                --t.parts;
            }
        }
    }
    return t;
}

}  // namespace

GapOpening open_gaps(const HexMesh& mesh, std::vector<std::uint8_t>& in_set, const GapCells& gaps, long max_handles) {
    GapOpening out;
    // The groups: gap hexes connected through shared nodes.
    std::vector<std::vector<Cell>> groups;
    std::vector<std::uint8_t> seen(mesh.cell_slots(), 0);
    for (Cell seed : mesh.cells()) {
        if (!gaps.in_gap[static_cast<std::size_t>(seed.idx())] || seen[static_cast<std::size_t>(seed.idx())]) continue;
        std::vector<Cell> group{seed};
        seen[static_cast<std::size_t>(seed.idx())] = 1;
        for (std::size_t i = 0; i < group.size(); ++i)
            for (Vertex v : mesh.cell_vertices(group[i]))
                for (Cell n : mesh.vertex_cells(v)) {
                    if (!gaps.in_gap[static_cast<std::size_t>(n.idx())] || seen[static_cast<std::size_t>(n.idx())]) continue;
                    seen[static_cast<std::size_t>(n.idx())] = 1;
                    group.push_back(n);
                }
        groups.push_back(std::move(group));
    }
    out.groups = groups.size();
    std::stable_sort(groups.begin(), groups.end(), [](const auto& a, const auto& b) { return a.size() > b.size(); });
    SetTopology now = set_topology(mesh, in_set);
    for (const std::vector<Cell>& group : groups) {
        for (Cell c : group) in_set[static_cast<std::size_t>(c.idx())] = 0;
        const SetTopology next = set_topology(mesh, in_set);
        if (next.parts <= now.parts && next.handles() <= std::max(now.handles(), max_handles)) {
            now = next;
            ++out.opened_groups;
            out.hexes += group.size();
        } else {
            for (Cell c : group) in_set[static_cast<std::size_t>(c.idx())] = 1;
        }
    }
    return out;
}

}  // namespace hexsheet
