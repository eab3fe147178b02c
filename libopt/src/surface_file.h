// What a surface file reader of hexsheet's own (off_file.h, ply_file.h) gives.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include "hexsheet/hex/vec3.h"

namespace hexsheet::opt_detail {

/// The points and the triangles (each polygon split into a fan from its first corner) of a sound
/// file; `problem` (naming the file and the line or byte) for a broken one.
struct SurfaceFile {
    std::vector<Vec3> points;
    std::vector<std::array<std::int32_t, 3>> triangles;
    std::optional<std::string> problem;
};

/// Opens the file at `path` for binary reading into `file` and gives its size in `size`; a
/// problem naming the file where it cannot be opened or sized.
inline std::optional<std::string> open_surface_file(const std::string& path, std::ifstream& file, std::uintmax_t& size) {
    std::error_code error;
    size = std::filesystem::file_size(path, error);
    file.open(path, std::ios::binary);
    if (error || !file) return path + ": cannot open the file for reading";
    return std::nullopt;
}

}  // namespace hexsheet::opt_detail
