// Shared helpers of the end-to-end tests of the hexsheet command (tests/tools/*_test.cpp): run
// the command through popen, a scratch directory per test, and a small CSV reader. These tests
// judge the command from outside, so nothing here links or includes the hexsheet libraries.
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace hexsheet_cli_test {

struct CommandResult {
    int status = -1;
    std::string out;
};

/// The command under test: $HEXSHEET_CLI (set by ctest) or the one in the build tree.
inline std::string cli() {
    const char* path = std::getenv("HEXSHEET_CLI");
    return path ? path : HEXSHEET_BINARY_DIR "/tools/hexsheet";
}

/// Runs a shell command line; returns its exit status (-1 when it did not exit) and what it
/// printed on the pipe.
inline CommandResult run_shell(const std::string& command) {
    CommandResult r;
    FILE* pipe = popen(command.c_str(), "r");
    if (!pipe) return r;
    char buffer[4096];
    while (std::size_t n = std::fread(buffer, 1, sizeof buffer, pipe)) r.out.append(buffer, n);
    int status = pclose(pipe);
    r.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return r;
}

/// Runs the command quietly with arguments (stderr discarded); returns exit status and stdout.
inline CommandResult run(const std::string& arguments) { return run_shell(cli() + " -q " + arguments + " 2>/dev/null"); }

/// Runs the command quietly with arguments (stdout discarded); returns exit status and stderr,
/// for the error messages.
inline CommandResult run_stderr(const std::string& arguments) { return run_shell(cli() + " -q " + arguments + " 2>&1 >/dev/null"); }

/// A fresh, empty directory for the current test: <tmp>/hexsheet_cli_tests/<suite>.<test>.
inline std::filesystem::path temp_dir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    auto dir = std::filesystem::temp_directory_path() / "hexsheet_cli_tests" / (std::string(info->test_suite_name()) + "." + info->name());
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    return dir;
}

inline std::vector<std::string> split(const std::string& line, char sep = ',') {
    std::vector<std::string> out;
    std::stringstream s(line);
    std::string item;
    while (std::getline(s, item, sep)) out.push_back(item);
    return out;
}

/// A CSV file: the header line and the rows, as strings.
struct Table {
    std::vector<std::string> header;
    std::vector<std::vector<std::string>> rows;
    /// The index of the column of this name, -1 when there is none.
    int column(const std::string& name) const {
        for (std::size_t i = 0; i < header.size(); ++i)
            if (header[i] == name) return static_cast<int>(i);
        return -1;
    }
};

inline Table read_csv(const std::filesystem::path& path) {
    Table t;
    std::ifstream in(path);
    std::string line;
    if (std::getline(in, line)) t.header = split(line);
    while (std::getline(in, line))
        if (!line.empty()) t.rows.push_back(split(line));
    return t;
}

/// A CSV number; "nan" is NaN.
inline double number(const std::string& s) {
    if (s == "nan") return std::nan("");
    return std::strtod(s.c_str(), nullptr);
}

}  // namespace hexsheet_cli_test
