#include "hexsheet/sheet/thin_walls.h"

#include <tbb/global_control.h>

#include <algorithm>
#include <memory>

#include "hex_set_topology.h"
#include "thin_probe.h"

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
    // Samples a third of a cell apart, so that every hex a wall's middle crosses over more than a
    // sliver of its width holds a middle; each looks inwards for the wall's other side.
    const std::vector<Vec3> middles =
        detail::middles_across(surface, h / 3.0, max_width * h, -1.0, [](const Vec3&, const Vec3&, const SurfacePoint&) { return true; });
    const std::vector<double> w = winding.at(middles, threads);
    out.count = detail::flag_holding(locator, middles, [&](std::size_t i) { return w[i] > 0.5; }, out.in_wall);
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
