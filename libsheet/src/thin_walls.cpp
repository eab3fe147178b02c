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
    // Only hexes outside the set are moved (a flag on one inside means nothing to do).
    for (Cell c : mesh.cells())
        if (in_set[static_cast<std::size_t>(c.idx())]) walls.in_wall[static_cast<std::size_t>(c.idx())] = 0;
    const detail::GroupMoves moves = detail::move_groups(mesh, in_set, walls.in_wall, 1, [&](const detail::SetTopology& now, const detail::SetTopology& next) {
        return next.handles() <= std::max(now.handles(), max_handles);
    });
    // The flags of the groups left outside are cleared.
    for (Cell c : mesh.cells())
        if (!in_set[static_cast<std::size_t>(c.idx())]) walls.in_wall[static_cast<std::size_t>(c.idx())] = 0;
    walls.count = moves.hexes;
    return WallFilling{moves.groups, moves.moved, moves.hexes};
}

}  // namespace hexsheet
