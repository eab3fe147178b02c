#include "ply_file.h"

#include "surface_file_checks.h"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace hexsheet::opt_detail {
namespace {

// The fewest bytes one face can take: in ASCII a character and a separator per value, so at
// least 2 (an empty list, "0\n"); in binary a byte (its list's count). A vertex takes a
// character and a separator per property in ASCII, its properties' sizes in binary.
constexpr std::uintmax_t ascii_face = 2, binary_face = 1;

// The bytes of a PLY scalar type, 0 for a name PLY does not have.
std::uintmax_t ply_type_bytes(const std::string& type) {
    if (type == "char" || type == "uchar" || type == "int8" || type == "uint8") return 1;
    if (type == "short" || type == "ushort" || type == "int16" || type == "uint16") return 2;
    if (type == "int" || type == "uint" || type == "float" || type == "int32" || type == "uint32" || type == "float32") return 4;
    if (type == "double" || type == "float64") return 8;
    return 0;
}

bool ply_integer_type(const std::string& type) {
    return type != "float" && type != "float32" && type != "double" && type != "float64";
}

bool ply_signed_type(const std::string& type) {
    return type == "char" || type == "int8" || type == "short" || type == "int16" || type == "int" || type == "int32";
}

// A property of a PLY element: a scalar of `type`, or a list whose length is a `count_type`
// followed by that many items of `type`.
struct PlyProperty {
    bool list = false;
    std::string type;
    std::string count_type;
    std::string name;
};

// An element of a PLY header: its name, count, and its properties in order.
struct PlyElement {
    std::string name;
    std::uintmax_t count = 0;
    std::vector<PlyProperty> properties;
};

// Where the surface is in the elements: the vertex element's x, y and z, and the face element's
// corner list (property indices; -1: none).
struct PlyLayout {
    int vertex = -1, face = -1;
    std::array<int, 3> xyz{-1, -1, -1};
    int corners = -1;
};

// An integer of a binary PLY body, of `type` (an integer type), in the file's byte order.
std::intmax_t ply_integer(const unsigned char* bytes, const std::string& type, bool big_endian) {
    const std::uintmax_t n = ply_type_bytes(type);
    std::uintmax_t value = 0;
    for (std::uintmax_t k = 0; k < n; ++k) value |= static_cast<std::uintmax_t>(bytes[big_endian ? n - 1 - k : k]) << (8 * k);
    if (ply_signed_type(type) && (value >> (8 * n - 1)) != 0) return static_cast<std::intmax_t>(value) - (std::intmax_t{1} << (8 * n - 1)) * 2;
    return static_cast<std::intmax_t>(value);
}

// A scalar of a binary PLY body as a double.
double ply_number(const unsigned char* bytes, const std::string& type, bool big_endian) {
    if (ply_integer_type(type)) return static_cast<double>(ply_integer(bytes, type, big_endian));
    const std::size_t n = static_cast<std::size_t>(ply_type_bytes(type));
    unsigned char ordered[8];
    for (std::size_t k = 0; k < n; ++k) ordered[k] = bytes[big_endian ? n - 1 - k : k];
    if (n == 4) {
        float f;
        std::uint32_t bits = 0;
        for (std::size_t k = 0; k < 4; ++k) bits |= static_cast<std::uint32_t>(ordered[k]) << (8 * k);
        std::memcpy(&f, &bits, 4);
        return f;
    }
    double d;
    std::uint64_t bits = 0;
    for (std::size_t k = 0; k < 8; ++k) bits |= static_cast<std::uint64_t>(ordered[k]) << (8 * k);
    std::memcpy(&d, &bits, 8);
    return d;
}

// One element of the body read: a vertex's coordinates or a face's corners go into `out`.
// Returns a problem for the face's corners (fewer than 3, or not vertices), else nothing.
std::optional<std::string> take_element(const PlyLayout& layout, int element, const std::vector<double>& scalars,
                                        const std::vector<std::intmax_t>& corners, std::uintmax_t vertices, SurfaceFile& out) {
    if (element == layout.vertex) {
        // In single precision, as OpenMesh reads every format: a surface gives the same points
        // whichever format holds it.
        out.points.push_back({static_cast<float>(scalars[static_cast<std::size_t>(layout.xyz[0])]),
                              static_cast<float>(scalars[static_cast<std::size_t>(layout.xyz[1])]),
                              static_cast<float>(scalars[static_cast<std::size_t>(layout.xyz[2])])});
    } else if (element == layout.face) {
        if (corners.size() < 3) return "has " + std::to_string(corners.size()) + " corners: at least 3 are needed";
        for (std::intmax_t c : corners)
            if (c < 0 || static_cast<std::uintmax_t>(c) >= vertices)
                return "names vertex " + std::to_string(c) + ", not one of the " + std::to_string(vertices) + " vertices";
        for (std::size_t k = 1; k + 1 < corners.size(); ++k)
            out.triangles.push_back({static_cast<std::int32_t>(corners[0]), static_cast<std::int32_t>(corners[k]), static_cast<std::int32_t>(corners[k + 1])});
    }
    return std::nullopt;
}

// An ASCII body: each line holds exactly its element's properties, a number for a scalar, a
// length its line can hold and that many integers for a list. (OpenMesh read it as a stream of
// words, so a line with a word too many shifted every element after it, and it reserved a list's
// length before reading its items: 3444444444 corners, 2 GB at once.)
void read_ascii_body(const std::string& path, std::ifstream& file, int number, const std::vector<PlyElement>& elements,
                     const PlyLayout& layout, SurfaceFile& out) {
    const std::uintmax_t vertices = layout.vertex >= 0 ? elements[static_cast<std::size_t>(layout.vertex)].count : 0;
    std::string line;
    std::vector<double> scalars;
    std::vector<std::intmax_t> corners;
    for (std::size_t e = 0; e < elements.size(); ++e) {
        const PlyElement& element = elements[e];
        for (std::uintmax_t i = 0; i < element.count; ++i) {
            auto refuse = [&](const std::string& why) {
                out.problem = path + ": line " + std::to_string(number) + ": " + element.name + " " + std::to_string(i) + " " + why + ", in '" +
                              shown_line(line) + "'";
            };
            if (!std::getline(file, line)) {
                out.problem = path + ": the file ends in " + element.name + " " + std::to_string(i) + " of the " + std::to_string(element.count) +
                              " its header declares";
                return;
            }
            ++number;
            if (!line.empty() && line.back() == '\r') line.pop_back();
            std::istringstream words(line);
            scalars.assign(element.properties.size(), 0.0);
            corners.clear();
            for (std::size_t p = 0; p < element.properties.size(); ++p) {
                if (!element.properties[p].list) {
                    // Read as float, as the OFF reader and OpenMesh do: the same decimal gives the
                    // same point in either format (through a double it can round differently).
                    float value = 0;
                    if (!(words >> value)) return refuse("needs a number for each of its properties");
                    scalars[p] = value;
                    continue;
                }
                std::intmax_t length = 0, item = 0;
                if (!(words >> length) || length < 0 || static_cast<std::uintmax_t>(length) > (line.size() + 1) / 2)
                    return refuse("needs a list length its line can hold");
                const bool is_corners = static_cast<int>(e) == layout.face && static_cast<int>(p) == layout.corners;
                for (std::intmax_t k = 0; k < length; ++k) {
                    if (!(words >> item)) return refuse("needs " + std::to_string(length) + " integers in its list");
                    if (is_corners) corners.push_back(item);
                }
            }
            std::string extra;
            if (words >> extra) return refuse("has more words than its properties");
            if (auto problem = take_element(layout, static_cast<int>(e), scalars, corners, vertices, out)) return refuse(*problem);
        }
    }
}

// A binary body: each element's properties' bytes in the file's byte order, each list's length
// checked against the bytes left.
void read_binary_body(const std::string& path, std::ifstream& file, const std::vector<PlyElement>& elements, const PlyLayout& layout,
                      bool big_endian, std::uintmax_t size, SurfaceFile& out) {
    const std::uintmax_t vertices = layout.vertex >= 0 ? elements[static_cast<std::size_t>(layout.vertex)].count : 0;
    const std::streamoff start = file.tellg();
    std::uintmax_t at = start < 0 ? size : static_cast<std::uintmax_t>(start);  // byte offset in the file
    std::vector<unsigned char> buffer;
    // The next n bytes, into `buffer`; false where the file ends first.
    auto take = [&](std::uintmax_t n) {
        if (n > size - at) return false;
        buffer.resize(static_cast<std::size_t>(n));
        if (n > 0 && !file.read(reinterpret_cast<char*>(buffer.data()), static_cast<std::streamsize>(n))) return false;
        at += n;
        return true;
    };
    std::vector<double> scalars;
    std::vector<std::intmax_t> corners;
    for (std::size_t e = 0; e < elements.size(); ++e) {
        const PlyElement& element = elements[e];
        const bool wanted = static_cast<int>(e) == layout.vertex || static_cast<int>(e) == layout.face;
        const bool has_list = std::any_of(element.properties.begin(), element.properties.end(), [](const PlyProperty& p) { return p.list; });
        if (!wanted && !has_list) {
            // Fixed-size records of an element not used: skipped at once.
            std::uintmax_t record = 0;
            for (const PlyProperty& p : element.properties) record += ply_type_bytes(p.type);
            if (record > 0 && element.count > (size - at) / record) {
                out.problem = path + ": the binary body ends within its " + std::to_string(element.count) + " " + element.name + " records (" +
                              std::to_string(record) + " bytes each, " + std::to_string(size - at) + " bytes left at byte " + std::to_string(at) + ")";
                return;
            }
            at += element.count * record;
            file.seekg(static_cast<std::streamoff>(at));
            continue;
        }
        for (std::uintmax_t i = 0; i < element.count; ++i) {
            const std::uintmax_t record_at = at;
            auto refuse = [&](const std::string& why) {
                out.problem = path + ": " + element.name + " " + std::to_string(i) + " (at byte " + std::to_string(record_at) + " of the file) " + why;
            };
            scalars.assign(element.properties.size(), 0.0);
            corners.clear();
            for (std::size_t p = 0; p < element.properties.size(); ++p) {
                const PlyProperty& property = element.properties[p];
                if (!property.list) {
                    if (!take(ply_type_bytes(property.type))) return refuse("is cut off by the end of the file");
                    scalars[p] = ply_number(buffer.data(), property.type, big_endian);
                    continue;
                }
                if (!take(ply_type_bytes(property.count_type))) return refuse("is cut off by the end of the file");
                if (!ply_integer_type(property.count_type)) return refuse("has a list length of floating-point type " + property.count_type);
                const std::intmax_t length = ply_integer(buffer.data(), property.count_type, big_endian);
                const std::uintmax_t item = ply_type_bytes(property.type);
                if (length < 0) return refuse("declares a negative list length (" + std::to_string(length) + ")");
                if (static_cast<std::uintmax_t>(length) > (size - at) / item)
                    return refuse("declares a list of " + std::to_string(length) + " items, more than the " + std::to_string(size - at) +
                                  " bytes left in the file hold");
                if (!take(static_cast<std::uintmax_t>(length) * item)) return refuse("is cut off by the end of the file");
                if (static_cast<int>(e) == layout.face && static_cast<int>(p) == layout.corners) {
                    if (!ply_integer_type(property.type)) return refuse("has vertex indices of floating-point type " + property.type);
                    for (std::intmax_t k = 0; k < length; ++k)
                        corners.push_back(ply_integer(buffer.data() + static_cast<std::uintmax_t>(k) * item, property.type, big_endian));
                }
            }
            if (auto problem = take_element(layout, static_cast<int>(e), scalars, corners, vertices, out)) return refuse(*problem);
        }
    }
}

}  // namespace

SurfaceFile read_ply(const std::string& path) {
    SurfaceFile out;
    std::ifstream file;
    std::uintmax_t size = 0;
    if ((out.problem = open_surface_file(path, file, size))) return out;
    std::string line;
    int number = 0, vertex_line = 0;
    bool ascii = true, big_endian = false, format = false;
    std::vector<PlyElement> elements;
    auto refuse = [&](const std::string& why) {
        out.problem = path + ": line " + std::to_string(number) + " of the PLY header: " + why;
        return out;
    };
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
            if (keyword != "ply" || (words >> extra)) return refuse("expected 'ply', got '" + shown_line(line) + "'");
            continue;
        }
        if (keyword.empty() || keyword == "comment" || keyword == "obj_info") continue;
        if (keyword == "format") {
            std::string kind, version;
            words >> kind >> version;
            if ((kind != "ascii" && kind != "binary_little_endian" && kind != "binary_big_endian") || version != "1.0" || (words >> extra))
                return refuse("expected 'format ascii|binary_little_endian|binary_big_endian 1.0', got '" + shown_line(line) + "'");
            ascii = kind == "ascii";
            big_endian = kind == "binary_big_endian";
            format = true;
        } else if (keyword == "element") {
            std::string name, count_text;
            words >> name >> count_text;
            if (name.empty() || count_text.empty() || count_text.find_first_not_of("0123456789") != std::string::npos || count_text.size() > 18 ||
                (words >> extra))
                return refuse("expected 'element NAME COUNT', got '" + shown_line(line) + "'");
            elements.push_back({name, std::stoull(count_text), {}});
            if (name == "vertex" && vertex_line == 0) vertex_line = number;
        } else if (keyword == "property") {
            if (elements.empty()) return refuse("a property before any element");
            std::string type, name;
            words >> type;
            if (type == "list") {
                std::string count_type, item_type;
                words >> count_type >> item_type >> name;
                if (ply_type_bytes(count_type) == 0 || ply_type_bytes(item_type) == 0 || name.empty() || (words >> extra))
                    return refuse("expected 'property list COUNT_TYPE ITEM_TYPE NAME', got '" + shown_line(line) + "'");
                elements.back().properties.push_back({true, item_type, count_type, name});
            } else {
                words >> name;
                if (ply_type_bytes(type) == 0 || name.empty() || (words >> extra)) return refuse("expected 'property TYPE NAME', got '" + shown_line(line) + "'");
                elements.back().properties.push_back({false, type, {}, name});
            }
        } else if (keyword == "end_header") {
            // The body starts after this line's newline.
            if (words >> extra) return refuse("expected 'end_header' alone on its line, got '" + shown_line(line) + "'");
            if (!format) return refuse("end_header before any format line");
            PlyLayout layout;
            for (std::size_t e = 0; e < elements.size(); ++e) {
                if (elements[e].name == "vertex" && layout.vertex < 0) layout.vertex = static_cast<int>(e);
                if (elements[e].name == "face" && layout.face < 0) layout.face = static_cast<int>(e);
            }
            std::uintmax_t vertices = 0, faces = 0, vertex_bytes = 0;
            if (layout.vertex >= 0) {
                const PlyElement& v = elements[static_cast<std::size_t>(layout.vertex)];
                vertices = v.count;
                for (std::size_t p = 0; p < v.properties.size(); ++p) {
                    const std::string& n = v.properties[p].name;
                    const int axis = n == "x" ? 0 : n == "y" ? 1 : n == "z" ? 2 : -1;
                    if (axis >= 0 && !v.properties[p].list && layout.xyz[static_cast<std::size_t>(axis)] < 0)
                        layout.xyz[static_cast<std::size_t>(axis)] = static_cast<int>(p);
                    vertex_bytes += v.properties[p].list ? 1 : ply_type_bytes(v.properties[p].type);
                }
            }
            if (layout.vertex < 0 || std::any_of(layout.xyz.begin(), layout.xyz.end(), [](int i) { return i < 0; }))
                return refuse("end_header, but no vertex element with x, y and z properties");
            if (layout.face >= 0) {
                const PlyElement& f = elements[static_cast<std::size_t>(layout.face)];
                faces = f.count;
                for (std::size_t p = 0; p < f.properties.size(); ++p)
                    if (f.properties[p].list && (f.properties[p].name == "vertex_indices" || f.properties[p].name == "vertex_index")) {
                        layout.corners = static_cast<int>(p);
                        break;
                    }
                for (std::size_t p = 0; p < f.properties.size() && layout.corners < 0; ++p)
                    if (f.properties[p].list) layout.corners = static_cast<int>(p);
                if (faces > 0 && layout.corners < 0) return refuse("end_header, but the faces have no list of vertex indices");
            }
            // The counts against the file's size, before anything is reserved: compared by
            // division, so no product overflows; the last line may lack its newline.
            const std::uintmax_t vertex_size = std::max<std::uintmax_t>(
                ascii ? 2 * elements[static_cast<std::size_t>(layout.vertex)].properties.size() : vertex_bytes, 1);
            const std::uintmax_t face_size = ascii ? ascii_face : binary_face, room = size + 1;
            if (vertices > room / vertex_size || faces > room / face_size || vertices * vertex_size + faces * face_size > room) {
                out.problem = path + ": line " + std::to_string(vertex_line) + " declares " + std::to_string(vertices) + " vertices and " + std::to_string(faces) +
                              " faces, more than a file of " + std::to_string(size) + " bytes can hold (a corrupt header?)";
                return out;
            }
            if (vertices > 2147483647 || faces > 2147483647) return refuse("more than 2^31 - 1 vertices or faces");
            out.points.reserve(static_cast<std::size_t>(vertices));
            out.triangles.reserve(static_cast<std::size_t>(faces));
            if (ascii) read_ascii_body(path, file, number, elements, layout, out);
            else read_binary_body(path, file, elements, layout, big_endian, size, out);
            return out;
        } else {
            return refuse("unknown keyword '" + shown_line(keyword) + "'");
        }
    }
    return refuse("the file ends before end_header");
}

}  // namespace hexsheet::opt_detail
