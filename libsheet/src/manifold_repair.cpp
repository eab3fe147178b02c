#include "hexsheet/sheet/manifold_repair.h"

#include <stdexcept>
#include <unordered_set>

#include "hexsheet/sheet/hex_set_boundary.h"

namespace hexsheet {

ManifoldRepairReport repair_manifold(const HexMesh& mesh, std::vector<std::uint8_t>& in_set, const std::function<double(Cell)>& score,
                                     const ManifoldRepairOptions& options) {
    if (in_set.size() != mesh.cell_slots()) throw std::invalid_argument("repair_manifold: in_set needs one flag per cell slot");
    ManifoldRepairReport report;
    auto members = [&]() {
        std::vector<Cell> set;
        for (Cell c : mesh.cells()) if (in_set[static_cast<std::size_t>(c.idx())]) set.push_back(c);
        return set;
    };
    std::vector<std::uint8_t> moved(mesh.cell_slots(), 0);
    bool grow_only = false;
    for (report.rounds = 0; report.rounds < options.max_rounds; ++report.rounds) {
        HexSetBoundary boundary = hex_set_boundary(mesh, members());
        report.remaining_edges = boundary.non_manifold_edges.size();
        report.remaining_vertices = boundary.non_manifold_vertices.size();
        if (boundary.manifold()) break;
        // One move per problem; hexes touched this round are not candidates again this round.
        // First each hex moves at most once, either way, as the score says; once that is stuck
        // the set only grows, which must end (the whole mesh has a manifold boundary when the
        // mesh does).
        std::unordered_set<std::int32_t> touched_this_round;
        bool any = false;
        auto best_move = [&](const std::vector<Cell>& candidates) {
            Cell best;
            double gain = -std::numeric_limits<double>::infinity();
            for (Cell c : candidates) {
                const bool inside = in_set[static_cast<std::size_t>(c.idx())] != 0;
                if (touched_this_round.count(c.idx())) continue;
                if (grow_only ? inside : moved[static_cast<std::size_t>(c.idx())] != 0) continue;
                double s = score(c);
                double g = in_set[static_cast<std::size_t>(c.idx())] ? -s : s;
                if (g > gain) { gain = g; best = c; }
            }
            return best;
        };
        auto apply = [&](Cell c) {
            if (!c.is_valid()) return;
            auto& flag = in_set[static_cast<std::size_t>(c.idx())];
            if (flag) { flag = 0; ++report.removed; }
            else { flag = 1; ++report.added; }
            moved[static_cast<std::size_t>(c.idx())] = 1;
            touched_this_round.insert(c.idx());
            any = true;
        };
        for (Edge e : boundary.non_manifold_edges) apply(best_move(mesh.edge_cells(e)));
        for (Vertex v : boundary.non_manifold_vertices) apply(best_move(to_vector(mesh.vertex_cells(v))));
        if (!any) {
            if (grow_only) break;  // nothing left to add around the problems
            grow_only = true;
        }
    }
    // Measure what the last round left (the loop may have stopped right after moving hexes).
    HexSetBoundary final_boundary = hex_set_boundary(mesh, members());
    report.remaining_edges = final_boundary.non_manifold_edges.size();
    report.remaining_vertices = final_boundary.non_manifold_vertices.size();
    return report;
}

}  // namespace hexsheet
