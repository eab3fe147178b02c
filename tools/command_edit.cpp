// The topology edits of libsheet as subcommands: pillow, extract-sheet, collapse-chord, doublets.
// Each reads a mesh, edits it, verifies the result with check() and writes it.
#include <fstream>
#include <iostream>

#include "cli_common.h"
#include "hexsheet/hex/check.h"
#include "hexsheet/hex/chords.h"
#include "hexsheet/hex/sheets.h"
#include "hexsheet/sheet/collapse_chord.h"
#include "hexsheet/sheet/doublets.h"
#include "hexsheet/sheet/extract_sheet.h"
#include "hexsheet/sheet/pillow.h"

namespace hexsheet::cli {

namespace {

/// check() after an edit: an edit that leaves an invalid mesh is a bug, reported as a failure.
nlohmann::json verify(const HexMesh& mesh) {
    CheckReport report = check(mesh, CheckOptions{false, 5});
    if (!report.ok()) {
        std::string first = report.issues.empty() ? "" : report.issues[0].message;
        throw Failure{exit_failed, "the edited mesh fails check(): " + std::to_string(report.issue_count) + " issue(s), first: " + first};
    }
    return {{"cells", mesh.cell_count()}, {"vertices", mesh.vertex_count()}, {"check", "ok"}};
}

void finish(const HexMesh& mesh, const std::string& output, const WriteOptions& write, nlohmann::json summary, bool json) {
    summary["result"] = verify(mesh);
    save_volume(output, from_mesh(mesh), write);
    summary["output"] = output;
    if (json) print_json(summary);
    else std::cout << summary.dump() << "\n";
}

std::vector<Cell> read_cell_list(const std::string& path, const HexMesh& mesh) {
    std::vector<Cell> cells;
    for (std::int32_t i : read_index_list(path, mesh.cell_count(), "cell")) cells.push_back(Cell(i));
    return cells;
}

}  // namespace

void register_pillow(CLI::App& app) {
    struct Options { std::string input, output, cells_file; std::optional<int> material; double fraction = 0.5; bool json = false; WriteOptions write; };
    auto options = std::make_shared<Options>();
    CLI::App* command = app.add_subcommand("pillow", "Insert a sheet of hexes around a set of hexes (the shrink set)");
    command->add_option("mesh", options->input, "Input mesh")->required();
    auto* cells = command->add_option("--cells", options->cells_file, "File with one cell index per line (# comments allowed)");
    auto* material = command->add_option("--material", options->material, "Pillow the cells whose 'material' cell data equals K");
    cells->excludes(material);
    command->add_option("--fraction", options->fraction, "How far new vertices move towards the set's hex centres (0..1)")
        ->check(CLI::Range(0.01, 0.99))->capture_default_str();
    command->add_option("-o,--output", options->output, "Output mesh")->required();
    command->add_flag("--json", options->json, "Print a JSON summary");
    add_write_options(*command, options->write);
    command->callback([options]() {
        if (options->cells_file.empty() && !options->material) throw Failure{exit_bad_input, "pillow: give --cells FILE or --material K"};
        ImportedMesh imported = load_mesh(options->input);
        HexMesh& mesh = imported.mesh;
        std::vector<Cell> set;
        if (!options->cells_file.empty()) {
            set = read_cell_list(options->cells_file, mesh);
        } else {
            auto material = mesh.find_property<Cell, int>("material");
            if (!material) throw Failure{exit_bad_input, options->input + ": has no integer cell data 'material'"};
            for (Cell c : mesh.cells()) if ((*material)[c] == *options->material) set.push_back(c);
            if (set.empty()) throw Failure{exit_failed, "pillow: no cell has material " + std::to_string(*options->material)};
        }
        PillowOptions po;
        po.fraction = options->fraction;
        auto report = pillow(mesh, set, po);
        if (!report) throw Failure{exit_failed, report.error().message};
        finish(mesh, options->output, options->write,
               {{"operation", "pillow"}, {"set", set.size()}, {"new_hexes", report.value().new_hexes.size()},
                {"new_vertices", report.value().new_vertices.size()}},
               options->json);
    });
}

void register_extract_sheet(CLI::App& app) {
    struct Options { std::string input, output; std::optional<int> sheet; std::vector<int> edge; bool json = false; WriteOptions write; };
    auto options = std::make_shared<Options>();
    CLI::App* command = app.add_subcommand("extract-sheet", "Remove a sheet of hexes by collapsing its edges (named by id, see `hexsheet sheets`, or by an edge)");
    command->add_option("mesh", options->input, "Input mesh")->required();
    auto* id = command->add_option("--sheet", options->sheet, "Sheet id (as listed by `hexsheet sheets`)");
    auto* edge = command->add_option("--edge", options->edge, "An edge of the sheet, by its two vertex indices")->expected(2);
    id->excludes(edge);
    command->add_option("-o,--output", options->output, "Output mesh")->required();
    command->add_flag("--json", options->json, "Print a JSON summary");
    add_write_options(*command, options->write);
    command->callback([options]() {
        ImportedMesh imported = load_mesh(options->input);
        HexMesh& mesh = imported.mesh;
        Edge target;
        if (options->sheet) {
            SheetSet sheets = compute_sheets(mesh);
            if (*options->sheet < 0 || static_cast<std::size_t>(*options->sheet) >= sheets.sheets.size())
                throw Failure{exit_bad_input, "--sheet " + std::to_string(*options->sheet) + ": the mesh has " + std::to_string(sheets.sheets.size()) + " sheets"};
            target = sheets.sheets[static_cast<std::size_t>(*options->sheet)].edges.front();
        } else if (options->edge.size() == 2) {
            for (int v : options->edge)
                if (v < 0 || static_cast<std::size_t>(v) >= mesh.vertex_count()) throw Failure{exit_bad_input, "--edge: vertex " + std::to_string(v) + " is out of range"};
            target = mesh.find_edge(Vertex(options->edge[0]), Vertex(options->edge[1]));
            if (!target.is_valid()) throw Failure{exit_bad_input, "--edge: vertices " + std::to_string(options->edge[0]) + " and " + std::to_string(options->edge[1]) + " share no edge"};
        } else {
            throw Failure{exit_bad_input, "extract-sheet: give --sheet ID or --edge V0 V1"};
        }
        auto report = extract_sheet(mesh, target);
        if (!report) throw Failure{exit_failed, report.error().message};
        finish(mesh, options->output, options->write,
               {{"operation", "extract-sheet"}, {"removed_hexes", report.value().removed_hexes}, {"merged_vertices", report.value().merged_vertices}},
               options->json);
    });
}

void register_collapse_chord(CLI::App& app) {
    struct Options { std::string input, output; int chord = -1; int diagonal = -1; bool json = false; WriteOptions write; };
    auto options = std::make_shared<Options>();
    CLI::App* command = app.add_subcommand("collapse-chord", "Collapse a column of hexes (a chord, see `hexsheet chords`) along one diagonal");
    command->add_option("mesh", options->input, "Input mesh")->required();
    command->add_option("--chord", options->chord, "Chord id (as listed by `hexsheet chords`)")->required();
    command->add_option("--diagonal", options->diagonal,
                        "0 or 1: the diagonal of the chord's lowest-numbered face (its vertices 0-2 or 1-3); default: the one giving the better minimum scaled Jacobian")
        ->check(CLI::IsMember({0, 1}));
    command->add_option("-o,--output", options->output, "Output mesh")->required();
    command->add_flag("--json", options->json, "Print a JSON summary");
    add_write_options(*command, options->write);
    command->callback([options]() {
        ImportedMesh imported = load_mesh(options->input);
        HexMesh& mesh = imported.mesh;
        ChordSet chords = compute_chords(mesh);
        if (options->chord < 0 || static_cast<std::size_t>(options->chord) >= chords.chords.size())
            throw Failure{exit_bad_input, "--chord " + std::to_string(options->chord) + ": the mesh has " + std::to_string(chords.chords.size()) + " chords"};
        CollapseOptions co;
        co.diagonal = options->diagonal;
        auto report = collapse_chord(mesh, chords.chords[static_cast<std::size_t>(options->chord)].faces.front(), co);
        if (!report) throw Failure{exit_failed, report.error().message};
        finish(mesh, options->output, options->write,
               {{"operation", "collapse-chord"}, {"removed_hexes", report.value().removed_hexes}, {"merged_vertices", report.value().merged_vertices},
                {"diagonal", report.value().diagonal}, {"min_scaled_jacobian_rebuilt", json_number(report.value().min_scaled_jacobian)}},
               options->json);
    });
}

void register_doublets(CLI::App& app) {
    struct Options { std::string input, output, fix; double angle = 150; bool json = false; WriteOptions write; };
    auto options = std::make_shared<Options>();
    CLI::App* command = app.add_subcommand("doublets", "Find doublets (two hexes sharing two faces; a hex with two faces on one smooth boundary), and optionally remove them");
    command->add_option("mesh", options->input, "Input mesh")->required();
    command->add_option("--angle", options->angle, "Boundary doublet: dihedral angle above this many degrees")->capture_default_str()->check(CLI::Range(90.0, 180.0));
    command->add_option("--fix", options->fix, "Remove them by boundary face collapse or by pillowing")->check(CLI::IsMember({"collapse", "pillow"}));
    command->add_option("-o,--output", options->output, "Output mesh (with --fix)");
    command->add_flag("--json", options->json, "Print a JSON summary");
    add_write_options(*command, options->write);
    command->callback([options]() {
        if (!options->fix.empty() && options->output.empty()) throw Failure{exit_bad_input, "doublets --fix needs -o OUT"};
        ImportedMesh imported = load_mesh(options->input);
        HexMesh& mesh = imported.mesh;
        DoubletOptions dopt;
        dopt.min_dihedral_degrees = options->angle;
        auto found = find_doublets(mesh, dopt);
        nlohmann::json list = nlohmann::json::array();
        for (const Doublet& d : found) {
            nlohmann::json j{{"kind", d.interior ? "interior" : "boundary"}, {"edge", {mesh.edge_vertices(d.edge)[0].idx(), mesh.edge_vertices(d.edge)[1].idx()}}};
            j["hexes"] = d.interior ? nlohmann::json{d.hexes[0].idx(), d.hexes[1].idx()} : nlohmann::json{d.hexes[0].idx()};
            if (!d.interior) j["dihedral_degrees"] = d.dihedral_degrees;
            list.push_back(j);
        }
        nlohmann::json summary{{"file", options->input}, {"doublets", list}, {"count", found.size()}};
        if (options->fix.empty()) {
            if (options->json) print_json(summary);
            else std::cout << found.size() << " doublet(s)\n" << summary["doublets"].dump(1) << "\n";
            return;
        }
        auto report = fix_doublets(mesh, options->fix == "pillow" ? DoubletFix::pillow : DoubletFix::collapse, dopt);
        summary["operations"] = report.operations;
        summary["remaining"] = report.remaining;
        summary["refused"] = report.refused;
        finish(mesh, options->output, options->write, summary, options->json);
        if (report.remaining > 0) throw Failure{exit_failed, std::to_string(report.remaining) + " doublet(s) could not be removed"};
    });
}

}  // namespace hexsheet::cli
