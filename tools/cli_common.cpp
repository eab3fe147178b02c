#include "cli_common.h"

#include <cmath>
#include <iostream>

namespace hexsheet::cli {

GlobalOptions& global_options() {
    static GlobalOptions options;
    return options;
}

void progress(const std::string& message) {
    if (!global_options().quiet) std::cerr << "hexsheet: " << message << std::endl;
}

VolumeData load_volume(const std::string& path) {
    Stopwatch clock;
    progress("reading " + path);
    auto result = read_volume(path);
    if (!result) throw Failure{exit_bad_input, result.error().message};
    VolumeData data = std::move(result).value();
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, "%.2f s", clock.seconds());
    progress("read " + std::to_string(data.points.size()) + " points, " + std::to_string(data.hexes.size()) + " hexes in " + buffer);
    return data;
}

ImportedMesh load_mesh(const std::string& path) {
    VolumeData data = load_volume(path);
    auto imported = to_mesh(data);
    if (!imported) throw Failure{exit_bad_input, path + ": not a conformal hex mesh: " + imported.error().message};
    for (const auto& note : imported.value().notes) progress(path + ": " + note);
    return std::move(imported).value();
}

void save_volume(const std::string& path, const VolumeData& data, const WriteOptions& options) {
    progress("writing " + path);
    Status written = write_volume(path, data, options);
    if (!written) {
        // An output format we cannot write is a usage error; anything else is a failed write.
        int code = written.error().code == ErrorCode::unsupported ? exit_bad_input : exit_failed;
        throw Failure{code, written.error().message};
    }
}

void add_write_options(CLI::App& command, WriteOptions& options) {
    command.add_flag("--binary", options.binary, "Write binary payloads where the format has them (.vtk, .vtu, .msh)");
    command.add_option("--vtk-version", options.vtk_legacy_version, "VTK legacy layout: 5 (5.1, OFFSETS/CONNECTIVITY) or 4 (4.2, CELLS)")
        ->check(CLI::IsMember({4, 5}))
        ->capture_default_str();
}

void print_json(const nlohmann::json& value) { std::cout << value.dump(2) << std::endl; }

nlohmann::json json_number(double value) {
    if (!std::isfinite(value)) return nullptr;
    return value;
}

}  // namespace hexsheet::cli
