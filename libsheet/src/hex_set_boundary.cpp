#include "hexsheet/sheet/hex_set_boundary.h"

#include <algorithm>
#include <sstream>
#include <unordered_map>

namespace hexsheet {

std::vector<std::uint8_t> cell_mask(const HexMesh& mesh, std::span<const Cell> set) {
    std::vector<std::uint8_t> mask(mesh.cell_slots(), 0);
    for (Cell c : set) {
        mesh.require(c);
        mask[static_cast<std::size_t>(c.idx())] = 1;
    }
    return mask;
}

HexSetBoundary hex_set_boundary(const HexMesh& mesh, std::span<const Cell> set) {
    HexSetBoundary out;
    std::vector<std::uint8_t> mask = cell_mask(mesh, set);
    auto in_set = [&](Cell c) { return c.is_valid() && mask[static_cast<std::size_t>(c.idx())]; };
    for (Cell c : set) {
        if (mask[static_cast<std::size_t>(c.idx())] != 1) continue;  // duplicates in the input
        mask[static_cast<std::size_t>(c.idx())] = 2;
        for (HalfFace h : mesh.cell_halffaces(c))
            if (!in_set(mesh.halfface_cell(opposite(h)))) out.quads.push_back(h);
    }
    // Quads per edge and per vertex, by sorting incidences (no per-entity containers).
    std::vector<std::pair<std::int32_t, std::int32_t>> edge_quads, vertex_quads;
    for (std::size_t q = 0; q < out.quads.size(); ++q) {
        Face f = face_of(out.quads[q]);
        for (Edge e : mesh.face_edges(f)) edge_quads.push_back({e.idx(), static_cast<std::int32_t>(q)});
        for (Vertex v : mesh.face_vertices(f)) vertex_quads.push_back({v.idx(), static_cast<std::int32_t>(q)});
    }
    std::sort(edge_quads.begin(), edge_quads.end());
    for (std::size_t i = 0; i < edge_quads.size();) {
        std::size_t j = i;
        while (j < edge_quads.size() && edge_quads[j].first == edge_quads[i].first) ++j;
        if (j - i != 2) out.non_manifold_edges.push_back(Edge(edge_quads[i].first));
        i = j;
    }
    std::sort(vertex_quads.begin(), vertex_quads.end());
    std::vector<std::int32_t> fan;
    std::vector<int> group;
    for (std::size_t i = 0; i < vertex_quads.size();) {
        std::size_t j = i;
        while (j < vertex_quads.size() && vertex_quads[j].first == vertex_quads[i].first) ++j;
        Vertex v(vertex_quads[i].first);
        fan.clear();
        for (std::size_t k = i; k < j; ++k) fan.push_back(vertex_quads[k].second);
        group.assign(fan.size(), -1);
        int groups = 0;
        for (std::size_t s = 0; s < fan.size(); ++s) {
            if (group[s] >= 0) continue;
            group[s] = groups;
            std::vector<std::size_t> stack{s};
            while (!stack.empty()) {
                std::size_t a = stack.back();
                stack.pop_back();
                auto ea = mesh.face_edges(face_of(out.quads[static_cast<std::size_t>(fan[a])]));
                for (std::size_t b = 0; b < fan.size(); ++b) {
                    if (group[b] >= 0) continue;
                    auto eb = mesh.face_edges(face_of(out.quads[static_cast<std::size_t>(fan[b])]));
                    for (Edge x : ea) {
                        const auto& xv = mesh.edge_vertices(x);
                        if ((xv[0] == v || xv[1] == v) && std::find(eb.begin(), eb.end(), x) != eb.end()) {
                            group[b] = groups;
                            stack.push_back(b);
                            break;
                        }
                    }
                }
            }
            ++groups;
        }
        if (groups > 1) out.non_manifold_vertices.push_back(v);
        i = j;
    }
    return out;
}

std::string HexSetBoundary::describe_problems(const HexMesh& mesh, std::size_t max_items) const {
    std::ostringstream s;
    std::size_t shown = 0;
    for (Edge e : non_manifold_edges) {
        if (shown == max_items) break;
        const auto& ev = mesh.edge_vertices(e);
        const Vec3& p = mesh.position(ev[0]);
        s << (shown++ ? "; " : "") << "non-manifold edge " << e.idx() << " (vertices " << ev[0].idx() << ", " << ev[1].idx() << ", at "
          << p.x << " " << p.y << " " << p.z << ")";
    }
    for (Vertex v : non_manifold_vertices) {
        if (shown == max_items) break;
        const Vec3& p = mesh.position(v);
        s << (shown++ ? "; " : "") << "non-manifold vertex " << v.idx() << " at " << p.x << " " << p.y << " " << p.z;
    }
    std::size_t total = non_manifold_edges.size() + non_manifold_vertices.size();
    if (total > shown) s << "; and " << total - shown << " more";
    return s.str();
}

}  // namespace hexsheet
