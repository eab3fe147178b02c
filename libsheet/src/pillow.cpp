#include "hexsheet/sheet/pillow.h"

#include <unordered_map>

#include "hexsheet/sheet/hex_set_boundary.h"

namespace hexsheet {

Result<PillowReport> pillow(HexMesh& mesh, std::span<const Cell> set, const PillowOptions& options) {
    if (set.empty()) return make_error(ErrorCode::invalid, "pillow: the set of hexes is empty");
    HexSetBoundary boundary = hex_set_boundary(mesh, set);  // validates the handles
    if (!boundary.manifold())
        return make_error(ErrorCode::invalid, "pillow: the boundary of the set is not a manifold quad surface: " + boundary.describe_problems(mesh));
    std::vector<std::uint8_t> mask = cell_mask(mesh, set);
    auto in_set = [&](Cell c) { return c.is_valid() && mask[static_cast<std::size_t>(c.idx())]; };

    // One copy per boundary vertex, moved towards the centres of the set hexes around it.
    std::unordered_map<std::int32_t, Vertex> copy_of;
    PillowReport report;
    for (HalfFace h : boundary.quads)
        for (Vertex v : mesh.halfface_vertices(h)) {
            if (copy_of.count(v.idx())) continue;
            Vec3 centre;
            int count = 0;
            for (Cell c : mesh.vertex_cells(v)) {
                if (!in_set(c)) continue;
                centre += mesh.cell_centre(c);
                ++count;
            }
            const Vec3& p = mesh.position(v);
            Vertex copy = mesh.add_vertex(p + options.fraction * (centre / static_cast<double>(count) - p));
            copy_of.emplace(v.idx(), copy);
            report.new_vertices.push_back(copy);
            report.copied_from.push_back(v);
        }
    auto copied = [&](Vertex v) {
        auto it = copy_of.find(v.idx());
        return it == copy_of.end() ? v : it->second;
    };

    // The new sheet's hexes, described before the set is rebuilt (the quads' half-faces die with it).
    struct NewHex { std::array<Vertex, 8> vertices; Cell grew_from; };
    std::vector<NewHex> sheet;
    sheet.reserve(boundary.quads.size());
    for (HalfFace h : boundary.quads) {
        // h's cycle (a, b, c, d) points out of the set. The new hex's bottom face 0-3-2-1 points
        // away from its top, i.e. out of the set too: bottom = (a, d, c, b), top = the copies.
        auto q = mesh.halfface_vertices(h);
        std::array<Vertex, 8> vs{q[0], q[3], q[2], q[1], copied(q[0]), copied(q[3]), copied(q[2]), copied(q[1])};
        sheet.push_back({vs, mesh.halfface_cell(h)});
    }
    // Rebuild the set on the copies.
    std::vector<std::pair<Cell, std::array<Vertex, 8>>> rebuilt;
    for (Cell c : set) {
        if (mask[static_cast<std::size_t>(c.idx())] != 1) continue;  // duplicates
        mask[static_cast<std::size_t>(c.idx())] = 2;
        std::array<Vertex, 8> vs = mesh.cell_vertices(c);
        for (Vertex& v : vs) v = copied(v);
        rebuilt.push_back({c, vs});
    }
    for (const auto& [c, vs] : rebuilt) mesh.delete_cell(c, DeleteOptions{false});
    std::unordered_map<std::int32_t, Cell> new_handle;
    for (const auto& [c, vs] : rebuilt) {
        Cell n = mesh.add_cell(vs);
        mesh.cell_properties().copy_user_values(c, n);
        report.rebuilt.push_back({c, n});
        new_handle.emplace(c.idx(), n);
    }
    for (const NewHex& h : sheet) {
        Cell n = mesh.add_cell(h.vertices);
        mesh.cell_properties().copy_user_values(h.grew_from, n);
        report.new_hexes.push_back(n);
    }
    const auto& first = sheet.front().vertices;
    report.sheet_edge = mesh.find_edge(first[0], first[4]);
    return report;
}

}  // namespace hexsheet
