#include "hexsheet/sheet/thin_walls.h"

#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <memory>

#include "cell_locator.h"
#include "hex_set_topology.h"

namespace hexsheet {

WallCells find_wall_cells(const HexMesh& mesh, const std::vector<std::uint8_t>& in_set, const TriangleSurface& surface, const WindingNumber& winding,
                          double max_width, int threads) {
    WallCells out;
    out.in_wall.assign(mesh.cell_slots(), 0);
    const detail::CellLocator locator(mesh, in_set, false);
    if (locator.empty() || !(max_width > 0.0)) return out;
    const double h = locator.size();
    std::unique_ptr<tbb::global_control> limit;
    if (threads > 0) limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
    const auto points = surface.points();
    const auto triangles = surface.triangles();
    std::vector<std::vector<Vec3>> middles(triangles.size());
    const double probe_max = max_width * h;
    tbb::parallel_for(std::size_t{0}, triangles.size(), [&](std::size_t t) {
        const auto& tri = triangles[t];
        const Vec3 a = points[static_cast<std::size_t>(tri[0])], b = points[static_cast<std::size_t>(tri[1])], c = points[static_cast<std::size_t>(tri[2])];
        const Vec3 n = cross(b - a, c - a);
        const double area2 = length(n);
        if (!(area2 > 0.0)) return;
        const Vec3 normal = n / area2;
        // A third of a cell apart, so that every hex a wall's middle crosses over more than a
        // sliver of its width holds a middle.
        detail::for_each_triangle_sample(a, b, c, h / 3.0, [&](const Vec3& s) {
            // As find_gap_cells, inwards: the farthest probe first; a nearer one at d can find
            // the other side only within 0.9 d of itself, inside the farthest probe's empty ball
            // when its distance r >= probe_max - 0.1 d.
            const SurfacePoint farthest = surface.closest(s - normal * probe_max);
            for (double d = 0.125 * probe_max; d <= probe_max * (1.0 + 1e-12); d *= 2.0) {
                const bool last = d >= probe_max * (1.0 - 1e-12);
                if (!last && farthest.distance >= probe_max - 0.1 * d) continue;
                const SurfacePoint other = last ? farthest : surface.closest(s - normal * d);
                if (!(other.distance < 0.9 * d) || !(dot(other.normal, normal) < -0.8)) continue;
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
        if (!(w[q] > 0.5)) continue;
        locator.for_each_holding(queries[q], [&](Cell cell) {
            std::uint8_t& flag = out.in_wall[static_cast<std::size_t>(cell.idx())];
            out.count += !flag;
            flag = 1;
        });
    }
    return out;
}

WallFilling fill_walls(const HexMesh& mesh, std::vector<std::uint8_t>& in_set, WallCells& walls, long max_handles) {
    WallFilling out;
    // Only hexes outside the set are moved (a flag on one inside means nothing to do).
    for (Cell c : mesh.cells())
        if (in_set[static_cast<std::size_t>(c.idx())]) walls.in_wall[static_cast<std::size_t>(c.idx())] = 0;
    std::vector<std::vector<Cell>> groups = detail::node_connected_groups(mesh, walls.in_wall);
    out.groups = groups.size();
    std::stable_sort(groups.begin(), groups.end(), [](const auto& a, const auto& b) { return a.size() > b.size(); });
    detail::SetTopology now = detail::set_topology(mesh, in_set);
    for (const std::vector<Cell>& group : groups) {
        for (Cell c : group) in_set[static_cast<std::size_t>(c.idx())] = 1;
        const detail::SetTopology next = detail::set_topology(mesh, in_set);
        if (next.handles() <= std::max(now.handles(), max_handles)) {
            now = next;
            ++out.filled_groups;
            out.hexes += group.size();
        } else {
            for (Cell c : group) {
                in_set[static_cast<std::size_t>(c.idx())] = 0;
                walls.in_wall[static_cast<std::size_t>(c.idx())] = 0;
            }
        }
    }
    walls.count = out.hexes;
    return out;
}

}  // namespace hexsheet
