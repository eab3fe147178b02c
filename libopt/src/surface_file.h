// What a surface file reader of hexsheet's own (off_file.h, ply_file.h) gives.
#pragma once

#include <array>
#include <cstdint>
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

}  // namespace hexsheet::opt_detail
