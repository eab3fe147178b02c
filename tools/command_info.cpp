// hexsheet info MESH [--json]: counts and extent of a mesh.
#include <iostream>
#include <limits>

#include "cli_common.h"

namespace hexsheet::cli {

void register_info(CLI::App& app) {
    struct Options { std::string input; bool json = false; };
    auto options = std::make_shared<Options>();
    CLI::App* command = app.add_subcommand("info", "Counts of vertices, edges, faces, cells and boundary faces, and the bounding box");
    command->add_option("mesh", options->input, "Input mesh (.vtk .vtu .msh .mesh .ovm)")->required();
    command->add_flag("--json", options->json, "Print a JSON summary");
    command->callback([options]() {
        ImportedMesh imported = load_mesh(options->input);
        const HexMesh& mesh = imported.mesh;
        std::size_t boundary_faces = 0;
        for (Face f : mesh.faces()) boundary_faces += mesh.is_boundary(f) ? 1 : 0;
        Vec3 lo{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
        Vec3 hi = -lo;
        for (Vertex v : mesh.vertices()) {
            const Vec3& p = mesh.position(v);
            for (int i = 0; i < 3; ++i) { lo[i] = std::min(lo[i], p[i]); hi[i] = std::max(hi[i], p[i]); }
        }
        auto cell_arrays = mesh.cell_properties().names();
        auto point_arrays = mesh.vertex_properties().names();
        if (options->json) {
            nlohmann::json j;
            j["file"] = options->input;
            j["vertices"] = mesh.vertex_count();
            j["edges"] = mesh.edge_count();
            j["faces"] = mesh.face_count();
            j["cells"] = mesh.cell_count();
            j["boundary_faces"] = boundary_faces;
            if (mesh.vertex_count() > 0) {
                j["bounding_box"] = {{"min", {lo.x, lo.y, lo.z}}, {"max", {hi.x, hi.y, hi.z}}};
            } else {
                j["bounding_box"] = nullptr;
            }
            j["cell_data"] = cell_arrays;
            j["point_data"] = point_arrays;
            print_json(j);
            return;
        }
        std::cout << options->input << "\n"
                  << "  vertices        " << mesh.vertex_count() << "\n"
                  << "  edges           " << mesh.edge_count() << "\n"
                  << "  faces           " << mesh.face_count() << "\n"
                  << "  cells           " << mesh.cell_count() << "\n"
                  << "  boundary faces  " << boundary_faces << "\n";
        if (mesh.vertex_count() > 0)
            std::cout << "  bounding box    [" << lo.x << ", " << lo.y << ", " << lo.z << "] .. [" << hi.x << ", " << hi.y << ", " << hi.z << "]\n";
        std::cout << "  cell data       ";
        for (const auto& n : cell_arrays) std::cout << n << " ";
        std::cout << "\n  point data      ";
        for (const auto& n : point_arrays) std::cout << n << " ";
        std::cout << "\n";
    });
}

}  // namespace hexsheet::cli
