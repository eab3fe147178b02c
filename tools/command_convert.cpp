// hexsheet convert IN -o OUT: between any two formats, by extension.
#include "cli_common.h"

namespace hexsheet::cli {

void register_convert(CLI::App& app) {
    struct Options { std::string input, output; WriteOptions write; };
    auto options = std::make_shared<Options>();
    CLI::App* command = app.add_subcommand("convert", "Convert a mesh between formats (by extension): read .vtk .vtu .msh .mesh .ovm; write those and .inp .exo");
    command->add_option("input", options->input, "Input mesh")->required();
    command->add_option("-o,--output", options->output, "Output mesh")->required();
    add_write_options(*command, options->write);
    command->callback([options]() {
        VolumeData data = load_volume(options->input);
        save_volume(options->output, data, options->write);
        progress("wrote " + options->output);
    });
}

}  // namespace hexsheet::cli
