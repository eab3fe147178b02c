#include "hexsheet/sheet/classify_cells.h"

#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <memory>

namespace hexsheet {

const char* to_string(GroupRule rule) {
    switch (rule) {
        case GroupRule::winding: return "winding";
        case GroupRule::fraction: return "fraction";
        case GroupRule::all_inside: return "all-inside";
        case GroupRule::all_outside: return "all-outside";
    }
    return "?";
}

CellClassification classify_cells(const HexMesh& mesh, const TriangleSurface& surface, const WindingNumber& winding, GroupRule rule,
                                  int threads) {
    const std::size_t cell_slots = mesh.cell_slots();
    std::vector<Cell> cells(mesh.cells().begin(), mesh.cells().end());
    std::vector<Vec3> queries;
    queries.reserve(mesh.vertex_slots() + cells.size());
    for (std::size_t v = 0; v < mesh.vertex_slots(); ++v) queries.push_back(mesh.position(Vertex(static_cast<std::int32_t>(v))));
    for (Cell c : cells) queries.push_back(mesh.cell_centre(c));
    const std::vector<double> w = winding.at(queries, threads);
    auto clamp01 = [](double x) { return std::clamp(x, 0.0, 1.0); };

    CellClassification out;
    out.value.assign(cell_slots, 0.0);
    out.inside.assign(cell_slots, 0);
    out.crossed.assign(cell_slots, 0);
    out.centre_winding.assign(cell_slots, 0.0);
    std::unique_ptr<tbb::global_control> limit;
    if (threads > 0) limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
    const bool need_closest = rule == GroupRule::all_inside || rule == GroupRule::all_outside;
    out.paper_mode = need_closest;
    tbb::parallel_for(std::size_t{0}, cells.size(), [&](std::size_t i) {
        const Cell c = cells[i];
        const std::size_t slot = static_cast<std::size_t>(c.idx());
        const double centre_w = w[mesh.vertex_slots() + i];
        bool any_in = centre_w > 0.5, any_out = !any_in;
        double sum = clamp01(centre_w);
        for (Vertex v : mesh.cell_vertices(c)) {
            const double wv = w[static_cast<std::size_t>(v.idx())];
            sum += clamp01(wv);
            (wv > 0.5 ? any_in : any_out) = true;
        }
        bool crossed = any_in && any_out;
        if (!crossed && need_closest) {
            Vec3 lo = mesh.position(mesh.cell_vertices(c)[0]), hi = lo;
            for (const Vec3& p : mesh.cell_points(c)) {
                lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
                hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
            }
            const Vec3 q = surface.closest(queries[mesh.vertex_slots() + i]).point;
            crossed = q.x >= lo.x && q.x <= hi.x && q.y >= lo.y && q.y <= hi.y && q.z >= lo.z && q.z <= hi.z;
        }
        double value = 0.0;
        switch (rule) {
            case GroupRule::winding: value = clamp01(centre_w); break;
            case GroupRule::fraction: value = sum / 9.0; break;
            case GroupRule::all_inside: value = crossed ? 1.0 : (centre_w > 0.5 ? 1.0 : 0.0); break;
            case GroupRule::all_outside: value = crossed ? 0.0 : (centre_w > 0.5 ? 1.0 : 0.0); break;
        }
        out.value[slot] = value;
        out.centre_winding[slot] = clamp01(centre_w);
        out.inside[slot] = value > 0.5;
        out.crossed[slot] = crossed;
    });
    for (Cell c : cells) {
        out.inside_count += out.inside[static_cast<std::size_t>(c.idx())];
        out.crossed_count += out.crossed[static_cast<std::size_t>(c.idx())];
    }
    return out;
}

}  // namespace hexsheet
