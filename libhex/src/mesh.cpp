#include "hexsheet/hex/mesh.h"

#include <algorithm>
#include <stdexcept>
#include <sstream>
#include <string>

#include "hexsheet/hex/hex_tables.h"

namespace hexsheet {

namespace {

constexpr std::int32_t no_slot = -1;

/// Removes `slot` from an intrusive list whose head is `head` and whose links are next[slot / N][slot % N].
template <std::size_t N>
void list_remove(std::int32_t& head, std::vector<std::array<std::int32_t, N>>& next, std::int32_t slot) {
    std::int32_t* link = &head;
    while (*link != slot) {
        if (*link < 0) return;  // not in the list: nothing to do (kept robust for batch deletion)
        link = &next[static_cast<std::size_t>(*link) / N][static_cast<std::size_t>(*link) % N];
    }
    *link = next[static_cast<std::size_t>(slot) / N][static_cast<std::size_t>(slot) % N];
}

[[noreturn]] void misuse(const std::string& what) { throw std::invalid_argument(what); }

template <typename H>
std::string describe(H h, std::size_t slots, bool deleted) {
    std::ostringstream s;
    s << h << (h.idx() < 0 ? " is invalid" : static_cast<std::size_t>(h.idx()) >= slots ? " is out of range" : deleted ? " is deleted" : "");
    return s.str();
}

}  // namespace

HexMesh::HexMesh() { create_builtins(); }

HexMesh::HexMesh(const HexMesh& other)
    : vertex_props_(other.vertex_props_), edge_props_(other.edge_props_), face_props_(other.face_props_),
      cell_props_(other.cell_props_), live_vertices_(other.live_vertices_), live_edges_(other.live_edges_),
      live_faces_(other.live_faces_), live_cells_(other.live_cells_) {
    bind_builtins();
}

HexMesh& HexMesh::operator=(const HexMesh& other) {
    if (this != &other) {
        HexMesh copy(other);
        *this = std::move(copy);
    }
    return *this;
}

HexMesh::HexMesh(HexMesh&& other) noexcept { *this = std::move(other); }

HexMesh& HexMesh::operator=(HexMesh&& other) noexcept {
    if (this == &other) return *this;
    vertex_props_ = std::move(other.vertex_props_);
    edge_props_ = std::move(other.edge_props_);
    face_props_ = std::move(other.face_props_);
    cell_props_ = std::move(other.cell_props_);
    live_vertices_ = other.live_vertices_;
    live_edges_ = other.live_edges_;
    live_faces_ = other.live_faces_;
    live_cells_ = other.live_cells_;
    // The property arrays moved with their addresses, so the handles can be taken over as they are.
    positions_ = other.positions_; vertex_deleted_ = other.vertex_deleted_;
    vertex_first_cell_ = other.vertex_first_cell_; vertex_first_edge_ = other.vertex_first_edge_;
    edge_vertices_ = other.edge_vertices_; edge_next_slot_ = other.edge_next_slot_;
    edge_first_face_ = other.edge_first_face_; edge_deleted_ = other.edge_deleted_;
    face_halfedges_ = other.face_halfedges_; face_next_slot_ = other.face_next_slot_;
    face_cells_ = other.face_cells_; face_deleted_ = other.face_deleted_;
    cell_vertices_ = other.cell_vertices_; cell_halffaces_ = other.cell_halffaces_;
    cell_next_slot_ = other.cell_next_slot_; cell_deleted_ = other.cell_deleted_;
    // Leave `other` a valid empty mesh.
    other.vertex_props_ = {}; other.edge_props_ = {}; other.face_props_ = {}; other.cell_props_ = {};
    other.live_vertices_ = other.live_edges_ = other.live_faces_ = other.live_cells_ = 0;
    other.create_builtins();
    return *this;
}

void HexMesh::create_builtins() {
    positions_ = vertex_props_.add<Vec3>("position", Vec3{}, true);
    vertex_deleted_ = vertex_props_.add<std::uint8_t>("hexsheet:deleted", 0, true);
    vertex_first_cell_ = vertex_props_.add<std::int32_t>("hexsheet:first_cell_slot", no_slot, true);
    vertex_first_edge_ = vertex_props_.add<std::int32_t>("hexsheet:first_edge_slot", no_slot, true);
    edge_vertices_ = edge_props_.add<std::array<Vertex, 2>>("hexsheet:vertices", {}, true);
    edge_next_slot_ = edge_props_.add<std::array<std::int32_t, 2>>("hexsheet:next_slot", {no_slot, no_slot}, true);
    edge_first_face_ = edge_props_.add<std::int32_t>("hexsheet:first_face_slot", no_slot, true);
    edge_deleted_ = edge_props_.add<std::uint8_t>("hexsheet:deleted", 0, true);
    face_halfedges_ = face_props_.add<std::array<HalfEdge, 4>>("hexsheet:halfedges", {}, true);
    face_next_slot_ = face_props_.add<std::array<std::int32_t, 4>>("hexsheet:next_slot", {no_slot, no_slot, no_slot, no_slot}, true);
    face_cells_ = face_props_.add<std::array<Cell, 2>>("hexsheet:cells", {}, true);
    face_deleted_ = face_props_.add<std::uint8_t>("hexsheet:deleted", 0, true);
    cell_vertices_ = cell_props_.add<std::array<Vertex, 8>>("hexsheet:vertices", {}, true);
    cell_halffaces_ = cell_props_.add<std::array<HalfFace, 6>>("hexsheet:halffaces", {}, true);
    std::array<std::int32_t, 8> none;
    none.fill(no_slot);
    cell_next_slot_ = cell_props_.add<std::array<std::int32_t, 8>>("hexsheet:next_slot", none, true);
    cell_deleted_ = cell_props_.add<std::uint8_t>("hexsheet:deleted", 0, true);
}

void HexMesh::bind_builtins() {
    positions_ = *vertex_props_.find<Vec3>("position");
    vertex_deleted_ = *vertex_props_.find<std::uint8_t>("hexsheet:deleted");
    vertex_first_cell_ = *vertex_props_.find<std::int32_t>("hexsheet:first_cell_slot");
    vertex_first_edge_ = *vertex_props_.find<std::int32_t>("hexsheet:first_edge_slot");
    edge_vertices_ = *edge_props_.find<std::array<Vertex, 2>>("hexsheet:vertices");
    edge_next_slot_ = *edge_props_.find<std::array<std::int32_t, 2>>("hexsheet:next_slot");
    edge_first_face_ = *edge_props_.find<std::int32_t>("hexsheet:first_face_slot");
    edge_deleted_ = *edge_props_.find<std::uint8_t>("hexsheet:deleted");
    face_halfedges_ = *face_props_.find<std::array<HalfEdge, 4>>("hexsheet:halfedges");
    face_next_slot_ = *face_props_.find<std::array<std::int32_t, 4>>("hexsheet:next_slot");
    face_cells_ = *face_props_.find<std::array<Cell, 2>>("hexsheet:cells");
    face_deleted_ = *face_props_.find<std::uint8_t>("hexsheet:deleted");
    cell_vertices_ = *cell_props_.find<std::array<Vertex, 8>>("hexsheet:vertices");
    cell_halffaces_ = *cell_props_.find<std::array<HalfFace, 6>>("hexsheet:halffaces");
    cell_next_slot_ = *cell_props_.find<std::array<std::int32_t, 8>>("hexsheet:next_slot");
    cell_deleted_ = *cell_props_.find<std::uint8_t>("hexsheet:deleted");
}

void HexMesh::reserve(std::size_t vertices, std::size_t cells) {
    vertex_props_.reserve(vertices);
    edge_props_.reserve(3 * cells + 3 * vertices / 2);
    face_props_.reserve(3 * cells + cells / 2);
    cell_props_.reserve(cells);
}

void HexMesh::shrink_to_fit() {
    vertex_props_.shrink_to_fit();
    edge_props_.shrink_to_fit();
    face_props_.shrink_to_fit();
    cell_props_.shrink_to_fit();
}

void HexMesh::require(Vertex v) const { if (!is_live(v)) misuse("vertex " + describe(v, vertex_slots(), v.is_valid() && static_cast<std::size_t>(v.idx()) < vertex_slots() && is_deleted(v))); }
void HexMesh::require(Edge e) const { if (!is_live(e)) misuse("edge " + describe(e, edge_slots(), e.is_valid() && static_cast<std::size_t>(e.idx()) < edge_slots() && is_deleted(e))); }
void HexMesh::require(Face f) const { if (!is_live(f)) misuse("face " + describe(f, face_slots(), f.is_valid() && static_cast<std::size_t>(f.idx()) < face_slots() && is_deleted(f))); }
void HexMesh::require(Cell c) const { if (!is_live(c)) misuse("cell " + describe(c, cell_slots(), c.is_valid() && static_cast<std::size_t>(c.idx()) < cell_slots() && is_deleted(c))); }

std::array<Vec3, 8> HexMesh::cell_points(Cell c) const {
    const auto& vs = cell_vertices_[c];
    std::array<Vec3, 8> p;
    for (int i = 0; i < 8; ++i) p[i] = positions_[vs[i]];
    return p;
}

Vec3 HexMesh::cell_centre(Cell c) const {
    Vec3 sum;
    for (Vertex v : cell_vertices_[c]) sum += positions_[v];
    return sum / 8.0;
}

std::array<Face, 6> HexMesh::cell_faces(Cell c) const {
    std::array<Face, 6> out;
    for (int i = 0; i < 6; ++i) out[i] = face_of(cell_halffaces_[c][i]);
    return out;
}

std::array<Edge, 12> HexMesh::cell_edges(Cell c) const {
    std::array<Edge, 12> out;
    const auto& vs = cell_vertices_[c];
    for (int e = 0; e < 12; ++e) {
        Vertex a = vs[hex_tables::edge_vertices[e][0]], b = vs[hex_tables::edge_vertices[e][1]];
        Face f = face_of(cell_halffaces_[c][hex_tables::edge_faces[e][0]]);
        for (HalfEdge h : face_halfedges_[f]) {
            const auto& ev = edge_vertices_[edge_of(h)];
            if ((ev[0] == a && ev[1] == b) || (ev[0] == b && ev[1] == a)) { out[e] = edge_of(h); break; }
        }
    }
    return out;
}

std::array<Cell, 6> HexMesh::cell_neighbors(Cell c) const {
    std::array<Cell, 6> out;
    for (int i = 0; i < 6; ++i) out[i] = halfface_cell(opposite(cell_halffaces_[c][i]));
    return out;
}

std::array<Vertex, 4> HexMesh::face_vertices(Face f) const {
    std::array<Vertex, 4> out;
    for (int i = 0; i < 4; ++i) out[i] = from_vertex(face_halfedges_[f][i]);
    return out;
}

std::array<Vertex, 4> HexMesh::halfface_vertices(HalfFace h) const {
    auto v = face_vertices(face_of(h));
    if (side_of(h) == 1) return {v[0], v[3], v[2], v[1]};
    return v;
}

std::array<Edge, 4> HexMesh::face_edges(Face f) const {
    std::array<Edge, 4> out;
    for (int i = 0; i < 4; ++i) out[i] = edge_of(face_halfedges_[f][i]);
    return out;
}

HalfFace HexMesh::boundary_halfface(Face f) const {
    const auto& fc = face_cells_[f];
    if (fc[0].is_valid() && !fc[1].is_valid()) return half_face(f, 0);
    if (fc[1].is_valid() && !fc[0].is_valid()) return half_face(f, 1);
    return HalfFace();
}

bool HexMesh::is_boundary(Edge e) const {
    for (Face f : edge_faces(e)) if (is_boundary(f)) return true;
    return false;
}

bool HexMesh::is_boundary(Vertex v) const {
    for (auto it = vertex_cells(v).begin(); it != vertex_cells(v).end(); ++it) {
        Cell c = *it;
        int corner = it.local_index();
        for (int k = 0; k < 6; ++k) {
            const auto& fv = hex_tables::face_vertices[k];
            if (fv[0] != corner && fv[1] != corner && fv[2] != corner && fv[3] != corner) continue;
            if (is_boundary(face_of(cell_halffaces_[c][k]))) return true;
        }
    }
    return false;
}

Edge HexMesh::find_edge(Vertex a, Vertex b) const {
    for (auto it = vertex_edges(a).begin(); it != vertex_edges(a).end(); ++it) {
        Edge e = *it;
        if (edge_vertices_[e][1 - it.local_index()] == b) return e;
    }
    return Edge();
}

Face HexMesh::find_face(const std::array<Vertex, 4>& vertices) const {
    auto sorted = vertices;
    std::sort(sorted.begin(), sorted.end());
    for (int i = 1; i < 4; ++i) {
        Edge e = find_edge(vertices[0], vertices[i]);
        if (!e.is_valid()) continue;
        for (Face f : edge_faces(e)) {
            auto fv = face_vertices(f);
            std::sort(fv.begin(), fv.end());
            if (fv == sorted) return f;
        }
    }
    return Face();
}

int HexMesh::local_vertex_index(Cell c, Vertex v) const {
    const auto& vs = cell_vertices_[c];
    for (int i = 0; i < 8; ++i) if (vs[i] == v) return i;
    return -1;
}

int HexMesh::local_face_index(Cell c, Face f) const {
    for (int i = 0; i < 6; ++i) if (face_of(cell_halffaces_[c][i]) == f) return i;
    return -1;
}

std::vector<Cell> HexMesh::edge_cells(Edge e) const {
    std::vector<Cell> out;
    // Start at a boundary face if there is one, so an open fan is walked from one end.
    Face start;
    for (Face f : edge_faces(e)) {
        if (!start.is_valid()) start = f;
        if (is_boundary(f)) { start = f; break; }
    }
    if (!start.is_valid()) return out;
    HalfFace h = is_boundary(start) ? boundary_halfface(start) : half_face(start, 0);
    const Vertex a = edge_vertices_[e][0], b = edge_vertices_[e][1];
    Face first_face = start;
    const std::size_t valence = edge_faces(e).size();
    while (true) {
        Cell c = halfface_cell(h);
        if (!c.is_valid()) break;
        if (!out.empty() && c == out.front()) break;  // closed fan
        out.push_back(c);
        int la = local_vertex_index(c, a), lb = local_vertex_index(c, b);
        int le = hex_tables::edge_between(la, lb);
        Face current = face_of(h);
        Face f0 = face_of(cell_halffaces_[c][hex_tables::edge_faces[le][0]]);
        Face f1 = face_of(cell_halffaces_[c][hex_tables::edge_faces[le][1]]);
        Face next = f0 == current ? f1 : f0;
        HalfFace out_of_c = cell_halffaces_[c][f0 == current ? hex_tables::edge_faces[le][1] : hex_tables::edge_faces[le][0]];
        if (next == first_face) break;
        h = opposite(out_of_c);
        if (out.size() > valence + 1) break;  // guard against corrupt adjacency
    }
    return out;
}

Vertex HexMesh::add_vertex(const Vec3& p) {
    Vertex v(static_cast<std::int32_t>(vertex_props_.size()));
    if (vertex_props_.size() >= static_cast<std::size_t>(INT32_MAX)) misuse("too many vertices for 32-bit handles");
    vertex_props_.resize(vertex_props_.size() + 1);
    positions_[v] = p;
    ++live_vertices_;
    return v;
}

Edge HexMesh::add_edge(Vertex a, Vertex b) {
    // Incidence slots are 2 * edge + end in 32 bits.
    if (edge_props_.size() >= static_cast<std::size_t>(INT32_MAX / 2)) misuse("too many edges for 32-bit handles");
    Edge e(static_cast<std::int32_t>(edge_props_.size()));
    edge_props_.resize(edge_props_.size() + 1);
    edge_vertices_[e] = {a, b};
    edge_next_slot_[e] = {vertex_first_edge_[a], vertex_first_edge_[b]};
    vertex_first_edge_[a] = 2 * e.idx();
    vertex_first_edge_[b] = 2 * e.idx() + 1;
    ++live_edges_;
    return e;
}

Face HexMesh::add_face(const std::array<Vertex, 4>& cycle) {
    // Incidence slots are 4 * face + position in 32 bits.
    if (face_props_.size() >= static_cast<std::size_t>(INT32_MAX / 4)) misuse("too many faces for 32-bit handles");
    Face f(static_cast<std::int32_t>(face_props_.size()));
    face_props_.resize(face_props_.size() + 1);
    for (int i = 0; i < 4; ++i) {
        Vertex a = cycle[i], b = cycle[(i + 1) % 4];
        Edge e = find_edge(a, b);
        if (!e.is_valid()) e = add_edge(a, b);
        face_halfedges_[f][i] = half_edge(e, edge_vertices_[e][0] == a ? 0 : 1);
        face_next_slot_[f][i] = edge_first_face_[e];
        edge_first_face_[e] = 4 * f.idx() + i;
    }
    ++live_faces_;
    return f;
}

Cell HexMesh::add_cell(const std::array<Vertex, 8>& vertices) {
    for (int i = 0; i < 8; ++i) {
        if (!is_live(vertices[i])) misuse("add_cell: corner " + std::to_string(i) + ": vertex " + describe(vertices[i], vertex_slots(), vertices[i].is_valid() && static_cast<std::size_t>(vertices[i].idx()) < vertex_slots()));
        for (int j = 0; j < i; ++j)
            if (vertices[i] == vertices[j])
                misuse("add_cell: corners " + std::to_string(j) + " and " + std::to_string(i) + " are the same vertex " + std::to_string(vertices[i].idx()));
    }
    if (cell_props_.size() >= static_cast<std::size_t>(INT32_MAX / 8)) misuse("too many cells for 32-bit handles");
    // Plan every face before changing anything, so a refusal leaves the mesh as it was.
    std::array<Face, 6> existing;
    std::array<int, 6> sides{};
    std::array<std::array<Vertex, 4>, 6> cycles;
    for (int k = 0; k < 6; ++k) {
        for (int i = 0; i < 4; ++i) cycles[k][i] = vertices[hex_tables::face_vertices[k][i]];
        // A face on these four vertices holds the edge c0-c1 or c0-c3 (c0 has two neighbours in
        // the quad), so those two edges' faces are all that need looking at.
        Face f;
        for (Vertex other : {cycles[k][1], cycles[k][3]}) {
            Edge e = find_edge(cycles[k][0], other);
            if (!e.is_valid()) continue;
            for (Face g : edge_faces(e)) {
                const auto& he = face_halfedges_[g];
                int matches = 0;
                for (int i = 0; i < 4; ++i) {
                    Vertex w = from_vertex(he[i]);
                    matches += (w == cycles[k][0] || w == cycles[k][1] || w == cycles[k][2] || w == cycles[k][3]) ? 1 : 0;
                }
                if (matches == 4) { f = g; break; }
            }
            if (f.is_valid()) break;
        }
        existing[k] = f;
        if (!f.is_valid()) continue;
        auto stored = face_vertices(f);
        int p = 0;
        while (stored[p] != cycles[k][0]) ++p;
        const bool same = stored[(p + 1) % 4] == cycles[k][1] && stored[(p + 2) % 4] == cycles[k][2];
        const bool reversed = stored[(p + 3) % 4] == cycles[k][1] && stored[(p + 2) % 4] == cycles[k][2];
        if (!same && !reversed)
            misuse("add_cell: local face " + std::to_string(k) + " has the vertices of face " + std::to_string(f.idx()) +
                   " in another cyclic order (the cells would cross)");
        int side = same ? 0 : 1;
        sides[k] = side;
        const auto& fc = face_cells_[f];
        if (fc[0].is_valid() && fc[1].is_valid())
            misuse("add_cell: face " + std::to_string(f.idx()) + " (local face " + std::to_string(k) + ") already has two cells (" +
                   std::to_string(fc[0].idx()) + ", " + std::to_string(fc[1].idx()) + "); a third would make the mesh non-conformal");
        if (fc[side].is_valid())
            misuse("add_cell: local face " + std::to_string(k) + " would use face " + std::to_string(f.idx()) + " with the same orientation as cell " +
                   std::to_string(fc[side].idx()) + " (the cells overlap, or one is mirrored)");
    }
    Cell c(static_cast<std::int32_t>(cell_props_.size()));
    cell_props_.resize(cell_props_.size() + 1);
    cell_vertices_[c] = vertices;
    for (int i = 0; i < 8; ++i) {
        cell_next_slot_[c][i] = vertex_first_cell_[vertices[i]];
        vertex_first_cell_[vertices[i]] = 8 * c.idx() + i;
    }
    for (int k = 0; k < 6; ++k) {
        Face f = existing[k];
        int side = sides[k];
        if (!f.is_valid()) { f = add_face(cycles[k]); side = 0; }
        cell_halffaces_[c][k] = half_face(f, side);
        face_cells_[f][side] = c;
    }
    ++live_cells_;
    return c;
}

void HexMesh::unlink_edge(Edge e) {
    const auto& ev = edge_vertices_[e];
    list_remove(vertex_first_edge_[ev[0]], edge_next_slot_.raw(), 2 * e.idx());
    list_remove(vertex_first_edge_[ev[1]], edge_next_slot_.raw(), 2 * e.idx() + 1);
    edge_deleted_[e] = 1;
    --live_edges_;
}

void HexMesh::unlink_face(Face f) {
    for (int i = 0; i < 4; ++i) {
        Edge e = edge_of(face_halfedges_[f][i]);
        list_remove(edge_first_face_[e], face_next_slot_.raw(), 4 * f.idx() + i);
    }
    face_deleted_[f] = 1;
    --live_faces_;
    for (int i = 0; i < 4; ++i) {
        Edge e = edge_of(face_halfedges_[f][i]);
        if (!edge_deleted_[e] && edge_first_face_[e] == no_slot) unlink_edge(e);
    }
}

void HexMesh::unlink_cell(Cell c) {
    const auto vs = cell_vertices_[c];
    for (int i = 0; i < 8; ++i) list_remove(vertex_first_cell_[vs[i]], cell_next_slot_.raw(), 8 * c.idx() + i);
    for (HalfFace h : cell_halffaces_[c]) {
        Face f = face_of(h);
        face_cells_[f][side_of(h)] = Cell();
        if (!face_cells_[f][0].is_valid() && !face_cells_[f][1].is_valid()) unlink_face(f);
    }
    cell_deleted_[c] = 1;
    --live_cells_;
}

void HexMesh::delete_cell(Cell c, const DeleteOptions& options) {
    require(c);
    const auto vs = cell_vertices_[c];
    unlink_cell(c);
    if (options.delete_isolated_vertices)
        for (Vertex v : vs)
            if (!vertex_deleted_[v] && vertex_first_cell_[v] == no_slot && vertex_first_edge_[v] == no_slot) {
                vertex_deleted_[v] = 1;
                --live_vertices_;
            }
}

void HexMesh::delete_cells(std::span<const Cell> cells, const DeleteOptions& options) {
    for (Cell c : cells) require(c);  // all live before anything changes (duplicates are live too)
    for (Cell c : cells)
        if (!cell_deleted_[c]) delete_cell(c, options);
}

void HexMesh::delete_vertex(Vertex v) {
    require(v);
    if (vertex_first_cell_[v] != no_slot) misuse("delete_vertex: vertex " + std::to_string(v.idx()) + " is used by a cell");
    vertex_deleted_[v] = 1;
    --live_vertices_;
}

namespace {
std::vector<std::int32_t> kept_of(const std::vector<std::uint8_t>& deleted, std::vector<std::int32_t>& map) {
    std::vector<std::int32_t> kept;
    kept.reserve(deleted.size());
    map.assign(deleted.size(), -1);
    for (std::size_t i = 0; i < deleted.size(); ++i)
        if (!deleted[i]) { map[i] = static_cast<std::int32_t>(kept.size()); kept.push_back(static_cast<std::int32_t>(i)); }
    return kept;
}
}  // namespace

GarbageMaps HexMesh::collect_garbage() {
    std::vector<std::int32_t> vmap, emap, fmap, cmap;
    auto vkept = kept_of(vertex_deleted_.raw(), vmap);
    auto ekept = kept_of(edge_deleted_.raw(), emap);
    auto fkept = kept_of(face_deleted_.raw(), fmap);
    auto ckept = kept_of(cell_deleted_.raw(), cmap);
    vertex_props_.compact(vkept);
    edge_props_.compact(ekept);
    face_props_.compact(fkept);
    cell_props_.compact(ckept);
    auto remap_vertex = [&](Vertex v) { return v.is_valid() ? Vertex(vmap[static_cast<std::size_t>(v.idx())]) : v; };
    for (auto& ev : edge_vertices_.raw()) for (auto& v : ev) v = remap_vertex(v);
    for (auto& hs : face_halfedges_.raw())
        for (auto& h : hs) h = half_edge(Edge(emap[static_cast<std::size_t>(edge_of(h).idx())]), side_of(h));
    for (auto& cs : face_cells_.raw())
        for (auto& c : cs) c = c.is_valid() ? Cell(cmap[static_cast<std::size_t>(c.idx())]) : c;
    for (auto& vs : cell_vertices_.raw()) for (auto& v : vs) v = remap_vertex(v);
    for (auto& hs : cell_halffaces_.raw())
        for (auto& h : hs) h = half_face(Face(fmap[static_cast<std::size_t>(face_of(h).idx())]), side_of(h));
    rebuild_incidence();

    GarbageMaps maps;
    maps.vertices.resize(vmap.size());
    for (std::size_t i = 0; i < vmap.size(); ++i) maps.vertices[Vertex(static_cast<std::int32_t>(i))] = Vertex(vmap[i]);
    maps.edges.resize(emap.size());
    for (std::size_t i = 0; i < emap.size(); ++i) maps.edges[Edge(static_cast<std::int32_t>(i))] = Edge(emap[i]);
    maps.faces.resize(fmap.size());
    for (std::size_t i = 0; i < fmap.size(); ++i) maps.faces[Face(static_cast<std::int32_t>(i))] = Face(fmap[i]);
    maps.cells.resize(cmap.size());
    for (std::size_t i = 0; i < cmap.size(); ++i) maps.cells[Cell(static_cast<std::int32_t>(i))] = Cell(cmap[i]);
    return maps;
}

void HexMesh::rebuild_incidence() {
    for (auto& s : vertex_first_cell_.raw()) s = no_slot;
    for (auto& s : vertex_first_edge_.raw()) s = no_slot;
    for (auto& s : edge_first_face_.raw()) s = no_slot;
    // Link in decreasing order so that every list comes out in increasing order of its items.
    for (std::int32_t e = static_cast<std::int32_t>(edge_slots()) - 1; e >= 0; --e) {
        Edge h(e);
        for (int k = 0; k < 2; ++k) {
            Vertex v = edge_vertices_[h][k];
            edge_next_slot_[h][k] = vertex_first_edge_[v];
            vertex_first_edge_[v] = 2 * e + k;
        }
    }
    for (std::int32_t f = static_cast<std::int32_t>(face_slots()) - 1; f >= 0; --f) {
        Face h(f);
        for (int k = 0; k < 4; ++k) {
            Edge e = edge_of(face_halfedges_[h][k]);
            face_next_slot_[h][k] = edge_first_face_[e];
            edge_first_face_[e] = 4 * f + k;
        }
    }
    for (std::int32_t c = static_cast<std::int32_t>(cell_slots()) - 1; c >= 0; --c) {
        Cell h(c);
        for (int k = 0; k < 8; ++k) {
            Vertex v = cell_vertices_[h][k];
            cell_next_slot_[h][k] = vertex_first_cell_[v];
            vertex_first_cell_[v] = 8 * c + k;
        }
    }
}

}  // namespace hexsheet
