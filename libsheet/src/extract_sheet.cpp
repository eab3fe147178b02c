#include "hexsheet/sheet/extract_sheet.h"

#include "hexsheet/hex/sheets.h"

namespace hexsheet {

Result<ExtractReport> extract_sheet(HexMesh& mesh, Edge edge, const ExtractOptions& options) {
    Sheet sheet = sheet_of_edge(mesh, edge);  // validates the handle
    const std::string what = "extract_sheet (sheet of edge " + std::to_string(edge.idx()) + "): ";
    if (sheet.self_intersecting)
        return make_error(ErrorCode::invalid, what + "the sheet intersects itself; collapsing it would flatten a hex in two directions");
    std::vector<std::pair<Vertex, Vertex>> pairs;
    pairs.reserve(sheet.edges.size());
    for (Edge e : sheet.edges) pairs.push_back({mesh.edge_vertices(e)[0], mesh.edge_vertices(e)[1]});
    auto plan = plan_vertex_merge(mesh, pairs, sheet.hexes, options);
    if (!plan) return make_error(ErrorCode::invalid, what + plan.error().message);
    return apply_vertex_merge(mesh, plan.value());
}

}  // namespace hexsheet
