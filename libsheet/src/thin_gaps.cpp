#include "hexsheet/sheet/thin_gaps.h"

#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <memory>

#include "cell_locator.h"
#include "hex_set_topology.h"

namespace hexsheet {

GapCells find_gap_cells(const HexMesh& mesh, const std::vector<std::uint8_t>& in_set, const TriangleSurface& surface, const WindingNumber& winding,
                        double max_width, double solid_cells, int threads) {
    GapCells out;
    out.in_gap.assign(mesh.cell_slots(), 0);
    const detail::CellLocator locator(mesh, in_set, true);
    if (locator.empty()) return out;
    const double h = locator.size();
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
        detail::for_each_triangle_sample(a, b, c, 0.5 * h, [&](const Vec3& s) {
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
        });
    });
    std::vector<Vec3> queries;
    for (const auto& m : middles) queries.insert(queries.end(), m.begin(), m.end());
    middles = {};
    const std::vector<double> w = winding.at(queries, threads);
    for (std::size_t q = 0; q < queries.size(); ++q) {
        if (!(w[q] < 0.5)) continue;
        locator.for_each_holding(queries[q], [&](Cell cell) {
            std::uint8_t& flag = out.in_gap[static_cast<std::size_t>(cell.idx())];
            out.count += !flag;
            flag = 1;
        });
    }
    return out;
}

GapOpening open_gaps(const HexMesh& mesh, std::vector<std::uint8_t>& in_set, const GapCells& gaps, long max_handles) {
    GapOpening out;
    std::vector<std::vector<Cell>> groups = detail::node_connected_groups(mesh, gaps.in_gap);
    out.groups = groups.size();
    std::stable_sort(groups.begin(), groups.end(), [](const auto& a, const auto& b) { return a.size() > b.size(); });
    detail::SetTopology now = detail::set_topology(mesh, in_set);
    for (const std::vector<Cell>& group : groups) {
        for (Cell c : group) in_set[static_cast<std::size_t>(c.idx())] = 0;
        const detail::SetTopology next = detail::set_topology(mesh, in_set);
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
