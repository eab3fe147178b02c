// Shared by the subcommands of the hexsheet command: exit codes, failures, progress, mesh loading
// and saving, JSON output.
#pragma once

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <chrono>
#include <filesystem>
#include <cstdint>
#include <string>
#include <vector>

#include "hexsheet/hex/io/formats.h"
#include "hexsheet/hex/io/mesh_conversion.h"

namespace hexsheet::cli {

/// Exit codes: 0 success, 1 the operation failed, 2 bad usage or unreadable input.
inline constexpr int exit_ok = 0;
inline constexpr int exit_failed = 1;
inline constexpr int exit_bad_input = 2;

/// Thrown by subcommands; main() prints the message and exits with the code.
struct Failure {
    int exit_code;
    std::string message;
};

struct GlobalOptions {
    bool quiet = false;
};
GlobalOptions& global_options();

/// Progress and notes on stderr (silenced by -q).
void progress(const std::string& message);

/// Reads a mesh file; unreadable or malformed input throws Failure{exit_bad_input}.
VolumeData load_volume(const std::string& path);
/// Builds the kernel mesh; a file that is not a conformal hex mesh throws Failure{exit_bad_input}.
ImportedMesh load_mesh(const std::string& path);
/// Writes through a temporary file; failure throws Failure{exit_failed}.
void save_volume(const std::string& path, const VolumeData& data, const WriteOptions& options);

/// Adds --binary and --vtk-version to a subcommand that writes meshes.
void add_write_options(CLI::App& command, WriteOptions& options);

/// Reads a file of indices, one per line (blank lines and # comments allowed), each in
/// [0, count). Errors name the file, the line and the problem (Failure{exit_bad_input}); an empty
/// list is an error. `what` names the entity ("cell", "vertex") in messages.
std::vector<std::int32_t> read_index_list(const std::string& path, std::size_t count, const std::string& what);

/// Prints JSON to stdout, with a newline.
void print_json(const nlohmann::json& value);

/// A number for JSON: NaN and infinities become null (JSON has neither).
nlohmann::json json_number(double value);

/// Wall-clock seconds since construction.
class Stopwatch {
public:
    double seconds() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count(); }

private:
    std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

// Each subcommand registers itself on the app and sets its callback.
void register_info(CLI::App& app);
void register_check(CLI::App& app);
void register_quality(CLI::App& app);
void register_convert(CLI::App& app);
void register_grid(CLI::App& app);
void register_sheets(CLI::App& app);
void register_chords(CLI::App& app);
void register_pillow(CLI::App& app);
void register_extract_sheet(CLI::App& app);
void register_collapse_chord(CLI::App& app);
void register_doublets(CLI::App& app);
void register_untangle(CLI::App& app);
void register_optimize(CLI::App& app);
void register_smooth(CLI::App& app);
void register_mesh(CLI::App& app);

}  // namespace hexsheet::cli
