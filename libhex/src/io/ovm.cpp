// OpenVolumeMesh ASCII reader and writer; the format and its index encoding are described in
// hexsheet/hex/io/ovm.h.
#include "hexsheet/hex/io/ovm.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <vector>

#include "io/text_scanner.h"

namespace hexsheet {
namespace {

using io_detail::fail;
using io_detail::ParseFailure;
using io_detail::TextScanner;

using Quad = std::array<std::int32_t, 4>;

/// Valid OVM that is not an all-hex mesh; turned into ErrorCode::unsupported at the entry point.
struct UnsupportedFailure {
    std::string message;
};
[[noreturn]] void unsupported(std::string message) { throw UnsupportedFailure{std::move(message)}; }

// The outward-oriented faces of a VTK hex, in OVM's HexahedralMeshTopologyKernel order
// (XF XB YF YB ZF ZB): bottom, top, +x, -x, -y, +y. The bottom loop starts at vertex 0, which is
// what makes the reader's choice of vertex 0 (first vertex of the first half-face) round-trip.
constexpr std::array<std::array<int, 4>, 6> hex_faces_outward{{
    {0, 3, 2, 1},
    {4, 5, 6, 7},
    {1, 2, 6, 5},
    {3, 0, 4, 7},
    {0, 1, 5, 4},
    {2, 3, 7, 6},
}};

constexpr std::int64_t max_count = std::numeric_limits<std::int32_t>::max() / 2;  // so 2*n+1 fits an int32

bool iequals(std::string_view a, std::string_view b) {
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i) {
        char x = a[i], y = b[i];
        if (x >= 'A' && x <= 'Z') x = static_cast<char>(x - 'A' + 'a');
        if (y >= 'A' && y <= 'Z') y = static_cast<char>(y - 'A' + 'a');
        if (x != y) return false;
    }
    return true;
}

std::string lowercase(std::string_view t) {
    std::string s(t);
    for (char& c : s)
        if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
    return s;
}

bool same_cycle(const Quad& a, const Quad& b) {
    for (int r = 0; r < 4; ++r) {
        bool equal = true;
        for (int i = 0; i < 4 && equal; ++i) equal = a[(i + r) % 4] == b[i];
        if (equal) return true;
    }
    return false;
}

Quad reversed(const Quad& q) { return {q[0], q[3], q[2], q[1]}; }

/// The scanner plus what the OVM grammar adds: '#' comments and counts checked against the bytes left.
class OvmScanner {
public:
    explicit OvmScanner(std::string_view text) : s_(text) {}

    void skip_comments() {
        for (;;) {
            s_.skip_space();
            if (s_.offset() < s_.text().size() && s_.text()[s_.offset()] == '#') s_.rest_of_line();
            else return;
        }
    }
    bool at_end() { skip_comments(); return s_.at_end(); }
    std::string_view token(const char* what) { skip_comments(); return s_.token(what); }
    std::int64_t integer(const char* what) { skip_comments(); return s_.integer(what); }
    std::int64_t integer_in(const char* what, std::int64_t lo, std::int64_t hi) {
        skip_comments();
        return s_.integer_in(what, lo, hi);
    }
    double real(const char* what) { skip_comments(); return s_.real(what); }

    /// A case-insensitive section keyword.
    void keyword(const char* expected) {
        std::string_view t = token(expected);
        if (!iequals(t, expected)) fail(where() + "expected '" + expected + "', found '" + TextScanner::shorten(t) + "'");
    }

    /// An entity count; each entity takes at least `tokens_each` tokens, so at least 2 bytes per token
    /// (the token and the blank before it). Refusing larger counts keeps a forged header from
    /// making us reserve gigabytes.
    std::int64_t count(const char* what, std::int64_t tokens_each) {
        std::int64_t n = integer_in(what, 0, max_count);
        check_room(what, n, tokens_each);
        return n;
    }
    bool has_room(std::int64_t n, std::int64_t tokens_each) const {
        std::size_t remaining = s_.text().size() - s_.offset();
        return n <= 0 || static_cast<std::uint64_t>(n) <= remaining / (2 * static_cast<std::uint64_t>(tokens_each));
    }
    void check_room(const char* what, std::int64_t n, std::int64_t tokens_each) {
        std::size_t remaining = s_.text().size() - s_.offset();
        if (!has_room(n, tokens_each))
            fail(where() + what + " " + std::to_string(n) + " is more than the remaining " + std::to_string(remaining) +
                 " bytes can hold (truncated file or wrong count?)");
    }

    std::string_view rest_of_line() { return s_.rest_of_line(); }
    std::string where() const { return s_.where(); }

private:
    TextScanner s_;
};

enum class HexFit { hex, misoriented, not_hex };

/// Finds the VTK vertex order of a cell given its 6 outward half-face loops: the first loop,
/// reversed, is the bottom 0-1-2-3 (starting at the loop's first vertex), and each bottom vertex's
/// neighbour off the bottom face is the top vertex above it. Then checks that the 6 loops are
/// exactly the outward faces of that hex.
HexFit fit_hex(const std::array<Quad, 6>& loops, std::array<std::int32_t, 8>& hex) {
    const Quad bottom = reversed(loops[0]);
    for (int i = 0; i < 4; ++i)
        for (int j = i + 1; j < 4; ++j)
            if (bottom[i] == bottom[j]) return HexFit::not_hex;
    auto bottom_index = [&](std::int32_t v) {
        for (int i = 0; i < 4; ++i)
            if (bottom[i] == v) return i;
        return -1;
    };
    std::array<std::int32_t, 4> top{-1, -1, -1, -1};
    for (int k = 1; k < 6; ++k)
        for (int i = 0; i < 4; ++i) {
            std::int32_t a = loops[k][i], c = loops[k][(i + 1) % 4];
            int ia = bottom_index(a), ic = bottom_index(c);
            if (ia >= 0 && ic < 0) {
                if (top[ia] >= 0 && top[ia] != c) return HexFit::not_hex;
                top[ia] = c;
            } else if (ic >= 0 && ia < 0) {
                if (top[ic] >= 0 && top[ic] != a) return HexFit::not_hex;
                top[ic] = a;
            }
        }
    for (int i = 0; i < 4; ++i) {
        if (top[i] < 0) return HexFit::not_hex;
        for (int j = i + 1; j < 4; ++j)
            if (top[i] == top[j]) return HexFit::not_hex;
    }
    for (int i = 0; i < 4; ++i) {
        hex[i] = bottom[i];
        hex[4 + i] = top[i];
    }
    auto matches = [&](bool ignore_orientation) {
        std::array<bool, 6> used{};
        for (const auto& f : hex_faces_outward) {
            Quad expected{hex[f[0]], hex[f[1]], hex[f[2]], hex[f[3]]};
            bool found = false;
            for (int k = 0; k < 6 && !found; ++k) {
                if (used[k]) continue;
                if (same_cycle(loops[k], expected) || (ignore_orientation && same_cycle(loops[k], reversed(expected)))) {
                    used[k] = true;
                    found = true;
                }
            }
            if (!found) return false;
        }
        return true;
    };
    if (matches(false)) return HexFit::hex;
    return matches(true) ? HexFit::misoriented : HexFit::not_hex;
}

struct PropertyType {
    int components = 1;
    bool integer = false;
};

/// The OVM property types with a plain numeric text form.
std::optional<PropertyType> property_type(const std::string& t) {
    if (t == "int" || t == "uint" || t == "short" || t == "long" || t == "ulong" || t == "bool") return PropertyType{1, true};
    if (t == "float" || t == "double") return PropertyType{1, false};
    if (t.size() >= 5 && t.compare(0, 3, "vec") == 0 && t[3] >= '2' && t[3] <= '4') {
        std::string_view scalar = std::string_view(t).substr(4);
        int n = t[3] - '0';
        if (scalar == "i" || scalar == "ui") return PropertyType{n, true};
        if (scalar == "f" || scalar == "d") return PropertyType{n, false};
    }
    return std::nullopt;
}

VolumeData parse(std::string_view content) {
    OvmScanner s(content);
    VolumeData d;
    if (s.at_end()) fail("line 1: empty file, expected 'OVM ASCII'");

    std::string_view first = s.token("'OVM ASCII'");
    if (iequals(first, "OVM")) {
        std::string_view mode = s.token("'ASCII'");
        if (iequals(mode, "BINARY")) unsupported(s.where() + "binary OVM files are not supported (write them as ASCII)");
        if (!iequals(mode, "ASCII")) fail(s.where() + "expected 'ASCII' after 'OVM', found '" + TextScanner::shorten(mode) + "'");
        s.keyword("Vertices");
    } else if (!iequals(first, "Vertices")) {
        // OpenVolumeMesh accepts a missing header line, so we do too.
        fail(s.where() + "expected 'OVM ASCII' or 'Vertices', found '" + TextScanner::shorten(first) + "'");
    }

    const std::int64_t n_vertices = s.count("vertex count", 3);
    d.points.reserve(static_cast<std::size_t>(n_vertices));
    for (std::int64_t i = 0; i < n_vertices; ++i) {
        double x = s.real("vertex x coordinate");
        double y = s.real("vertex y coordinate");
        double z = s.real("vertex z coordinate");
        d.points.push_back({x, y, z});
    }

    s.keyword("Edges");
    const std::int64_t n_edges = s.count("edge count", 2);
    std::vector<std::array<std::int32_t, 2>> edges;
    edges.reserve(static_cast<std::size_t>(n_edges));
    for (std::int64_t e = 0; e < n_edges; ++e) {
        auto a = static_cast<std::int32_t>(s.integer_in("edge vertex index", 0, n_vertices - 1));
        auto b = static_cast<std::int32_t>(s.integer_in("edge vertex index", 0, n_vertices - 1));
        if (a == b) fail(s.where() + "edge " + std::to_string(e) + " joins vertex " + std::to_string(a) + " to itself");
        edges.push_back({a, b});
    }
    auto from_vertex = [&](std::int32_t he) { return edges[static_cast<std::size_t>(he >> 1)][he & 1]; };
    auto to_vertex = [&](std::int32_t he) { return edges[static_cast<std::size_t>(he >> 1)][1 - (he & 1)]; };

    s.keyword("Faces");
    const std::int64_t n_faces = s.count("face count", 4);
    // Flat storage: the half-edges of face f are face_halfedges[face_first[f] .. face_first[f+1]).
    std::vector<std::size_t> face_first;
    std::vector<std::int32_t> face_halfedges;
    face_first.reserve(static_cast<std::size_t>(n_faces) + 1);
    face_first.push_back(0);
    for (std::int64_t f = 0; f < n_faces; ++f) {
        std::int64_t valence = s.integer_in("face valence", 3, max_count);
        s.check_room("face valence", valence, 1);
        std::size_t start = face_halfedges.size();
        for (std::int64_t i = 0; i < valence; ++i)
            face_halfedges.push_back(static_cast<std::int32_t>(s.integer_in("half-edge index", 0, 2 * n_edges - 1)));
        for (std::size_t i = start; i < face_halfedges.size(); ++i) {
            std::size_t next = i + 1 == face_halfedges.size() ? start : i + 1;
            if (to_vertex(face_halfedges[i]) != from_vertex(face_halfedges[next]))
                fail(s.where() + "face " + std::to_string(f) + ": half-edges " + std::to_string(face_halfedges[i]) + " and " +
                     std::to_string(face_halfedges[next]) + " do not join, the face is not a closed loop");
        }
        face_first.push_back(face_halfedges.size());
    }

    s.keyword("Polyhedra");
    const std::int64_t n_cells = s.count("polyhedron count", 7);
    d.hexes.reserve(static_cast<std::size_t>(n_cells));
    for (std::int64_t c = 0; c < n_cells; ++c) {
        std::int64_t valence = s.integer_in("polyhedron valence", 1, max_count);
        if (valence != 6)
            unsupported(s.where() + "polyhedron " + std::to_string(c) + " has " + std::to_string(valence) +
                        " half-faces; only hexahedra (6 quadrilaterals) are supported");
        std::array<Quad, 6> loops{};
        for (int k = 0; k < 6; ++k) {
            auto hf = static_cast<std::int32_t>(s.integer_in("half-face index", 0, 2 * n_faces - 1));
            std::size_t f = static_cast<std::size_t>(hf >> 1);
            std::size_t first_he = face_first[f], size = face_first[f + 1] - first_he;
            if (size != 4)
                unsupported(s.where() + "polyhedron " + std::to_string(c) + " is not a hexahedron: half-face " +
                            std::to_string(hf) + " has " + std::to_string(size) + " edges");
            const std::int32_t* he = &face_halfedges[first_he];
            // Side 0 walks the face's loop; side 1 walks it backwards, from the same first vertex.
            if ((hf & 1) == 0) loops[k] = {from_vertex(he[0]), from_vertex(he[1]), from_vertex(he[2]), from_vertex(he[3])};
            else loops[k] = {to_vertex(he[3]), to_vertex(he[2]), to_vertex(he[1]), to_vertex(he[0])};
        }
        std::array<std::int32_t, 8> hex{};
        switch (fit_hex(loops, hex)) {
            case HexFit::hex: d.hexes.push_back(hex); break;
            case HexFit::misoriented:
                fail(s.where() + "polyhedron " + std::to_string(c) +
                     ": its half-faces are not consistently oriented (all must point out of the cell)");
            case HexFit::not_hex:
                unsupported(s.where() + "polyhedron " + std::to_string(c) +
                            " is not a hexahedron: its 6 quadrilaterals do not form a cube");
        }
    }

    while (!s.at_end()) {
        std::string entity = lowercase(s.token("property entity"));
        std::int64_t n = 0;
        std::vector<DataArray>* target = nullptr;
        if (entity == "vprop") { n = n_vertices; target = &d.point_data; }
        else if (entity == "cprop") { n = n_cells; target = &d.cell_data; }
        else if (entity == "eprop") n = n_edges;
        else if (entity == "heprop") n = 2 * n_edges;
        else if (entity == "fprop") n = n_faces;
        else if (entity == "hfprop") n = 2 * n_faces;
        else if (entity == "mprop") n = 1;
        else
            fail(s.where() + "expected a property (VProp, EProp, HEProp, FProp, HFProp, CProp or MProp), found '" +
                 TextScanner::shorten(entity) + "'");
        std::string type_name = lowercase(s.token("property type"));
        std::string where_name = s.where();
        std::string_view name = s.rest_of_line();
        while (!name.empty() && (name.front() == ' ' || name.front() == '\t')) name.remove_prefix(1);
        while (!name.empty() && (name.back() == ' ' || name.back() == '\t')) name.remove_suffix(1);
        if (name.size() < 2 || name.front() != '"' || name.back() != '"')
            fail(where_name + "expected a quoted property name after '" + TextScanner::shorten(type_name) + "'");
        name = name.substr(1, name.size() - 2);
        std::optional<PropertyType> type = property_type(type_name);
        if (!type)
            unsupported(where_name + "property '" + TextScanner::shorten(name) + "' has type '" + TextScanner::shorten(type_name) +
                        "', which hexsheet cannot read");
        if (!s.has_room(n * type->components, 1))
            fail(where_name + "property '" + TextScanner::shorten(name) + "' needs " + std::to_string(n * type->components) +
                 " values, more than the rest of the file holds (truncated file?)");
        DataArray array{std::string(name), type->components, type->integer, {}};
        if (target) array.values.reserve(static_cast<std::size_t>(n * type->components));
        for (std::int64_t i = 0; i < n * type->components; ++i) {
            double v = type->integer ? static_cast<double>(s.integer("property value")) : s.real("property value");
            if (target) array.values.push_back(v);
        }
        if (target) target->push_back(std::move(array));
    }
    return d;
}

// ---- writing ----------------------------------------------------------------------------------

struct QuadHash {
    std::size_t operator()(const Quad& q) const {
        std::uint64_t h = 1469598103934665603ull;
        for (std::int32_t v : q) h = (h ^ static_cast<std::uint32_t>(v)) * 1099511628211ull;
        return static_cast<std::size_t>(h);
    }
};

/// The same key for a quad and its reversal: smallest vertex first, then its smaller neighbour.
Quad unoriented_key(const Quad& q) {
    int m = 0;
    for (int i = 1; i < 4; ++i)
        if (q[i] < q[m]) m = i;
    Quad r{q[m], q[(m + 1) % 4], q[(m + 2) % 4], q[(m + 3) % 4]};
    return r[1] < r[3] ? r : reversed(r);
}

void append_number(std::string& out, double v) {
    char buffer[32];
    auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, v);
    out.append(buffer, end);
}
void append_integer(std::string& out, std::int64_t v) {
    char buffer[24];
    auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, v);
    out.append(buffer, end);
}

class OvmBuilder {
public:
    explicit OvmBuilder(std::size_t n_hexes) {
        edge_index_.reserve(n_hexes * 4);
        face_index_.reserve(n_hexes * 4);
    }

    /// The half-face of `loop` (outward for the cell), creating its face and edges on first use.
    std::int32_t halfface(const Quad& loop) {
        Quad key = unoriented_key(loop);
        auto [it, inserted] = face_index_.try_emplace(key, static_cast<std::int32_t>(faces_.size()));
        if (inserted) {
            Quad he{};
            for (int i = 0; i < 4; ++i) he[i] = halfedge(loop[i], loop[(i + 1) % 4]);
            faces_.push_back(he);
            face_loops_.push_back(loop);
        }
        std::int32_t f = it->second;
        return 2 * f + (same_cycle(face_loops_[static_cast<std::size_t>(f)], loop) ? 0 : 1);
    }

    const std::vector<std::array<std::int32_t, 2>>& edges() const { return edges_; }
    const std::vector<Quad>& faces() const { return faces_; }

private:
    std::int32_t halfedge(std::int32_t a, std::int32_t b) {
        std::uint64_t key = (static_cast<std::uint64_t>(static_cast<std::uint32_t>(std::min(a, b))) << 32) |
                            static_cast<std::uint32_t>(std::max(a, b));
        auto [it, inserted] = edge_index_.try_emplace(key, static_cast<std::int32_t>(edges_.size()));
        if (inserted) edges_.push_back({a, b});
        std::int32_t e = it->second;
        return 2 * e + (edges_[static_cast<std::size_t>(e)][0] == a ? 0 : 1);
    }

    std::unordered_map<std::uint64_t, std::int32_t> edge_index_;
    std::unordered_map<Quad, std::int32_t, QuadHash> face_index_;
    std::vector<std::array<std::int32_t, 2>> edges_;
    std::vector<Quad> faces_;       ///< half-edges
    std::vector<Quad> face_loops_;  ///< vertices, in the stored direction
};

bool all_int_valued(const std::vector<double>& values) {
    for (double v : values)
        if (!(v == std::trunc(v) && std::abs(v) <= static_cast<double>(std::numeric_limits<std::int32_t>::max()))) return false;
    return true;
}

void append_property(std::string& out, const char* entity, const DataArray& a, std::size_t entities) {
    if (a.components <= 0 || a.values.size() != entities * static_cast<std::size_t>(a.components))
        throw std::invalid_argument("format_ovm: data array '" + a.name + "' has " + std::to_string(a.values.size()) +
                                    " values for " + std::to_string(entities) + " entities of " + std::to_string(a.components) +
                                    " components");
    std::string name = a.name;
    for (char& c : name)
        if (c == '\n' || c == '\r') c = ' ';  // the name lives on the header line
    const bool as_int = a.integer && all_int_valued(a.values);
    auto header = [&](const std::string& type, const std::string& n) {
        out += entity;
        out += ' ';
        out += type;
        out += " \"";
        out += n;
        out += "\"\n";
    };
    auto value = [&](double v) {
        if (as_int) append_integer(out, static_cast<std::int64_t>(v));
        else append_number(out, v);
    };
    const auto k = static_cast<std::size_t>(a.components);
    if (k <= 4) {
        header(k == 1 ? (as_int ? "int" : "double") : "vec" + std::to_string(k) + (as_int ? "i" : "d"), name);
        for (std::size_t i = 0; i < entities; ++i) {
            for (std::size_t c = 0; c < k; ++c) {
                if (c) out += ' ';
                value(a.values[i * k + c]);
            }
            out += '\n';
        }
        return;
    }
    for (std::size_t c = 0; c < k; ++c) {
        header(as_int ? "int" : "double", name + "[" + std::to_string(c) + "]");
        for (std::size_t i = 0; i < entities; ++i) {
            value(a.values[i * k + c]);
            out += '\n';
        }
    }
}

}  // namespace

Result<VolumeData> parse_ovm(std::string_view content, const std::string& source_name) {
    try {
        return parse(content);
    } catch (const ParseFailure& f) {
        return io_detail::parse_error(source_name, f.message);
    } catch (const UnsupportedFailure& f) {
        return make_error(ErrorCode::unsupported, source_name + ": " + f.message);
    }
}

std::string format_ovm(const VolumeData& data, const WriteOptions& /*options*/) {
    const auto n_points = static_cast<std::int64_t>(data.points.size());
    for (std::size_t h = 0; h < data.hexes.size(); ++h) {
        const auto& hex = data.hexes[h];
        for (int i = 0; i < 8; ++i) {
            if (hex[i] < 0 || hex[i] >= n_points)
                throw std::invalid_argument("format_ovm: hex " + std::to_string(h) + " has vertex index " +
                                            std::to_string(hex[i]) + " out of range");
            for (int j = 0; j < i; ++j)
                if (hex[i] == hex[j])
                    throw std::invalid_argument("format_ovm: hex " + std::to_string(h) + " repeats vertex " +
                                                std::to_string(hex[i]) + "; OVM cannot represent degenerate hexahedra");
        }
    }

    OvmBuilder builder(data.hexes.size());
    auto face_loop = [&](const std::array<std::int32_t, 8>& hex, int k) {
        const auto& f = hex_faces_outward[static_cast<std::size_t>(k)];
        return Quad{hex[f[0]], hex[f[1]], hex[f[2]], hex[f[3]]};
    };
    // Bottom faces first, so that each is stored starting at its hex's vertex 0 (see ovm.h).
    for (const auto& hex : data.hexes) (void)builder.halfface(face_loop(hex, 0));
    std::vector<std::array<std::int32_t, 6>> cells;
    cells.reserve(data.hexes.size());
    for (const auto& hex : data.hexes) {
        std::array<std::int32_t, 6> cell{};
        for (int k = 0; k < 6; ++k) cell[static_cast<std::size_t>(k)] = builder.halfface(face_loop(hex, k));
        cells.push_back(cell);
    }

    std::string out;
    out.reserve(64 * data.points.size() + 48 * data.hexes.size());
    out += "OVM ASCII\nVertices\n";
    append_integer(out, n_points);
    out += '\n';
    for (const Vec3& p : data.points) {
        append_number(out, p.x);
        out += ' ';
        append_number(out, p.y);
        out += ' ';
        append_number(out, p.z);
        out += '\n';
    }
    out += "Edges\n";
    append_integer(out, static_cast<std::int64_t>(builder.edges().size()));
    out += '\n';
    for (const auto& e : builder.edges()) {
        append_integer(out, e[0]);
        out += ' ';
        append_integer(out, e[1]);
        out += '\n';
    }
    out += "Faces\n";
    append_integer(out, static_cast<std::int64_t>(builder.faces().size()));
    out += '\n';
    for (const Quad& f : builder.faces()) {
        out += '4';
        for (std::int32_t he : f) {
            out += ' ';
            append_integer(out, he);
        }
        out += '\n';
    }
    out += "Polyhedra\n";
    append_integer(out, static_cast<std::int64_t>(cells.size()));
    out += '\n';
    for (const auto& c : cells) {
        out += '6';
        for (std::int32_t hf : c) {
            out += ' ';
            append_integer(out, hf);
        }
        out += '\n';
    }
    for (const DataArray& a : data.point_data) append_property(out, "VProp", a, data.points.size());
    for (const DataArray& a : data.cell_data) append_property(out, "CProp", a, data.hexes.size());
    return out;
}

}  // namespace hexsheet
