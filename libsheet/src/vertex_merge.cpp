#include "hexsheet/sheet/vertex_merge.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>
#include <unordered_set>

#include "hexsheet/hex/hex_tables.h"
#include "hexsheet/hex/quality_hex.h"

namespace hexsheet {

namespace {
/// Union-find over the vertices to merge, in a hash map (cost: the vertices involved).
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

/// A vertex flag or id stored as uint8, int or (as files often carry it) double.
int vertex_flag(const HexMesh& mesh, const std::string& name, Vertex v) {
    if (auto p = mesh.find_property<Vertex, std::uint8_t>(name)) return (*p)[v];
    if (auto p = mesh.find_property<Vertex, int>(name)) return (*p)[v];
    if (auto p = mesh.find_property<Vertex, double>(name)) return static_cast<int>(std::lround((*p)[v]));
    return 0;
}

std::array<std::int32_t, 4> face_key(std::array<Vertex, 4> q) {
    std::array<std::int32_t, 4> k{q[0].idx(), q[1].idx(), q[2].idx(), q[3].idx()};
    std::sort(k.begin(), k.end());
    return k;
}

/// +1 if cycle b is cycle a (up to rotation), -1 if it is a reversed, 0 if the same four
/// vertices are in another cyclic order (a crossed quad).
int relative_orientation(const std::array<Vertex, 4>& a, const std::array<Vertex, 4>& b) {
    int p = 0;
    while (b[p] != a[0]) ++p;
    if (b[(p + 1) % 4] == a[1] && b[(p + 2) % 4] == a[2]) return 1;
    if (b[(p + 3) % 4] == a[1] && b[(p + 2) % 4] == a[2]) return -1;
    return 0;
}

}  // namespace

Result<MergePlan> plan_vertex_merge(const HexMesh& mesh, std::span<const std::pair<Vertex, Vertex>> pairs,
                                    std::span<const Cell> removed, const MergeOptions& options) {
    VertexClasses classes;
    for (const auto& [a, b] : pairs) {
        mesh.require(a);
        mesh.require(b);
        classes.unite(a, b);
    }
    for (Cell c : removed) mesh.require(c);
    MergePlan plan;
    plan.removed.assign(removed.begin(), removed.end());
    std::sort(plan.removed.begin(), plan.removed.end());
    plan.removed.erase(std::unique(plan.removed.begin(), plan.removed.end()), plan.removed.end());
    for (Vertex v : classes.members()) plan.groups[classes.find(v).idx()].push_back(v);
    for (const auto& [root, members] : plan.groups) {
        std::vector<Vertex> fixed, on_boundary;
        int feature = 0;
        for (Vertex v : members) {
            if (vertex_flag(mesh, options.fixed_property, v)) fixed.push_back(v);
            if (mesh.is_boundary(v)) on_boundary.push_back(v);
            int f = vertex_flag(mesh, options.feature_property, v);
            if (f != 0 && feature != 0 && f != feature)
                return make_error(ErrorCode::invalid, "it would merge vertex " + std::to_string(v.idx()) + " of feature " +
                                                          std::to_string(f) + " with a vertex of feature " + std::to_string(feature));
            if (f != 0) feature = f;
        }
        if (fixed.size() > 1)
            return make_error(ErrorCode::invalid, "it would merge the fixed vertices " + std::to_string(fixed[0].idx()) + " and " +
                                                      std::to_string(fixed[1].idx()));
        Vec3 p;
        if (fixed.size() == 1) p = mesh.position(fixed[0]);
        else if (on_boundary.size() == 1) p = mesh.position(on_boundary[0]);
        else {
            for (Vertex v : members) p += mesh.position(v);
            p /= static_cast<double>(members.size());
        }
        plan.targets[root] = p;
    }

    // The hexes to rebuild: every other hex touching a merged vertex.
    std::unordered_set<std::int32_t> doomed;
    for (Cell c : plan.removed) doomed.insert(c.idx());
    std::unordered_set<std::int32_t> seen;
    for (const auto& [root, members] : plan.groups)
        for (Vertex v : members)
            for (Cell c : mesh.vertex_cells(v))
                if (!doomed.count(c.idx()) && seen.insert(c.idx()).second) plan.affected.push_back(c);
    std::sort(plan.affected.begin(), plan.affected.end());

    // Faces without a merged vertex are unchanged; faces with one can only be shared among
    // rebuilt hexes, so checking those is enough.
    plan.rebuilt.resize(plan.affected.size());
    std::map<std::array<std::int32_t, 4>, std::vector<std::pair<std::size_t, std::array<Vertex, 4>>>> new_faces;
    for (std::size_t i = 0; i < plan.affected.size(); ++i) {
        auto vs = mesh.cell_vertices(plan.affected[i]);
        for (Vertex& v : vs) v = classes.find(v);
        for (int a = 0; a < 8; ++a)
            for (int b = 0; b < a; ++b)
                if (vs[a] == vs[b])
                    return make_error(ErrorCode::invalid, "hex " + std::to_string(plan.affected[i].idx()) + " would collapse (its corners " +
                                                              std::to_string(b) + " and " + std::to_string(a) + " merge)");
        plan.rebuilt[i] = vs;
        for (int k = 0; k < 6; ++k) {
            std::array<Vertex, 4> q;
            bool touched = false;
            for (int j = 0; j < 4; ++j) {
                q[j] = vs[hex_tables::face_vertices[k][j]];
                touched = touched || plan.groups.count(q[j].idx());
            }
            if (touched) new_faces[face_key(q)].push_back({i, q});
        }
    }
    for (const auto& [key, uses] : new_faces) {
        if (uses.size() > 2)
            return make_error(ErrorCode::invalid, "a face would be shared by " + std::to_string(uses.size()) + " hexes (" +
                                                      std::to_string(plan.affected[uses[0].first].idx()) + ", " +
                                                      std::to_string(plan.affected[uses[1].first].idx()) + ", " +
                                                      std::to_string(plan.affected[uses[2].first].idx()) + ")");
        if (uses.size() == 2 && relative_orientation(uses[0].second, uses[1].second) == 0)
            return make_error(ErrorCode::invalid, "hexes " + std::to_string(plan.affected[uses[0].first].idx()) + " and " +
                                                      std::to_string(plan.affected[uses[1].first].idx()) + " would share four vertices in a crossed order");
        if (uses.size() == 2 && relative_orientation(uses[0].second, uses[1].second) > 0)
            return make_error(ErrorCode::invalid, "hexes " + std::to_string(plan.affected[uses[0].first].idx()) + " and " +
                                                      std::to_string(plan.affected[uses[1].first].idx()) + " would lie on the same side of a face");
    }
    return plan;
}

double planned_min_scaled_jacobian(const HexMesh& mesh, const MergePlan& plan) {
    double worst = 1.0;
    for (const auto& vs : plan.rebuilt) {
        HexPoints p;
        for (int i = 0; i < 8; ++i) {
            auto t = plan.targets.find(vs[i].idx());
            p[i] = t != plan.targets.end() ? t->second : mesh.position(vs[i]);
        }
        double q = hex_scaled_jacobian(p);
        if (q > 1.5) q = -1.0;  // Verdict's 1e30 marks a degenerate hex: worst of all
        worst = std::min(worst, q);
    }
    return worst;
}

MergeReport apply_vertex_merge(HexMesh& mesh, const MergePlan& plan) {
    MergeReport report;
    report.removed_hexes = plan.removed.size();
    mesh.delete_cells(plan.removed, DeleteOptions{false});
    mesh.delete_cells(plan.affected, DeleteOptions{false});
    for (const auto& [root, p] : plan.targets) mesh.set_position(Vertex(root), p);
    for (std::size_t i = 0; i < plan.affected.size(); ++i) {
        Cell n = mesh.add_cell(plan.rebuilt[i]);
        mesh.cell_properties().copy_user_values(plan.affected[i], n);
        report.rebuilt.push_back(n);
    }
    for (const auto& [root, members] : plan.groups)
        for (Vertex v : members)
            if (v.idx() != root) {
                mesh.delete_vertex(v);
                ++report.merged_vertices;
            }
    // Vertices that only the removed hexes used (a removed layer on the boundary) go too.
    for (Cell c : plan.removed)
        for (Vertex v : mesh.cell_vertices(c))
            if (mesh.is_live(v) && mesh.vertex_cells(v).empty()) mesh.delete_vertex(v);
    return report;
}

}  // namespace hexsheet
