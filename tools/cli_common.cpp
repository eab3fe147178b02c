#include "cli_common.h"

#include <cerrno>
#include <cmath>
#include <fstream>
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

std::vector<std::int32_t> read_index_list(const std::string& path, std::size_t count, const std::string& what) {
    std::ifstream in(path);
    if (!in) throw Failure{exit_bad_input, path + ": cannot open"};
    std::vector<std::int32_t> indices;
    std::string line;
    for (std::size_t number = 1; std::getline(in, line); ++number) {
        std::size_t start = line.find_first_not_of(" \t\r");
        if (start == std::string::npos || line[start] == '#') continue;
        char* end = nullptr;
        errno = 0;
        long long value = std::strtoll(line.c_str() + start, &end, 10);
        std::string rest(end);
        if (end == line.c_str() + start || errno == ERANGE || rest.find_first_not_of(" \t\r") != std::string::npos)
            throw Failure{exit_bad_input, path + ": line " + std::to_string(number) + ": expected one " + what + " index, found '" + line + "'"};
        if (value < 0 || static_cast<unsigned long long>(value) >= count)
            throw Failure{exit_bad_input, path + ": line " + std::to_string(number) + ": " + what + " " + std::to_string(value) +
                                              " is out of range (the mesh has " + std::to_string(count) + ")"};
        indices.push_back(static_cast<std::int32_t>(value));
    }
    if (indices.empty()) throw Failure{exit_bad_input, path + ": lists no " + what + " index"};
    return indices;
}

}  // namespace hexsheet::cli
