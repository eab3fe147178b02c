#include "hexsheet/sheet/cut.h"

namespace hexsheet {

CutReport cut(HexMesh& mesh, std::span<const Cell> cells, const CutOptions& options) {
    CutReport report;
    const std::size_t cells_before = mesh.cell_count(), faces_before = mesh.face_count(), edges_before = mesh.edge_count(),
                      vertices_before = mesh.vertex_count();
    mesh.delete_cells(cells, DeleteOptions{true});
    report.removed_hexes = cells_before - mesh.cell_count();
    report.removed_faces = faces_before - mesh.face_count();
    report.removed_edges = edges_before - mesh.edge_count();
    report.removed_vertices = vertices_before - mesh.vertex_count();
    if (options.collect_garbage) report.maps = mesh.collect_garbage();
    return report;
}

}  // namespace hexsheet
