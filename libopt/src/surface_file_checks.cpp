#include "surface_file_checks.h"

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

namespace hexsheet::opt_detail {
namespace {

std::optional<std::string> check_stl(const std::string& path, std::ifstream& file, std::uintmax_t size) {
    // A binary STL: an 80-byte header, a little-endian 32-bit triangle count, 50 bytes per
    // triangle. A file that starts with "solid" is taken as ASCII (which has no count) unless its
    // size is exactly what its count says.
    constexpr std::uintmax_t header = 84, triangle = 50;
    if (size < header) return std::nullopt;
    char head[header];
    if (!file.read(head, static_cast<std::streamsize>(header))) return std::nullopt;
    std::uintmax_t count = 0;
    for (int i = 3; i >= 0; --i) count = count * 256 + static_cast<unsigned char>(head[80 + i]);
    if (std::string(head, 5) == "solid") return std::nullopt;
    if (count <= (size - header) / triangle) return std::nullopt;
    return path + ": the binary STL header declares " + std::to_string(count) + " triangles, but the file has room for " +
           std::to_string((size - header) / triangle) + " (84 bytes and 50 per triangle; a truncated file?)";
}

// One corner of an OBJ face, "v", "v/vt", "v//vn" or "v/vt/vn": indices from 1, or negative
// counting back from the last one read; each must name an element already read. OpenMesh 9
// failed an assertion (an abort) on a face line whose corners held no vertex index.
bool valid_obj_corner(const std::string& corner, const std::intmax_t (&counts)[3]) {
    std::size_t at = 0;
    for (int part = 0; part < 3; ++part) {
        const std::size_t end = std::min(corner.find('/', at), corner.size());
        const std::string index = corner.substr(at, end - at);
        if (index.empty()) {
            if (part == 0) return false;  // the vertex index is required; vt and vn may be left out
        } else {
            const std::size_t digits = index[0] == '-' ? 1 : 0;
            if (index.size() == digits || index.size() > 18 || index.find_first_not_of("0123456789", digits) != std::string::npos) return false;
            const std::intmax_t value = std::stoll(index);
            if (value == 0 || value > counts[part] || value < -counts[part]) return false;
        }
        if (end == corner.size()) return true;
        at = end + 1;
    }
    return false;  // a fourth part
}

std::optional<std::string> check_obj(const std::string& path, std::ifstream& file) {
    std::string line;
    int number = 0;
    std::intmax_t counts[3] = {0, 0, 0};  // v, vt, vn read so far
    while (std::getline(file, line)) {
        ++number;
        std::istringstream words(line);
        std::string keyword, corner;
        words >> keyword;
        if (keyword == "v") ++counts[0];
        else if (keyword == "vt") ++counts[1];
        else if (keyword == "vn") ++counts[2];
        else if (keyword == "f") {
            int corners = 0;
            while (words >> corner && corner[0] != '#') {
                if (!valid_obj_corner(corner, counts))
                    return path + ": line " + std::to_string(number) + ": face corner '" + corner + "' is not a reference to the " +
                           std::to_string(counts[0]) + " vertices (and " + std::to_string(counts[1]) + " texture coordinates, " +
                           std::to_string(counts[2]) + " normals) read so far";
                ++corners;
            }
            if (corners < 3) return path + ": line " + std::to_string(number) + ": a face of " + std::to_string(corners) + " corners";
        }
    }
    return std::nullopt;
}

}  // namespace

std::string shown_line(const std::string& line) {
    constexpr std::size_t most = 80;
    std::string shown = line.substr(0, most);
    for (char& c : shown)
        if (!std::isprint(static_cast<unsigned char>(c))) c = '?';
    return line.size() > most ? shown + "..." : shown;
}

std::optional<std::string> problem_before_reading(const std::string& path, const std::string& extension) {
    if (extension != ".stl" && extension != ".obj") return std::nullopt;
    std::error_code error;
    const std::uintmax_t size = std::filesystem::file_size(path, error);
    if (error) return std::nullopt;
    std::ifstream file(path, std::ios::binary);
    if (!file) return std::nullopt;
    if (extension == ".stl") return check_stl(path, file, size);
    return check_obj(path, file);
}

}  // namespace hexsheet::opt_detail
