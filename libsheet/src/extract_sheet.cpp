#include "hexsheet/sheet/extract_sheet.h"

#include <algorithm>
#include <map>
#include <sstream>
#include <unordered_map>
#include <unordered_set>

#include "hexsheet/hex/hex_tables.h"
#include "hexsheet/hex/sheets.h"

namespace hexsheet {

namespace {

/// Union-find over the vertices of the sheet's edges, in a hash map (cost: the sheet).
class VertexClasses {
public:
    Vertex find(Vertex v) {
        auto it = parent_.find(v.idx());
        if (it == parent_.end()) return v;
        if (it->second == v.idx()) return v;
        Vertex root = find(Vertex(it->second));
        parent_[v.idx()] = root.idx();
        return root;
    }
    void unite(Vertex a, Vertex b) {
        parent_.try_emplace(a.idx(), a.idx());
        parent_.try_emplace(b.idx(), b.idx());
        Vertex ra = find(a), rb = find(b);
        if (ra == rb) return;
        // The lower index becomes the representative, for determinism.
        if (rb < ra) std::swap(ra, rb);
        parent_[rb.idx()] = ra.idx();
    }
    std::vector<Vertex> members() const {
        std::vector<Vertex> out;
        for (const auto& [v, p] : parent_) out.push_back(Vertex(v));
        std::sort(out.begin(), out.end());
        return out;
    }

private:
    std::unordered_map<std::int32_t, std::int32_t> parent_;
};

int vertex_flag(const HexMesh& mesh, const std::string& name, Vertex v) {
    if (auto p = mesh.find_property<Vertex, std::uint8_t>(name)) return (*p)[v];
    if (auto p = mesh.find_property<Vertex, int>(name)) return (*p)[v];
    return 0;
}

std::array<std::int32_t, 4> face_key(std::array<Vertex, 4> q) {
    std::array<std::int32_t, 4> k{q[0].idx(), q[1].idx(), q[2].idx(), q[3].idx()};
    std::sort(k.begin(), k.end());
    return k;
}

/// +1 or -1: whether cycle b runs the same way as cycle a (same vertex set).
int relative_orientation(const std::array<Vertex, 4>& a, const std::array<Vertex, 4>& b) {
    int p = 0;
    while (b[p] != a[0]) ++p;
    return b[(p + 1) % 4] == a[1] ? 1 : -1;
}

}  // namespace

Result<ExtractReport> extract_sheet(HexMesh& mesh, Edge edge, const ExtractOptions& options) {
    Sheet sheet = sheet_of_edge(mesh, edge);  // validates the handle
    if (sheet.self_intersecting)
        return make_error(ErrorCode::invalid, "extract_sheet: the sheet of edge " + std::to_string(edge.idx()) +
                                                  " intersects itself; collapsing it would flatten a hex in two directions");
    VertexClasses classes;
    for (Edge e : sheet.edges) classes.unite(mesh.edge_vertices(e)[0], mesh.edge_vertices(e)[1]);

    // Where each class goes, and whether it may merge at all.
    std::map<std::int32_t, std::vector<Vertex>> groups;
    for (Vertex v : classes.members()) groups[classes.find(v).idx()].push_back(v);
    std::unordered_map<std::int32_t, Vec3> target;
    for (const auto& [root, members] : groups) {
        std::vector<Vertex> fixed, on_boundary;
        int feature = 0;
        for (Vertex v : members) {
            if (vertex_flag(mesh, options.fixed_property, v)) fixed.push_back(v);
            if (mesh.is_boundary(v)) on_boundary.push_back(v);
            int f = vertex_flag(mesh, options.feature_property, v);
            if (f != 0 && feature != 0 && f != feature)
                return make_error(ErrorCode::invalid, "extract_sheet: it would merge vertex " + std::to_string(v.idx()) + " of feature " +
                                                          std::to_string(f) + " with a vertex of feature " + std::to_string(feature));
            if (f != 0) feature = f;
        }
        if (fixed.size() > 1)
            return make_error(ErrorCode::invalid, "extract_sheet: it would merge the fixed vertices " + std::to_string(fixed[0].idx()) + " and " +
                                                      std::to_string(fixed[1].idx()));
        Vec3 p;
        if (fixed.size() == 1) p = mesh.position(fixed[0]);
        else if (on_boundary.size() == 1) p = mesh.position(on_boundary[0]);
        else {
            for (Vertex v : members) p += mesh.position(v);
            p /= static_cast<double>(members.size());
        }
        target[root] = p;
    }

    // The hexes to rebuild: every other hex touching a merged vertex.
    std::unordered_set<std::int32_t> doomed;
    for (Cell c : sheet.hexes) doomed.insert(c.idx());
    std::vector<Cell> affected;
    std::unordered_set<std::int32_t> seen;
    for (const auto& [root, members] : groups)
        for (Vertex v : members)
            for (Cell c : mesh.vertex_cells(v))
                if (!doomed.count(c.idx()) && seen.insert(c.idx()).second) affected.push_back(c);
    std::sort(affected.begin(), affected.end());

    // Check the result before touching the mesh. Faces without a merged vertex are unchanged;
    // faces with one can only be shared among rebuilt hexes.
    std::vector<std::array<Vertex, 8>> rebuilt(affected.size());
    std::map<std::array<std::int32_t, 4>, std::vector<std::pair<std::size_t, std::array<Vertex, 4>>>> new_faces;
    for (std::size_t i = 0; i < affected.size(); ++i) {
        auto vs = mesh.cell_vertices(affected[i]);
        for (Vertex& v : vs) v = classes.find(v);
        for (int a = 0; a < 8; ++a)
            for (int b = 0; b < a; ++b)
                if (vs[a] == vs[b])
                    return make_error(ErrorCode::invalid, "extract_sheet: hex " + std::to_string(affected[i].idx()) + " would collapse (corners " +
                                                              std::to_string(b) + " and " + std::to_string(a) + " merge)");
        rebuilt[i] = vs;
        for (int k = 0; k < 6; ++k) {
            std::array<Vertex, 4> q;
            bool touched = false;
            for (int j = 0; j < 4; ++j) {
                q[j] = vs[hex_tables::face_vertices[k][j]];
                touched = touched || groups.count(q[j].idx());
            }
            if (touched) new_faces[face_key(q)].push_back({i, q});
        }
    }
    for (const auto& [key, uses] : new_faces) {
        if (uses.size() > 2)
            return make_error(ErrorCode::invalid, "extract_sheet: a face would be shared by " + std::to_string(uses.size()) + " hexes (" +
                                                      std::to_string(affected[uses[0].first].idx()) + ", " + std::to_string(affected[uses[1].first].idx()) +
                                                      ", " + std::to_string(affected[uses[2].first].idx()) + ")");
        if (uses.size() == 2 && relative_orientation(uses[0].second, uses[1].second) > 0)
            return make_error(ErrorCode::invalid, "extract_sheet: hexes " + std::to_string(affected[uses[0].first].idx()) + " and " +
                                                      std::to_string(affected[uses[1].first].idx()) + " would lie on the same side of a face");
    }

    // Apply.
    ExtractReport report;
    report.removed_hexes = sheet.hexes.size();
    mesh.delete_cells(sheet.hexes, DeleteOptions{false});
    mesh.delete_cells(affected, DeleteOptions{false});
    for (const auto& [root, members] : groups) mesh.set_position(Vertex(root), target[root]);
    for (std::size_t i = 0; i < affected.size(); ++i) {
        Cell n = mesh.add_cell(rebuilt[i]);
        mesh.cell_properties().copy_user_values(affected[i], n);
        report.rebuilt.push_back(n);
    }
    report.rebuilt_hexes = affected.size();
    for (const auto& [root, members] : groups)
        for (Vertex v : members)
            if (v.idx() != root) {
                mesh.delete_vertex(v);
                ++report.merged_vertices;
            }
    return report;
}

}  // namespace hexsheet
