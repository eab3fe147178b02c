#include "hex_set_topology.h"

#include <algorithm>

namespace hexsheet::detail {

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

std::vector<std::vector<Cell>> node_connected_groups(const HexMesh& mesh, const std::vector<std::uint8_t>& flags) {
    std::vector<std::vector<Cell>> groups;
    std::vector<std::uint8_t> seen(mesh.cell_slots(), 0);
    for (Cell seed : mesh.cells()) {
        if (!flags[static_cast<std::size_t>(seed.idx())] || seen[static_cast<std::size_t>(seed.idx())]) continue;
        std::vector<Cell> group{seed};
        seen[static_cast<std::size_t>(seed.idx())] = 1;
        for (std::size_t i = 0; i < group.size(); ++i)
            for (Vertex v : mesh.cell_vertices(group[i]))
                for (Cell n : mesh.vertex_cells(v)) {
                    if (!flags[static_cast<std::size_t>(n.idx())] || seen[static_cast<std::size_t>(n.idx())]) continue;
                    seen[static_cast<std::size_t>(n.idx())] = 1;
                    group.push_back(n);
                }
        groups.push_back(std::move(group));
    }
    return groups;
}

GroupMoves move_groups(const HexMesh& mesh, std::vector<std::uint8_t>& in, const std::vector<std::uint8_t>& flags, std::uint8_t value,
                       const std::function<bool(const SetTopology& before, const SetTopology& after)>& keep) {
    GroupMoves out;
    std::vector<std::vector<Cell>> groups = node_connected_groups(mesh, flags);
    out.groups = groups.size();
    std::stable_sort(groups.begin(), groups.end(), [](const auto& a, const auto& b) { return a.size() > b.size(); });
    SetTopology now = set_topology(mesh, in);
    const std::uint8_t undo = value ? 0 : 1;
    for (const std::vector<Cell>& group : groups) {
        for (Cell c : group) in[static_cast<std::size_t>(c.idx())] = value;
        const SetTopology next = set_topology(mesh, in);
        if (keep(now, next)) {
            now = next;
            ++out.moved;
            out.hexes += group.size();
        } else {
            for (Cell c : group) in[static_cast<std::size_t>(c.idx())] = undo;
        }
    }
    return out;
}

}  // namespace hexsheet::detail
