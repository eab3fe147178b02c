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

// The fewest bytes one face can take: in ASCII a character and a separator per value, so at
// least 2 (an empty list, "0\n"); in binary a byte (its list's count). A vertex takes a
// character and a separator per property in ASCII, its properties' sizes in binary.
constexpr std::uintmax_t ascii_face = 2, binary_face = 1;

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

// The bytes of a PLY scalar type, 0 for a name PLY does not have.
std::uintmax_t ply_type_bytes(const std::string& type) {
    if (type == "char" || type == "uchar" || type == "int8" || type == "uint8") return 1;
    if (type == "short" || type == "ushort" || type == "int16" || type == "uint16") return 2;
    if (type == "int" || type == "uint" || type == "float" || type == "int32" || type == "uint32" || type == "float32") return 4;
    if (type == "double" || type == "float64") return 8;
    return 0;
}

// OpenMesh 9's PLY reader crashes (SIGSEGV) or loops for ever on some broken headers (a keyword
// with a typo, no end_header), so the header is checked line by line first, against the PLY
// format, and a broken one is refused naming the line.
// A property of a PLY element: a scalar of `type`, or a list whose length is a `count_type`
// followed by that many items of `item_type`.
struct PlyProperty {
    bool list = false;
    std::string type;  ///< the scalar's, or the list items'
    std::string count_type;
};

// An element of a PLY header: its name, count, and its properties in order.
struct PlyElement {
    std::string name;
    std::uintmax_t count = 0;
    std::vector<PlyProperty> properties;
};

bool ply_integer_type(const std::string& type) {
    return type != "float" && type != "float32" && type != "double" && type != "float64";
}

bool ply_signed_type(const std::string& type) {
    return type == "char" || type == "int8" || type == "short" || type == "int16" || type == "int" || type == "int32";
}

// An integer of a binary PLY body, of `type` (an integer type), in the file's byte order.
std::intmax_t ply_integer(const unsigned char* bytes, const std::string& type, bool big_endian) {
    const std::uintmax_t n = ply_type_bytes(type);
    std::uintmax_t value = 0;
    for (std::uintmax_t k = 0; k < n; ++k) value |= static_cast<std::uintmax_t>(bytes[big_endian ? n - 1 - k : k]) << (8 * k);
    if (ply_signed_type(type) && (value >> (8 * n - 1)) != 0) return static_cast<std::intmax_t>(value) - (std::intmax_t{1} << (8 * n - 1)) * 2;
    return static_cast<std::intmax_t>(value);
}

// OpenMesh reads a binary PLY's list length and loops (and reserves) that many items without
// checking it against the file: a face of 2,000,000,000 corners took 8 GB and 35 s before
// OpenMesh gave up, one of -5 corners (read as 2^64 - 5) ran out of memory. The body is walked
// by the header's properties: each list's length must fit the bytes left, the face's corners
// must name vertices, and the body must not end early.
std::optional<std::string> check_ply_binary_body(const std::string& path, std::ifstream& file, const std::vector<PlyElement>& elements,
                                                 std::uintmax_t vertices, bool big_endian, std::uintmax_t size) {
    const std::streamoff start = file.tellg();
    if (start < 0) return std::nullopt;
    std::uintmax_t at = static_cast<std::uintmax_t>(start);  // byte offset in the file
    std::vector<unsigned char> buffer;
    // The next n bytes, into `buffer`; false where the file ends first.
    auto take = [&](std::uintmax_t n) {
        if (n > size - at) return false;
        buffer.resize(static_cast<std::size_t>(n));
        if (n > 0 && !file.read(reinterpret_cast<char*>(buffer.data()), static_cast<std::streamsize>(n))) return false;
        at += n;
        return true;
    };
    for (const PlyElement& element : elements) {
        const bool has_list = std::any_of(element.properties.begin(), element.properties.end(), [](const PlyProperty& p) { return p.list; });
        if (!has_list) {
            // Fixed-size records: the element's bytes at once.
            std::uintmax_t record = 0;
            for (const PlyProperty& p : element.properties) record += ply_type_bytes(p.type);
            if (record > 0 && element.count > (size - at) / record)
                return path + ": the binary body ends within its " + std::to_string(element.count) + " " + element.name + " records (" +
                       std::to_string(record) + " bytes each, " + std::to_string(size - at) + " bytes left at byte " + std::to_string(at) + ")";
            at += element.count * record;
            file.seekg(static_cast<std::streamoff>(at));
            continue;
        }
        for (std::uintmax_t i = 0; i < element.count; ++i) {
            const std::uintmax_t record_at = at;
            auto refuse = [&](const std::string& why) {
                return path + ": " + element.name + " " + std::to_string(i) + " (at byte " + std::to_string(record_at) + " of the file) " + why;
            };
            bool first_list = true;
            for (const PlyProperty& p : element.properties) {
                if (!p.list) {
                    if (!take(ply_type_bytes(p.type))) return refuse("is cut off by the end of the file");
                    continue;
                }
                if (!take(ply_type_bytes(p.count_type))) return refuse("is cut off by the end of the file");
                if (!ply_integer_type(p.count_type)) return refuse("has a list length of floating-point type " + p.count_type);
                const std::intmax_t length = ply_integer(buffer.data(), p.count_type, big_endian);
                const std::uintmax_t item = ply_type_bytes(p.type);
                if (length < 0) return refuse("declares a negative list length (" + std::to_string(length) + ")");
                if (static_cast<std::uintmax_t>(length) > (size - at) / item)
                    return refuse("declares a list of " + std::to_string(length) + " items, more than the " + std::to_string(size - at) +
                                  " bytes left in the file hold");
                if (!take(static_cast<std::uintmax_t>(length) * item)) return refuse("is cut off by the end of the file");
                const bool corners = element.name == "face" && first_list && ply_integer_type(p.type);
                first_list = false;
                for (std::intmax_t k = 0; corners && k < length; ++k) {
                    const std::intmax_t index = ply_integer(buffer.data() + static_cast<std::uintmax_t>(k) * item, p.type, big_endian);
                    if (index < 0 || static_cast<std::uintmax_t>(index) >= vertices)
                        return refuse("names vertex " + std::to_string(index) + ", not one of the " + std::to_string(vertices) + " vertices");
                }
            }
        }
    }
    file.clear();
    file.seekg(start);
    return std::nullopt;
}

// OpenMesh reads an ASCII PLY body as a stream of words without checking them, so one line with a
// word too many or too few shifts every element after it, and a list's length is reserved before
// its items are read (3444444444 corners: 2 GB at once; both found by fuzz/surface_fuzz.cpp).
// Each line must hold exactly its element's properties: a number for a scalar, a length and that
// many integers for a list, the face's vertex indices in range.
std::optional<std::string> check_ply_ascii_body(const std::string& path, std::ifstream& file, int number, const std::vector<PlyElement>& elements,
                                                std::uintmax_t vertices) {
    std::string line;
    for (const PlyElement& element : elements)
        for (std::uintmax_t i = 0; i < element.count; ++i) {
            if (!std::getline(file, line)) return std::nullopt;  // a short body: OpenMesh says so
            ++number;
            auto refuse = [&](const std::string& why) {
                return path + ": line " + std::to_string(number) + ": " + element.name + " " + std::to_string(i) + " " + why + ", in '" +
                       shown_line(line) + "'";
            };
            std::istringstream words(line);
            double value = 0;
            std::intmax_t length = 0, item = 0;
            bool first_list = true;
            for (const PlyProperty& property : element.properties) {
                if (!property.list) {
                    if (!(words >> value)) return refuse("needs a number for each of its properties");
                    continue;
                }
                if (!(words >> length) || length < 0 || static_cast<std::uintmax_t>(length) > (line.size() + 1) / 2)
                    return refuse("needs a list length its line can hold");
                const bool corners = element.name == "face" && first_list;
                first_list = false;
                for (std::intmax_t k = 0; k < length; ++k)
                    if (!(words >> item) || (corners && (item < 0 || static_cast<std::uintmax_t>(item) >= vertices)))
                        return refuse(corners ? "needs " + std::to_string(length) + " vertex indices under " + std::to_string(vertices)
                                              : "needs " + std::to_string(length) + " integers in its list");
            }
            std::string extra;
            if (words >> extra) return refuse("has more words than its properties");
        }
    return std::nullopt;
}

std::optional<std::string> check_ply(const std::string& path, std::ifstream& file, std::uintmax_t size) {
    std::string line;
    int number = 0, vertex_line = 0;
    bool ascii = true, big_endian = false, format = false, face_list = false;
    std::uintmax_t vertices = 0, faces = 0, vertex_bytes = 0, vertex_values = 0;
    std::string element;
    std::vector<PlyElement> elements;
    auto refuse = [&](const std::string& why) { return path + ": line " + std::to_string(number) + " of the PLY header: " + why; };
    // A header is short; a file without end_header in its first 64 KiB has none.
    std::uintmax_t read = 0;
    while (std::getline(file, line)) {
        ++number;
        read += line.size() + 1;
        if (read > 65536) return refuse("no end_header in the first 64 KiB");
        if (!line.empty() && line.back() == '\r') line.pop_back();
        std::istringstream words(line);
        std::string keyword, extra;
        words >> keyword;
        if (number == 1) {
            if (keyword != "ply" || (words >> extra)) return std::nullopt;  // not a PLY file: OpenMesh says so
            continue;
        }
        if (keyword == "comment" || keyword == "obj_info") continue;
        if (keyword == "format") {
            std::string kind, version;
            words >> kind >> version;
            if ((kind != "ascii" && kind != "binary_little_endian" && kind != "binary_big_endian") || version != "1.0" || (words >> extra))
                return refuse("expected 'format ascii|binary_little_endian|binary_big_endian 1.0', got '" + shown_line(line) + "'");
            ascii = kind == "ascii";
            big_endian = kind == "binary_big_endian";
            format = true;
        } else if (keyword == "element") {
            std::string count_text;
            words >> element >> count_text;
            if (element.empty() || count_text.empty() || count_text.find_first_not_of("0123456789") != std::string::npos || count_text.size() > 18 ||
                (words >> extra))
                return refuse("expected 'element NAME COUNT', got '" + shown_line(line) + "'");
            const std::uintmax_t count = std::stoull(count_text);
            elements.push_back({element, count, {}});
            if (element == "vertex") {
                vertices = count;
                vertex_line = number;
            } else if (element == "face") {
                faces = count;
            }
        } else if (keyword == "property") {
            if (element.empty()) return refuse("a property before any element");
            std::string type, name;
            words >> type;
            if (type == "list") {
                std::string count_type, item_type;
                words >> count_type >> item_type >> name;
                if (ply_type_bytes(count_type) == 0 || ply_type_bytes(item_type) == 0 || name.empty() || (words >> extra))
                    return refuse("expected 'property list COUNT_TYPE ITEM_TYPE NAME', got '" + shown_line(line) + "'");
                if (element == "vertex") return refuse("a list property of the vertices");
                if (element == "face") face_list = true;
                elements.back().properties.push_back({true, item_type, count_type});
            } else {
                words >> name;
                if (ply_type_bytes(type) == 0 || name.empty() || (words >> extra)) return refuse("expected 'property TYPE NAME', got '" + shown_line(line) + "'");
                elements.back().properties.push_back({false, type, {}});
                if (element == "vertex") {
                    ++vertex_values;
                    vertex_bytes += ply_type_bytes(type);
                }
            }
        } else if (keyword == "end_header") {
            // The body starts after this line's newline: anything else on it would be read as the
            // body by OpenMesh and skipped here (a tab, then binary values: OpenMesh ran out of memory).
            if (words >> extra) return refuse("expected 'end_header' alone on its line, got '" + shown_line(line) + "'");
            if (!format) return refuse("end_header before any format line");
            if (vertex_values < 3) return refuse("end_header, but the vertices have fewer than three properties");
            if (faces > 0 && !face_list) return refuse("end_header, but the faces have no list of vertex indices");
            const std::uintmax_t vertex_size = std::max<std::uintmax_t>(ascii ? 2 * vertex_values : vertex_bytes, 1);
            const std::uintmax_t face_size = ascii ? ascii_face : binary_face;
            if (too_many(vertices, vertex_size, faces, face_size, size)) return counts_message(path, vertex_line, vertices, faces, size);
            return ascii ? check_ply_ascii_body(path, file, number, elements, vertices)
                         : check_ply_binary_body(path, file, elements, vertices, big_endian, size);
        } else {
            return refuse("unknown keyword '" + shown_line(keyword) + "'");
        }
    }
    return refuse("the file ends before end_header");
}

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
    if (extension != ".ply" && extension != ".stl" && extension != ".obj") return std::nullopt;
    std::error_code error;
    const std::uintmax_t size = std::filesystem::file_size(path, error);
    if (error) return std::nullopt;
    std::ifstream file(path, std::ios::binary);
    if (!file) return std::nullopt;
    if (extension == ".stl") return check_stl(path, file, size);
    if (extension == ".obj") return check_obj(path, file);
    return check_ply(path, file, size);
}

}  // namespace hexsheet::opt_detail
