// hexsheet sheets MESH and hexsheet chords MESH: the dual structures, as a table or JSON, and
// optionally the mesh with per-cell membership for ParaView.
#include <cstdio>
#include <iostream>

#include "cli_common.h"
#include "hexsheet/hex/chords.h"
#include "hexsheet/hex/sheets.h"

namespace hexsheet::cli {

namespace {

/// Adds three integer cell arrays NAME_0..2 (one per direction or face pair) to `data`, whose
/// cells are the live cells of `mesh` in order.
template <typename PerCell>
void add_membership(VolumeData& data, const HexMesh& mesh, const PerCell& per_cell, const std::string& name) {
    for (int d = 0; d < 3; ++d) {
        DataArray a{name + "_" + std::to_string(d), 1, true, {}};
        a.values.reserve(mesh.cell_count());
        for (Cell c : mesh.cells()) a.values.push_back(static_cast<double>(per_cell[c][static_cast<std::size_t>(d)]));
        data.cell_data.push_back(std::move(a));
    }
}

}  // namespace

void register_sheets(CLI::App& app) {
    struct Options { std::string input, write; bool json = false; WriteOptions write_options; };
    auto options = std::make_shared<Options>();
    CLI::App* command = app.add_subcommand("sheets", "List the sheets (classes of parallel edges) with their hex and edge counts");
    command->add_option("mesh", options->input, "Input mesh")->required();
    command->add_flag("--json", options->json, "Print {\"sheets\": [{id, hexes, edges, closed, boundary, self_intersecting}, ...]}");
    command->add_option("--write", options->write, "Also write the mesh with cell data sheet_0/1/2: the sheet of each edge direction");
    add_write_options(*command, options->write_options);
    command->callback([options]() {
        ImportedMesh imported = load_mesh(options->input);
        Stopwatch clock;
        SheetSet sheets = compute_sheets(imported.mesh);
        progress("found " + std::to_string(sheets.sheets.size()) + " sheets in " + std::to_string(clock.seconds()) + " s");
        if (!options->write.empty()) {
            VolumeData data = from_mesh(imported.mesh);
            add_membership(data, imported.mesh, sheets.cell_sheets, "sheet");
            save_volume(options->write, data, options->write_options);
        }
        if (options->json) {
            nlohmann::json list = nlohmann::json::array();
            for (const Sheet& s : sheets.sheets)
                list.push_back({{"id", s.id}, {"hexes", s.hexes.size()}, {"edges", s.edges.size()}, {"closed", s.closed()},
                                {"boundary", s.boundary}, {"self_intersecting", s.self_intersecting}});
            print_json({{"sheets", list}});
            return;
        }
        std::printf("%8s %10s %10s %8s %18s\n", "sheet", "hexes", "edges", "closed", "self-intersecting");
        for (const Sheet& s : sheets.sheets)
            std::printf("%8d %10zu %10zu %8s %18s\n", s.id, s.hexes.size(), s.edges.size(), s.closed() ? "yes" : "no", s.self_intersecting ? "yes" : "no");
        std::printf("%zu sheets\n", sheets.sheets.size());
    });
}

void register_chords(CLI::App& app) {
    struct Options { std::string input, write; bool json = false; WriteOptions write_options; };
    auto options = std::make_shared<Options>();
    CLI::App* command = app.add_subcommand("chords", "List the chords (columns of hexes, classes of parallel faces)");
    command->add_option("mesh", options->input, "Input mesh")->required();
    command->add_flag("--json", options->json, "Print {\"chords\": [{id, faces, hexes, closed, boundary, self_intersecting}, ...]}");
    command->add_option("--write", options->write, "Also write the mesh with cell data chord_0/1/2: the chord through each pair of opposite faces");
    add_write_options(*command, options->write_options);
    command->callback([options]() {
        ImportedMesh imported = load_mesh(options->input);
        Stopwatch clock;
        ChordSet chords = compute_chords(imported.mesh);
        progress("found " + std::to_string(chords.chords.size()) + " chords in " + std::to_string(clock.seconds()) + " s");
        if (!options->write.empty()) {
            VolumeData data = from_mesh(imported.mesh);
            add_membership(data, imported.mesh, chords.cell_chords, "chord");
            save_volume(options->write, data, options->write_options);
        }
        if (options->json) {
            nlohmann::json list = nlohmann::json::array();
            for (const Chord& c : chords.chords)
                list.push_back({{"id", c.id}, {"faces", c.faces.size()}, {"hexes", c.hexes.size()}, {"closed", c.closed()},
                                {"boundary", c.boundary}, {"self_intersecting", c.self_intersecting}});
            print_json({{"chords", list}});
            return;
        }
        std::printf("%8s %10s %10s %8s %18s\n", "chord", "hexes", "faces", "closed", "self-intersecting");
        for (const Chord& c : chords.chords)
            std::printf("%8d %10zu %10zu %8s %18s\n", c.id, c.hexes.size(), c.faces.size(), c.closed() ? "yes" : "no", c.self_intersecting ? "yes" : "no");
        std::printf("%zu chords\n", chords.chords.size());
    });
}

}  // namespace hexsheet::cli
