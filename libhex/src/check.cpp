#include "hexsheet/hex/check.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "hexsheet/hex/hex_tables.h"
#include "hexsheet/hex/quality_hex.h"

namespace hexsheet {

std::string_view to_string(CheckIssueKind kind) {
    switch (kind) {
        case CheckIssueKind::broken_adjacency: return "broken adjacency";
        case CheckIssueKind::inconsistent_orientation: return "inconsistent orientation";
        case CheckIssueKind::dangling_entity: return "dangling entity";
        case CheckIssueKind::non_manifold_edge: return "non-manifold edge";
        case CheckIssueKind::non_manifold_vertex: return "non-manifold vertex";
        case CheckIssueKind::inverted_cell: return "inverted cell";
        case CheckIssueKind::degenerate_cell: return "degenerate cell";
        case CheckIssueKind::non_finite_position: return "non-finite position";
    }
    return "unknown";
}

namespace {

class Recorder {
public:
    Recorder(CheckReport& report, std::size_t max) : report_(report), max_(max) {}
    template <typename... Parts>
    void add(CheckIssueKind kind, const Parts&... parts) {
        ++report_.issue_count;
        ++report_.count_by_kind[static_cast<std::size_t>(kind)];
        if (report_.issues.size() >= max_) return;
        std::ostringstream s;
        (s << ... << parts);
        report_.issues.push_back({kind, s.str()});
    }

private:
    CheckReport& report_;
    std::size_t max_;
};

bool same_cycle(const std::array<Vertex, 4>& a, const std::array<Vertex, 4>& b) {
    for (int r = 0; r < 4; ++r) {
        bool all = true;
        for (int i = 0; i < 4 && all; ++i) all = a[i] == b[(i + r) % 4];
        if (all) return true;
    }
    return false;
}

void check_topology(const HexMesh& mesh, Recorder& rec) {
    // Cells → faces, and orientation.
    for (Cell c : mesh.cells()) {
        const auto& vs = mesh.cell_vertices(c);
        for (int i = 0; i < 8; ++i)
            if (!mesh.is_live(vs[i])) rec.add(CheckIssueKind::broken_adjacency, "cell ", c.idx(), " corner ", i, " uses a vertex that is not live");
        for (int k = 0; k < 6; ++k) {
            HalfFace h = mesh.cell_halffaces(c)[k];
            Face f = face_of(h);
            if (!mesh.is_live(f)) { rec.add(CheckIssueKind::broken_adjacency, "cell ", c.idx(), " local face ", k, " is not a live face"); continue; }
            if (mesh.halfface_cell(h) != c) rec.add(CheckIssueKind::broken_adjacency, "face ", f.idx(), " does not point back to cell ", c.idx());
            std::array<Vertex, 4> expected;
            for (int i = 0; i < 4; ++i) expected[i] = vs[hex_tables::face_vertices[k][i]];
            if (!same_cycle(expected, mesh.halfface_vertices(h))) {
                std::array<Vertex, 4> reversed{expected[0], expected[3], expected[2], expected[1]};
                if (same_cycle(reversed, mesh.halfface_vertices(h)))
                    rec.add(CheckIssueKind::inconsistent_orientation, "cell ", c.idx(), " uses face ", f.idx(), " with the wrong orientation");
                else
                    rec.add(CheckIssueKind::broken_adjacency, "cell ", c.idx(), " local face ", k, " does not have the vertices of face ", f.idx());
            }
        }
    }
    // Faces → cells, edges; dangling faces.
    for (Face f : mesh.faces()) {
        const auto& fc = mesh.face_cells(f);
        if (!fc[0].is_valid() && !fc[1].is_valid()) rec.add(CheckIssueKind::dangling_entity, "face ", f.idx(), " belongs to no cell");
        for (int s = 0; s < 2; ++s) {
            if (!fc[s].is_valid()) continue;
            if (!mesh.is_live(fc[s])) { rec.add(CheckIssueKind::broken_adjacency, "face ", f.idx(), " refers to cell ", fc[s].idx(), " which is not live"); continue; }
            const auto& hs = mesh.cell_halffaces(fc[s]);
            if (std::find(hs.begin(), hs.end(), half_face(f, s)) == hs.end())
                rec.add(CheckIssueKind::broken_adjacency, "face ", f.idx(), " side ", s, " names cell ", fc[s].idx(), " which does not use it");
        }
        if (fc[0].is_valid() && fc[0] == fc[1]) rec.add(CheckIssueKind::broken_adjacency, "face ", f.idx(), " has cell ", fc[0].idx(), " on both sides");
        const auto& he = mesh.face_halfedges(f);
        for (int i = 0; i < 4; ++i) {
            if (!mesh.is_live(edge_of(he[i]))) { rec.add(CheckIssueKind::broken_adjacency, "face ", f.idx(), " uses an edge that is not live"); continue; }
            if (mesh.to_vertex(he[i]) != mesh.from_vertex(he[(i + 1) % 4]))
                rec.add(CheckIssueKind::broken_adjacency, "face ", f.idx(), " half-edges do not form a cycle");
        }
    }
    // Incidence lists: each listed item really is incident, and every incidence is listed once.
    std::vector<std::uint8_t> seen_corner(mesh.cell_slots() * 8, 0);
    for (Vertex v : mesh.vertices()) {
        std::size_t count = 0;
        for (auto it = mesh.vertex_cells(v).begin(); it != mesh.vertex_cells(v).end(); ++it) {
            Cell c = *it;
            if (++count > 8 * mesh.cell_slots() + 1) { rec.add(CheckIssueKind::broken_adjacency, "vertex ", v.idx(), " has a cyclic cell list"); break; }
            if (!mesh.is_live(c) || mesh.cell_vertices(c)[it.local_index()] != v)
                rec.add(CheckIssueKind::broken_adjacency, "vertex ", v.idx(), " lists cell ", c.idx(), " which does not use it");
            else seen_corner[static_cast<std::size_t>(c.idx()) * 8 + it.local_index()] = 1;
        }
        if (count == 0) rec.add(CheckIssueKind::dangling_entity, "vertex ", v.idx(), " belongs to no cell");
        for (auto it = mesh.vertex_edges(v).begin(); it != mesh.vertex_edges(v).end(); ++it)
            if (!mesh.is_live(*it) || mesh.edge_vertices(*it)[it.local_index()] != v) {
                rec.add(CheckIssueKind::broken_adjacency, "vertex ", v.idx(), " lists edge ", (*it).idx(), " which does not use it");
                break;
            }
    }
    for (Cell c : mesh.cells())
        for (int i = 0; i < 8; ++i)
            if (!seen_corner[static_cast<std::size_t>(c.idx()) * 8 + i])
                rec.add(CheckIssueKind::broken_adjacency, "cell ", c.idx(), " corner ", i, " is missing from its vertex's cell list");
    for (Edge e : mesh.edges()) {
        std::size_t count = 0;
        for (auto it = mesh.edge_faces(e).begin(); it != mesh.edge_faces(e).end(); ++it) {
            ++count;
            Face f = *it;
            if (!mesh.is_live(f) || edge_of(mesh.face_halfedges(f)[it.local_index()]) != e) {
                rec.add(CheckIssueKind::broken_adjacency, "edge ", e.idx(), " lists face ", f.idx(), " which does not hold it");
                break;
            }
            if (count > mesh.face_slots() + 1) break;
        }
        if (count == 0) rec.add(CheckIssueKind::dangling_entity, "edge ", e.idx(), " belongs to no face");
        const auto& ev = mesh.edge_vertices(e);
        if (ev[0] == ev[1]) rec.add(CheckIssueKind::broken_adjacency, "edge ", e.idx(), " joins vertex ", ev[0].idx(), " to itself");
    }
}

void check_boundary(const HexMesh& mesh, Recorder& rec) {
    for (Edge e : mesh.edges()) {
        std::size_t boundary_faces = 0;
        for (Face f : mesh.edge_faces(e)) boundary_faces += mesh.is_boundary(f) ? 1 : 0;
        if (boundary_faces != 0 && boundary_faces != 2)
            rec.add(CheckIssueKind::non_manifold_edge, "boundary edge ", e.idx(), " (vertices ", mesh.edge_vertices(e)[0].idx(), ", ",
                    mesh.edge_vertices(e)[1].idx(), ") has ", boundary_faces, " boundary faces");
    }
    // A boundary vertex is manifold when its boundary faces form one fan: connect boundary faces
    // at v that share an edge at v, and count the groups.
    std::vector<Face> around;
    std::vector<int> group;
    for (Vertex v : mesh.vertices()) {
        around.clear();
        for (auto it = mesh.vertex_cells(v).begin(); it != mesh.vertex_cells(v).end(); ++it) {
            Cell c = *it;
            int corner = it.local_index();
            for (int k = 0; k < 6; ++k) {
                const auto& fv = hex_tables::face_vertices[k];
                if (fv[0] != corner && fv[1] != corner && fv[2] != corner && fv[3] != corner) continue;
                Face f = face_of(mesh.cell_halffaces(c)[k]);
                if (mesh.is_live(f) && mesh.is_boundary(f) && std::find(around.begin(), around.end(), f) == around.end()) around.push_back(f);
            }
        }
        if (around.size() < 2) continue;
        group.assign(around.size(), -1);
        int groups = 0;
        for (std::size_t s = 0; s < around.size(); ++s) {
            if (group[s] >= 0) continue;
            group[s] = groups;
            std::vector<std::size_t> stack{s};
            while (!stack.empty()) {
                std::size_t a = stack.back();
                stack.pop_back();
                auto ea = mesh.face_edges(around[a]);
                for (std::size_t b = 0; b < around.size(); ++b) {
                    if (group[b] >= 0) continue;
                    auto eb = mesh.face_edges(around[b]);
                    bool shares = false;
                    for (Edge x : ea) {
                        const auto& xv = mesh.edge_vertices(x);
                        if (xv[0] != v && xv[1] != v) continue;
                        if (std::find(eb.begin(), eb.end(), x) != eb.end()) shares = true;
                    }
                    if (shares) { group[b] = groups; stack.push_back(b); }
                }
            }
            ++groups;
        }
        if (groups > 1) rec.add(CheckIssueKind::non_manifold_vertex, "boundary vertex ", v.idx(), " has ", groups, " separate fans of boundary faces");
    }
}

void check_geometry(const HexMesh& mesh, Recorder& rec) {
    for (Vertex v : mesh.vertices()) {
        const Vec3& p = mesh.position(v);
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
            rec.add(CheckIssueKind::non_finite_position, "vertex ", v.idx(), " has non-finite coordinates");
    }
    for (Cell c : mesh.cells()) {
        auto p = mesh.cell_points(c);
        bool degenerate = false;
        for (int e = 0; e < 12 && !degenerate; ++e)
            degenerate = p[hex_tables::edge_vertices[e][0]] == p[hex_tables::edge_vertices[e][1]];
        if (degenerate) { rec.add(CheckIssueKind::degenerate_cell, "cell ", c.idx(), " has an edge of zero length"); continue; }
        double jacobian = hex_jacobian(p);
        if (!(jacobian > 0)) rec.add(CheckIssueKind::inverted_cell, "cell ", c.idx(), " is inverted (minimum Jacobian ", jacobian, ")");
    }
}

}  // namespace

CheckReport check(const HexMesh& mesh, const CheckOptions& options) {
    CheckReport report;
    Recorder rec(report, options.max_messages);
    check_topology(mesh, rec);
    check_boundary(mesh, rec);
    if (options.geometry) check_geometry(mesh, rec);
    return report;
}

}  // namespace hexsheet
