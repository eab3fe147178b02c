#include "surface_file_header.h"

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace hexsheet::opt_detail {
namespace {

// The fewest bytes one element can take: in ASCII a character and a separator per value, so an
// OFF vertex takes at least 6 ("0 0 0\n") and a face at least 2 (an empty list, "0\n"); in
// binary PLY the sizes of the vertex's properties, and a byte for a face (its list's count).
constexpr std::uintmax_t ascii_vertex = 6, ascii_face = 2, binary_face = 1;

std::string counts_message(const std::string& path, int line, std::uintmax_t vertices, std::uintmax_t faces, std::uintmax_t size) {
    return path + ": line " + std::to_string(line) + " declares " + std::to_string(vertices) + " vertices and " + std::to_string(faces) +
           " faces, more than a file of " + std::to_string(size) + " bytes can hold (a corrupt header?)";
}

bool too_many(std::uintmax_t vertices, std::uintmax_t vertex_bytes, std::uintmax_t faces, std::uintmax_t face_bytes, std::uintmax_t size) {
    // Compared by division first, so no product overflows; the last line may lack its newline.
    const std::uintmax_t room = size + 1;
    if (vertices > room / vertex_bytes || faces > room / face_bytes) return true;
    return vertices * vertex_bytes + faces * face_bytes > room;
}

std::optional<std::string> check_off(const std::string& path, std::ifstream& file, std::uintmax_t size) {
    std::string line;
    int number = 0;
    bool header = false;
    while (std::getline(file, line)) {
        ++number;
        const std::size_t first = line.find_first_not_of(" \t\r");
        if (first == std::string::npos || line[first] == '#') continue;
        std::istringstream words(line.substr(first));
        if (!header) {
            std::string keyword;
            words >> keyword;
            // nOFF puts a dimension before the counts; a binary OFF's counts are binary.
            if (keyword.find("OFF") == std::string::npos || keyword.find('n') != std::string::npos) return std::nullopt;
            if (line.find("BINARY") != std::string::npos) return std::nullopt;
            header = true;
            words >> std::ws;
            if (words.eof()) continue;  // the counts are on the next line
        }
        std::intmax_t vertices = -1, faces = -1;
        if (!(words >> vertices >> faces) || vertices < 0 || faces < 0) return std::nullopt;
        if (too_many(static_cast<std::uintmax_t>(vertices), ascii_vertex, static_cast<std::uintmax_t>(faces), ascii_face, size))
            return counts_message(path, number, static_cast<std::uintmax_t>(vertices), static_cast<std::uintmax_t>(faces), size);
        return std::nullopt;
    }
    return std::nullopt;
}

std::optional<std::string> check_ply(const std::string& path, std::ifstream& file, std::uintmax_t size) {
    std::string line;
    int number = 0, vertex_line = 0;
    bool ascii = true;
    std::uintmax_t vertices = 0, faces = 0, vertex_bytes = 0, vertex_values = 0;
    std::string element;
    while (std::getline(file, line)) {
        ++number;
        std::istringstream words(line);
        std::string keyword;
        words >> keyword;
        if (number == 1 && keyword != "ply") return std::nullopt;
        if (keyword == "format") {
            std::string format;
            words >> format;
            ascii = format == "ascii";
        } else if (keyword == "element") {
            std::intmax_t count = -1;
            words >> element >> count;
            if (count < 0) return std::nullopt;
            if (element == "vertex") {
                vertices = static_cast<std::uintmax_t>(count);
                vertex_line = number;
            } else if (element == "face") {
                faces = static_cast<std::uintmax_t>(count);
            }
        } else if (keyword == "property" && element == "vertex") {
            std::string type;
            words >> type;
            if (type == "list") return std::nullopt;  // not a vertex PLY describes plainly
            ++vertex_values;
            vertex_bytes += type == "double" || type == "float64" || type == "int64" || type == "uint64" ? 8
                            : type == "short" || type == "ushort" || type == "int16" || type == "uint16"  ? 2
                            : type == "char" || type == "uchar" || type == "int8" || type == "uint8"      ? 1
                                                                                                           : 4;
        } else if (keyword == "end_header") {
            const std::uintmax_t vertex_size = std::max<std::uintmax_t>(ascii ? 2 * vertex_values : vertex_bytes, 1);
            const std::uintmax_t face_size = ascii ? ascii_face : binary_face;
            if (too_many(vertices, vertex_size, faces, face_size, size)) return counts_message(path, vertex_line, vertices, faces, size);
            return std::nullopt;
        }
    }
    return std::nullopt;
}

}  // namespace

std::optional<std::string> implausible_declared_counts(const std::string& path, const std::string& extension) {
    if (extension != ".off" && extension != ".ply") return std::nullopt;
    std::error_code error;
    const std::uintmax_t size = std::filesystem::file_size(path, error);
    if (error) return std::nullopt;
    std::ifstream file(path, std::ios::binary);
    if (!file) return std::nullopt;
    return extension == ".off" ? check_off(path, file, size) : check_ply(path, file, size);
}

}  // namespace hexsheet::opt_detail
