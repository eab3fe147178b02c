// MEDIT / Gamma Mesh Format ASCII reading and writing.
// Format reference: https://github.com/LoicMarechal/libMeshb (docs/libMeshb7.pdf), and the
// readers of HexaLab and meshio, which this follows where the reference is silent.
#include "hexsheet/hex/io/medit.h"

#include <algorithm>
#include <charconv>
#include <climits>
#include <cmath>
#include <cstdint>
#include <stdexcept>

#include "io/text_scanner.h"

namespace hexsheet {
namespace {

using io_detail::fail;
using io_detail::ParseFailure;
using io_detail::TextScanner;

struct Unsupported {
    std::string message;
};

bool iequals(std::string_view a, std::string_view b) {
    return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
               return (x >= 'A' && x <= 'Z' ? x + 32 : x) == (y >= 'A' && y <= 'Z' ? y + 32 : y);
           });
}

/// Sections read and skipped, with the number of values per entry.
struct SkippedSection {
    const char* keyword;
    int values;
};
constexpr SkippedSection skipped_sections[] = {
    {"Edges", 3},
    {"Triangles", 4},
    {"Quadrilaterals", 5},
    {"Corners", 1},
    {"Ridges", 1},
    {"RequiredVertices", 1},
    {"RequiredEdges", 1},
    {"RequiredTriangles", 1},
    {"RequiredQuadrilaterals", 1},
    {"Normals", 3},
    {"NormalAtVertices", 2},
    {"NormalAtTriangleVertices", 3},
    {"NormalAtQuadrilateralVertices", 3},
    {"Tangents", 3},
    {"TangentAtVertices", 2},
    {"TangentAtEdges", 3},
    {"SubDomainFromMesh", 4},
    {"SubDomainFromGeom", 4},
    {"VertexOnGeometricVertex", 2},
    {"VertexOnGeometricEdge", 3},
    {"VertexOnGeometricTriangle", 4},
    {"VertexOnGeometricQuadrilateral", 4},
    {"EdgeOnGeometricEdge", 2},
    {"TriangleOnGeometricTriangle", 2},
    {"QuadrilateralOnGeometricQuadrilateral", 2},
};

/// Volume elements hexsheet does not read: keyword and values per entry.
constexpr SkippedSection other_volume_sections[] = {{"Tetrahedra", 5}, {"Prisms", 7}, {"Pyramids", 6}};

class MeditReader {
public:
    explicit MeditReader(std::string_view text) : text_(text), scanner_(text) {}

    VolumeData read() {
        if (at_end()) fail("line 1: empty file");
        std::string_view first = scanner_.token("MeshVersionFormatted");
        if (!iequals(first, "MeshVersionFormatted"))
            fail(scanner_.where() + "expected 'MeshVersionFormatted', found '" + TextScanner::shorten(first) +
                 "' (not a MEDIT .mesh file)");
        std::int64_t version = integer("mesh version", INT32_MIN, INT32_MAX);
        if (version < 1 || version > 4)
            unsupported("MeshVersionFormatted " + std::to_string(version) + " is not supported (only 1 to 4)");

        VolumeData d;
        DataArray material{"material", 1, true, {}};
        DataArray references{"medit:ref", 1, true, {}};
        bool vertices_read = false;
        std::int64_t dimension = 0;
        for (;;) {
            if (at_end()) fail(scanner_.where() + "unexpected end of file, expected 'End'");
            std::string_view keyword = scanner_.token("keyword");
            if (iequals(keyword, "End")) break;
            if (iequals(keyword, "Dimension")) {
                dimension = integer("dimension", INT32_MIN, INT32_MAX);
                if (dimension != 3) unsupported("Dimension " + std::to_string(dimension) + " is not supported (only 3)");
            } else if (iequals(keyword, "Vertices")) {
                if (dimension == 0) fail(scanner_.where() + "Vertices before Dimension");
                if (vertices_read) fail(scanner_.where() + "second Vertices section");
                vertices_read = true;
                std::int64_t count = integer("number of vertices", 0, INT32_MAX);
                check_count(count, 4, "vertex");
                d.points.reserve(static_cast<std::size_t>(count));
                references.values.reserve(static_cast<std::size_t>(count));
                for (std::int64_t i = 0; i < count; ++i) {
                    Vec3 p;
                    p.x = real("x coordinate");
                    p.y = real("y coordinate");
                    p.z = real("z coordinate");
                    d.points.push_back(p);
                    references.values.push_back(static_cast<double>(integer("vertex reference", INT32_MIN, INT32_MAX)));
                }
            } else if (iequals(keyword, "Hexahedra") || iequals(keyword, "Hexaedra")) {
                if (!vertices_read) fail(scanner_.where() + "Hexahedra before Vertices");
                std::int64_t count = integer("number of hexahedra", 0, INT32_MAX);
                check_count(count, 9, "hexahedron");
                d.hexes.reserve(d.hexes.size() + static_cast<std::size_t>(count));
                material.values.reserve(material.values.size() + static_cast<std::size_t>(count));
                const auto vertices = static_cast<std::int64_t>(d.points.size());
                for (std::int64_t i = 0; i < count; ++i) {
                    std::array<std::int32_t, 8> hex{};
                    for (auto& v : hex) v = static_cast<std::int32_t>(integer("vertex index", 1, vertices) - 1);
                    d.hexes.push_back(hex);
                    material.values.push_back(static_cast<double>(integer("hexahedron reference", INT32_MIN, INT32_MAX)));
                }
            } else if (iequals(keyword, "Identifier") || iequals(keyword, "Geometry")) {
                skip_comments();
                scanner_.rest_of_line();
            } else if (const SkippedSection* s = find(skipped_sections, keyword)) {
                skip_entries(s->keyword, s->values);
            } else if (const SkippedSection* v = find(other_volume_sections, keyword)) {
                std::size_t line = scanner_.line();
                std::int64_t count = integer("number of elements", 0, INT32_MAX);
                if (count > 0)
                    unsupported("line " + std::to_string(line) + ": " + std::to_string(count) + " " + v->keyword +
                                ": only hexahedral meshes are read");
            } else {
                fail(scanner_.where() + "unknown keyword '" + TextScanner::shorten(keyword) + "'");
            }
        }
        if (!vertices_read) fail(scanner_.where() + "no Vertices section before End");
        d.cell_data.push_back(std::move(material));
        if (std::any_of(references.values.begin(), references.values.end(), [](double r) { return r != 0.0; }))
            d.point_data.push_back(std::move(references));
        return d;
    }

private:
    template <std::size_t N>
    static const SkippedSection* find(const SkippedSection (&table)[N], std::string_view keyword) {
        for (const SkippedSection& s : table)
            if (iequals(keyword, s.keyword)) return &s;
        return nullptr;
    }

    [[noreturn]] void unsupported(const std::string& message) {
        throw Unsupported{message.rfind("line ", 0) == 0 ? message : scanner_.where() + message};
    }

    /// Skips whitespace and `#` comments.
    void skip_comments() {
        for (;;) {
            scanner_.skip_space();
            if (scanner_.offset() < text_.size() && text_[scanner_.offset()] == '#') scanner_.rest_of_line();
            else return;
        }
    }
    bool at_end() {
        skip_comments();
        return scanner_.offset() >= text_.size();
    }
    std::int64_t integer(const char* what, std::int64_t lo, std::int64_t hi) {
        skip_comments();
        return scanner_.integer_in(what, lo, hi);
    }
    double real(const char* what) {
        skip_comments();
        return scanner_.real(what);
    }

    /// Fails unless `count` entries of `tokens` tokens (each at least two bytes with its
    /// separator) fit in what is left of the file.
    void check_count(std::int64_t count, int tokens, const char* what) {
        std::size_t remaining = text_.size() - scanner_.offset();
        if (static_cast<std::uint64_t>(count) > (remaining + 1) / (2 * static_cast<std::size_t>(tokens)))
            fail(scanner_.where() + std::string(what) + " count " + std::to_string(count) +
                 " exceeds what the remaining " + std::to_string(remaining) + " bytes can hold");
    }

    void skip_entries(const char* keyword, int values) {
        std::int64_t count = integer("number of entries", 0, INT32_MAX);
        check_count(count, values, keyword);
        for (std::int64_t i = 0; i < count; ++i)
            for (int k = 0; k < values; ++k) real("value");
    }

    std::string_view text_;
    TextScanner scanner_;
};

void append_real(std::string& out, double v) {
    char buffer[32];
    auto r = std::to_chars(buffer, buffer + sizeof buffer, v);
    out.append(buffer, r.ptr);
}
void append_integer(std::string& out, std::int64_t v) {
    char buffer[24];
    auto r = std::to_chars(buffer, buffer + sizeof buffer, v);
    out.append(buffer, r.ptr);
}

/// The integer references of `array` (or zeros), checked.
std::vector<std::int32_t> references_of(const DataArray* array, std::size_t count, const char* kind) {
    std::vector<std::int32_t> refs(count, 0);
    if (!array) return refs;
    if (array->components != 1 || array->values.size() != count)
        throw std::invalid_argument(std::string("format_medit: ") + kind + " data '" + array->name +
                                    "' does not have one value per entity");
    for (std::size_t i = 0; i < count; ++i) {
        double v = std::round(array->values[i]);
        if (!(v >= INT32_MIN && v <= INT32_MAX))
            throw std::invalid_argument(std::string("format_medit: ") + kind + " data '" + array->name +
                                        "' has a value that is not a 32-bit integer");
        refs[i] = static_cast<std::int32_t>(v);
    }
    return refs;
}

}  // namespace

Result<VolumeData> parse_medit(std::string_view content, const std::string& source_name) {
    try {
        return MeditReader(content).read();
    } catch (const ParseFailure& failure) {
        return io_detail::parse_error(source_name, failure.message);
    } catch (const Unsupported& failure) {
        return make_error(ErrorCode::unsupported, source_name + ": " + failure.message);
    } catch (const std::bad_alloc&) {
        return make_error(ErrorCode::io, source_name + ": out of memory");
    }
}

std::string format_medit(const VolumeData& d, const WriteOptions& /*options*/) {
    for (const Vec3& p : d.points)
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
            throw std::invalid_argument("format_medit: a point coordinate is not finite");
    for (std::size_t i = 0; i < d.hexes.size(); ++i)
        for (std::int32_t v : d.hexes[i])
            if (v < 0 || static_cast<std::size_t>(v) >= d.points.size())
                throw std::invalid_argument("format_medit: hex " + std::to_string(i) + " has vertex index " +
                                            std::to_string(v) + " out of range");
    std::vector<std::int32_t> point_refs = references_of(d.find_point_data("medit:ref"), d.points.size(), "point");
    std::vector<std::int32_t> hex_refs = references_of(d.find_cell_data("material"), d.hexes.size(), "cell");

    std::string out;
    out.reserve(64 + d.points.size() * 64 + d.hexes.size() * 64);
    out += "MeshVersionFormatted 2\nDimension 3\n\nVertices\n";
    append_integer(out, static_cast<std::int64_t>(d.points.size()));
    out += '\n';
    for (std::size_t i = 0; i < d.points.size(); ++i) {
        const Vec3& p = d.points[i];
        append_real(out, p.x);
        out += ' ';
        append_real(out, p.y);
        out += ' ';
        append_real(out, p.z);
        out += ' ';
        append_integer(out, point_refs[i]);
        out += '\n';
    }
    out += "\nHexahedra\n";
    append_integer(out, static_cast<std::int64_t>(d.hexes.size()));
    out += '\n';
    for (std::size_t i = 0; i < d.hexes.size(); ++i) {
        for (std::int32_t v : d.hexes[i]) {
            append_integer(out, static_cast<std::int64_t>(v) + 1);
            out += ' ';
        }
        append_integer(out, hex_refs[i]);
        out += '\n';
    }
    out += "\nEnd\n";
    return out;
}

}  // namespace hexsheet
