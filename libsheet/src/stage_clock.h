// Wall-clock time of one pipeline stage and the process's peak resident memory at its end (Linux:
// VmHWM of /proc/self/status; elsewhere 0). The peak is never reset (that would hide it from
// /usr/bin/time and from a program embedding the library), so it is the peak so far.
#pragma once

#include <chrono>
#include <cstddef>
#include <fstream>
#include <string>

#include "hexsheet/sheet/surface_to_hex.h"

namespace hexsheet::detail {

/// Peak resident set size of the process so far, bytes (0: unknown).
inline std::size_t peak_rss_bytes() {
    std::ifstream status("/proc/self/status");
    std::string line;
    while (std::getline(status, line))
        if (line.rfind("VmHWM:", 0) == 0) return static_cast<std::size_t>(std::stoull(line.substr(6))) * 1024;
    return 0;
}

class StageClock {
public:
    explicit StageClock(std::string name) : name_(std::move(name)), start_(std::chrono::steady_clock::now()) {}
    StageReport finish(std::string detail = {}) const {
        StageReport r;
        r.name = name_;
        r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
        r.peak_rss_bytes = peak_rss_bytes();
        r.detail = std::move(detail);
        return r;
    }

private:
    std::string name_;
    std::chrono::steady_clock::time_point start_;
};

}  // namespace hexsheet::detail
