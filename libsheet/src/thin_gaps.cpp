#include "hexsheet/sheet/thin_gaps.h"

#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <memory>

#include "hex_set_topology.h"
#include "thin_probe.h"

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
    // Samples of the surface (triangle centres, more on triangles larger than half a cell), each
    // looking across its outward normal for a wall facing back; the middle between the two walls.
    const std::vector<Vec3> middles = detail::middles_across(surface, 0.5 * h, probe_max, 1.0, [&](const Vec3& s, const Vec3& normal, const SurfacePoint& other) {
        return !thin_below(s, normal) && !thin_below(other.point, other.normal);
    });
    const std::vector<double> w = winding.at(middles, threads);
    out.count = detail::flag_holding(locator, middles, [&](std::size_t i) { return w[i] < 0.5; }, out.in_gap);
    return out;
}

GapOpening open_gaps(const HexMesh& mesh, std::vector<std::uint8_t>& in_set, const GapCells& gaps, long max_handles) {
    const detail::GroupMoves moves = detail::move_groups(mesh, in_set, gaps.in_gap, 0, [&](const detail::SetTopology& now, const detail::SetTopology& next) {
        return next.parts <= now.parts && next.handles() <= std::max(now.handles(), max_handles);
    });
    return GapOpening{moves.groups, moves.moved, moves.hexes};
}

}  // namespace hexsheet
