#include "hexsheet/sheet/doublets.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "hexsheet/hex/hex_tables.h"
#include "hexsheet/sheet/collapse_chord.h"
#include "hexsheet/sheet/pillow.h"

namespace hexsheet {

namespace {

/// Area-weighted normal of a half-face (Newell's method on its cycle).
Vec3 normal_of(const HexMesh& mesh, HalfFace h) {
    auto vs = mesh.halfface_vertices(h);
    Vec3 n;
    for (int i = 0; i < 4; ++i) n += cross(mesh.position(vs[i]), mesh.position(vs[(i + 1) % 4]));
    return n;
}

}  // namespace

std::vector<Doublet> find_doublets(const HexMesh& mesh, const DoubletOptions& options) {
    std::vector<Doublet> out;
    for (Edge e : mesh.edges()) {
        if (mesh.is_boundary(e)) continue;
        auto cells = mesh.edge_cells(e);
        if (cells.size() == 2) {
            Doublet d;
            d.interior = true;
            d.edge = e;
            d.hexes = {std::min(cells[0], cells[1]), std::max(cells[0], cells[1])};
            out.push_back(d);
        }
    }
    const double threshold = options.min_dihedral_degrees;
    for (Cell c : mesh.cells()) {
        const auto& hs = mesh.cell_halffaces(c);
        for (int le = 0; le < 12; ++le) {
            int fa = hex_tables::edge_faces[static_cast<std::size_t>(le)][0], fb = hex_tables::edge_faces[static_cast<std::size_t>(le)][1];
            if (!mesh.is_boundary(face_of(hs[static_cast<std::size_t>(fa)])) || !mesh.is_boundary(face_of(hs[static_cast<std::size_t>(fb)]))) continue;
            Vec3 na = normal_of(mesh, hs[static_cast<std::size_t>(fa)]), nb = normal_of(mesh, hs[static_cast<std::size_t>(fb)]);
            double la = length(na), lb = length(nb);
            if (la == 0 || lb == 0) continue;
            double cosine = std::clamp(dot(na, nb) / (la * lb), -1.0, 1.0);
            // Outward normals at a right-angled hex edge are 90° apart; the hex's own angle is
            // 180° minus the angle between them.
            double dihedral = 180.0 - std::acos(cosine) * 180.0 / std::numbers::pi;
            if (dihedral > threshold) {
                Doublet d;
                d.edge = mesh.cell_edges(c)[static_cast<std::size_t>(le)];
                d.hexes = {c, Cell()};
                d.dihedral_degrees = dihedral;
                out.push_back(d);
            }
        }
    }
    return out;
}

namespace {

/// The boundary face collapse of a boundary doublet: the chord along the doublet edge, merging
/// in each of its quads the corner on the flat edge with its diagonal opposite.
Result<CollapseReport> collapse_boundary_doublet(HexMesh& mesh, const Doublet& d) {
    Cell c = d.hexes[0];
    const auto& ev = mesh.edge_vertices(d.edge);
    int a = mesh.local_vertex_index(c, ev[0]), b = mesh.local_vertex_index(c, ev[1]);
    int direction = hex_tables::edge_direction[static_cast<std::size_t>(hex_tables::edge_between(a, b))];
    // The pair of faces whose normal runs along the edge: the chord's cross-sections.
    int local_face = 0;
    while (hex_tables::face_normal_direction[static_cast<std::size_t>(local_face)] != direction) ++local_face;
    Face f = face_of(mesh.cell_halffaces(c)[static_cast<std::size_t>(local_face)]);
    auto fv = mesh.face_vertices(f);
    int corner = 0;
    while (fv[static_cast<std::size_t>(corner)] != ev[0] && fv[static_cast<std::size_t>(corner)] != ev[1]) ++corner;
    CollapseOptions options;
    options.diagonal = corner % 2;  // the diagonal through the flat edge's corner
    return collapse_chord(mesh, f, options);
}

}  // namespace

DoubletFixReport fix_doublets(HexMesh& mesh, DoubletFix method, const DoubletOptions& options) {
    DoubletFixReport report;
    std::vector<Doublet> doublets = find_doublets(mesh, options);
    report.found = doublets.size();
    const std::size_t limit = 4 * doublets.size() + 4;
    while (!doublets.empty() && report.operations < limit) {
        bool progress = false;
        report.refused.clear();  // only the last pass's refusals are still true
        for (const Doublet& d : doublets) {
            if (!mesh.is_live(d.edge) || !mesh.is_live(d.hexes[0])) continue;
            Status done = Ok{};
            if (d.interior) {
                std::vector<Cell> one{d.hexes[0]};
                auto r = pillow(mesh, one);
                if (!r) done = r.error();
            } else if (method == DoubletFix::pillow) {
                std::vector<Cell> all(mesh.cells().begin(), mesh.cells().end());
                auto r = pillow(mesh, all);
                if (!r) done = r.error();
            } else {
                auto r = collapse_boundary_doublet(mesh, d);
                if (!r) done = r.error();
            }
            if (done) {
                ++report.operations;
                progress = true;
                break;  // the mesh changed: detect again
            }
            report.refused.push_back("edge " + std::to_string(d.edge.idx()) + ": " + done.error().message);
        }
        if (!progress) break;
        doublets = find_doublets(mesh, options);
    }
    report.remaining = doublets.size();
    return report;
}

}  // namespace hexsheet
