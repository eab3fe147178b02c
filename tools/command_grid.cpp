// hexsheet grid --dims NX NY NZ [--box X0 Y0 Z0 X1 Y1 Z1] -o OUT: a structured grid.
#include <cstdio>
#include <iostream>

#include "cli_common.h"
#include "hexsheet/hex/grid.h"

namespace hexsheet::cli {

void register_grid(CLI::App& app) {
    struct Options { std::vector<int> dims; std::vector<double> box{0, 0, 0, 1, 1, 1}; std::string output; WriteOptions write; bool json = false; };
    auto options = std::make_shared<Options>();
    CLI::App* command = app.add_subcommand("grid", "Write a structured grid of NX x NY x NZ hexes");
    command->add_option("--dims", options->dims, "Cells along x, y, z")->expected(3)->required()->check(CLI::PositiveNumber);
    command->add_option("--box", options->box, "Box corners X0 Y0 Z0 X1 Y1 Z1")->expected(6)->capture_default_str();
    command->add_option("-o,--output", options->output, "Output mesh")->required();
    command->add_flag("--json", options->json, "Print a JSON summary");
    add_write_options(*command, options->write);
    command->callback([options]() {
        const auto& b = options->box;
        if (!(b[3] > b[0] && b[4] > b[1] && b[5] > b[2])) throw Failure{exit_bad_input, "--box: need X1 > X0, Y1 > Y0 and Z1 > Z0"};
        const double cells = static_cast<double>(options->dims[0]) * options->dims[1] * options->dims[2];
        if (cells > 150e6) {
            char count[32];
            std::snprintf(count, sizeof count, "%.3g", cells);
            throw Failure{exit_bad_input, std::string("--dims: ") + count + " cells is more than hexsheet's 32-bit handles allow (150 million)"};
        }
        Stopwatch clock;
        HexMesh mesh = make_grid(options->dims[0], options->dims[1], options->dims[2], {b[0], b[1], b[2]}, {b[3], b[4], b[5]});
        progress("built " + std::to_string(mesh.cell_count()) + " hexes in " + std::to_string(clock.seconds()) + " s");
        save_volume(options->output, from_mesh(mesh), options->write);
        if (options->json) {
            print_json({{"file", options->output}, {"vertices", mesh.vertex_count()}, {"cells", mesh.cell_count()}});
        } else {
            std::cout << options->output << ": " << mesh.cell_count() << " hexes, " << mesh.vertex_count() << " vertices\n";
        }
    });
}

}  // namespace hexsheet::cli
