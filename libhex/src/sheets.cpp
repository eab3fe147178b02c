#include "hexsheet/hex/sheets.h"

#include <algorithm>
#include <unordered_set>

#include "hexsheet/hex/hex_tables.h"

namespace hexsheet {

namespace {

/// The edge opposite to position `pos` in face f.
Edge opposite_edge(const HexMesh& mesh, Face f, int pos) { return edge_of(mesh.face_halfedges(f)[(pos + 2) % 4]); }

/// One representative local edge per direction: 0 (0-1, direction 0), 3 (3-0, direction 1), 8 (0-4, direction 2).
constexpr std::array<int, 3> representative_edge{0, 3, 8};

/// The edge of cell c joining local vertices a and b, found through the face that holds it.
Edge cell_edge(const HexMesh& mesh, Cell c, int local_edge) {
    const auto& vs = mesh.cell_vertices(c);
    Vertex a = vs[hex_tables::edge_vertices[local_edge][0]], b = vs[hex_tables::edge_vertices[local_edge][1]];
    Face f = face_of(mesh.cell_halffaces(c)[hex_tables::edge_faces[local_edge][0]]);
    for (HalfEdge h : mesh.face_halfedges(f)) {
        const auto& ev = mesh.edge_vertices(edge_of(h));
        if ((ev[0] == a && ev[1] == b) || (ev[0] == b && ev[1] == a)) return edge_of(h);
    }
    return Edge();
}

}  // namespace

SheetSet compute_sheets(const HexMesh& mesh) {
    SheetSet out;
    out.edge_sheet.resize(mesh.edge_slots(), -1);
    out.cell_sheets.resize(mesh.cell_slots(), {-1, -1, -1});
    std::vector<Edge> stack;
    for (Edge seed : mesh.edges()) {
        if (out.edge_sheet[seed] >= 0) continue;
        Sheet sheet;
        sheet.id = static_cast<std::int32_t>(out.sheets.size());
        out.edge_sheet[seed] = sheet.id;
        stack.assign(1, seed);
        while (!stack.empty()) {
            Edge e = stack.back();
            stack.pop_back();
            sheet.edges.push_back(e);
            for (auto it = mesh.edge_faces(e).begin(); it != mesh.edge_faces(e).end(); ++it) {
                Face f = *it;
                if (!sheet.boundary && mesh.is_boundary(f)) sheet.boundary = true;
                Edge o = opposite_edge(mesh, f, it.local_index());
                if (out.edge_sheet[o] < 0) {
                    out.edge_sheet[o] = sheet.id;
                    stack.push_back(o);
                }
            }
        }
        std::sort(sheet.edges.begin(), sheet.edges.end());
        out.sheets.push_back(std::move(sheet));
    }
    for (Cell c : mesh.cells()) {
        auto& ids = out.cell_sheets[c];
        for (int d = 0; d < 3; ++d) ids[d] = out.edge_sheet[cell_edge(mesh, c, representative_edge[d])];
        for (int d = 0; d < 3; ++d) {
            bool repeated = false;
            for (int e = 0; e < d; ++e) repeated = repeated || ids[e] == ids[d];
            if (repeated) { out.sheets[static_cast<std::size_t>(ids[d])].self_intersecting = true; continue; }
            out.sheets[static_cast<std::size_t>(ids[d])].hexes.push_back(c);
        }
    }
    return out;
}

Sheet sheet_of_edge(const HexMesh& mesh, Edge seed) {
    mesh.require(seed);
    Sheet sheet;
    std::unordered_set<std::int32_t> in_sheet{seed.idx()};
    std::vector<Edge> stack{seed};
    std::unordered_set<std::int32_t> hexes;
    while (!stack.empty()) {
        Edge e = stack.back();
        stack.pop_back();
        sheet.edges.push_back(e);
        for (auto it = mesh.edge_faces(e).begin(); it != mesh.edge_faces(e).end(); ++it) {
            Face f = *it;
            if (mesh.is_boundary(f)) sheet.boundary = true;
            for (Cell c : mesh.face_cells(f)) if (c.is_valid()) hexes.insert(c.idx());
            Edge o = opposite_edge(mesh, f, it.local_index());
            if (in_sheet.insert(o.idx()).second) stack.push_back(o);
        }
    }
    std::sort(sheet.edges.begin(), sheet.edges.end());
    for (std::int32_t h : hexes) {
        Cell c(h);
        sheet.hexes.push_back(c);
        int directions = 0;
        for (int d = 0; d < 3; ++d) directions += in_sheet.count(cell_edge(mesh, c, representative_edge[d]).idx()) ? 1 : 0;
        if (directions > 1) sheet.self_intersecting = true;
    }
    std::sort(sheet.hexes.begin(), sheet.hexes.end());
    return sheet;
}

Property<Edge, int> store_sheet_ids(HexMesh& mesh, const SheetSet& sheets, const std::string& name) {
    auto existing = mesh.find_property<Edge, int>(name);
    Property<Edge, int> p = existing ? *existing : mesh.add_property<Edge, int>(name, -1);
    for (Edge e : mesh.edges()) p[e] = sheets.edge_sheet[e];
    return p;
}

}  // namespace hexsheet
