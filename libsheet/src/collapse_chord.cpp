#include "hexsheet/sheet/collapse_chord.h"

#include <unordered_map>

#include "hexsheet/hex/chords.h"
#include "hexsheet/hex/hex_tables.h"

namespace hexsheet {

namespace {

/// The neighbour of corner `v` of cell c that is not on face f: where v goes across the hex.
Vertex across(const HexMesh& mesh, Cell c, Face f, Vertex v) {
    const auto& vs = mesh.cell_vertices(c);
    int local = mesh.local_vertex_index(c, v);
    auto fv = mesh.face_vertices(f);
    for (int n : hex_tables::corner_neighbors[static_cast<std::size_t>(local)]) {
        Vertex w = vs[static_cast<std::size_t>(n)];
        if (w != fv[0] && w != fv[1] && w != fv[2] && w != fv[3]) return w;
    }
    return Vertex();
}

/// The diagonal pair of every face of the chord, propagated from `seed`'s diagonal.
Result<std::vector<std::pair<Vertex, Vertex>>> diagonals(const HexMesh& mesh, Face seed, int diagonal) {
    auto fv = mesh.face_vertices(seed);
    std::unordered_map<std::int32_t, std::pair<Vertex, Vertex>> chosen;
    chosen[seed.idx()] = diagonal == 0 ? std::pair{fv[0], fv[2]} : std::pair{fv[1], fv[3]};
    std::vector<Face> stack{seed};
    std::vector<std::pair<Vertex, Vertex>> out;
    while (!stack.empty()) {
        Face f = stack.back();
        stack.pop_back();
        auto pair = chosen[f.idx()];
        out.push_back(pair);
        for (Cell c : mesh.face_cells(f)) {
            if (!c.is_valid()) continue;
            int k = mesh.local_face_index(c, f);
            Face o = face_of(mesh.cell_halffaces(c)[hex_tables::opposite_face[static_cast<std::size_t>(k)]]);
            std::pair<Vertex, Vertex> image{across(mesh, c, f, pair.first), across(mesh, c, f, pair.second)};
            auto it = chosen.find(o.idx());
            if (it == chosen.end()) {
                chosen.emplace(o.idx(), image);
                stack.push_back(o);
            } else {
                bool same = (it->second.first == image.first && it->second.second == image.second) ||
                            (it->second.first == image.second && it->second.second == image.first);
                if (!same)
                    return make_error(ErrorCode::invalid, "the chord closes on itself with a quarter twist: no diagonal is consistent around it (face " +
                                                              std::to_string(o.idx()) + ")");
            }
        }
    }
    return out;
}

}  // namespace

Result<CollapseReport> collapse_chord(HexMesh& mesh, Face face, const CollapseOptions& options) {
    Chord chord = chord_of_face(mesh, face);  // validates the handle
    const std::string what = "collapse_chord (chord of face " + std::to_string(face.idx()) + "): ";
    if (chord.self_intersecting) return make_error(ErrorCode::invalid, what + "the chord passes through a hex twice");
    if (options.diagonal < -1 || options.diagonal > 1) throw std::invalid_argument("collapse_chord: diagonal must be -1, 0 or 1");
    std::optional<MergePlan> best;
    int best_diagonal = -1;
    double best_quality = -2;
    std::string last_error;
    for (int d = 0; d < 2; ++d) {
        if (options.diagonal >= 0 && d != options.diagonal) continue;
        auto pairs = diagonals(mesh, face, d);
        if (!pairs) { last_error = pairs.error().message; continue; }
        auto plan = plan_vertex_merge(mesh, pairs.value(), chord.hexes, options);
        if (!plan) { last_error = "diagonal " + std::to_string(d) + ": " + plan.error().message; continue; }
        double q = planned_min_scaled_jacobian(mesh, plan.value());
        if (!best || q > best_quality) {
            best = std::move(plan).value();
            best_quality = q;
            best_diagonal = d;
        }
    }
    if (!best) return make_error(ErrorCode::invalid, what + last_error);
    CollapseReport report;
    static_cast<MergeReport&>(report) = apply_vertex_merge(mesh, *best);
    report.diagonal = best_diagonal;
    report.min_scaled_jacobian = best_quality;
    return report;
}

}  // namespace hexsheet
