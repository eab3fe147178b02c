#include "hexsheet/hex/io/vtk_legacy.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "io/text_scanner.h"
#include "io/vtk_common.h"

namespace hexsheet {
namespace {

using io_detail::fail;
using io_detail::ParseFailure;
using io_detail::TextScanner;
namespace vtk = io_detail::vtk;
using vtk::ScalarType;

std::string upper(std::string_view s) {
    std::string u(s);
    for (char& c : u) if (c >= 'a' && c <= 'z') c = static_cast<char>(c - 'a' + 'A');
    return u;
}

/// VTK legacy type names (case-insensitive). vtkIdType is 32-bit in legacy files: VTK writes
/// its ids as int for compatibility with readers from before 64-bit ids.
std::optional<ScalarType> legacy_type(std::string_view name) {
    std::string n = upper(name);
    if (n == "UNSIGNED_CHAR" || n == "VTKTYPEUINT8") return ScalarType::uint8;
    if (n == "CHAR" || n == "SIGNED_CHAR" || n == "VTKTYPEINT8") return ScalarType::int8;
    if (n == "UNSIGNED_SHORT" || n == "VTKTYPEUINT16") return ScalarType::uint16;
    if (n == "SHORT" || n == "VTKTYPEINT16") return ScalarType::int16;
    if (n == "UNSIGNED_INT" || n == "VTKTYPEUINT32") return ScalarType::uint32;
    if (n == "INT" || n == "VTKIDTYPE" || n == "VTKTYPEINT32") return ScalarType::int32;
    if (n == "UNSIGNED_LONG" || n == "UNSIGNED_LONG_LONG" || n == "VTKTYPEUINT64") return ScalarType::uint64;
    if (n == "LONG" || n == "LONG_LONG" || n == "VTKTYPEINT64") return ScalarType::int64;
    if (n == "FLOAT" || n == "VTKTYPEFLOAT32") return ScalarType::float32;
    if (n == "DOUBLE" || n == "VTKTYPEFLOAT64") return ScalarType::float64;
    return std::nullopt;
}

/// VTK writes names with spaces and other special characters as %XX.
std::string decode_name(std::string_view s) {
    std::string out;
    auto hex = [](char c) -> int {
        if (c >= '0' && c <= '9') return c - '0';
        if (c >= 'a' && c <= 'f') return c - 'a' + 10;
        if (c >= 'A' && c <= 'F') return c - 'A' + 10;
        return -1;
    };
    for (std::size_t i = 0; i < s.size(); ++i) {
        if (s[i] == '%' && i + 2 < s.size() && hex(s[i + 1]) >= 0 && hex(s[i + 2]) >= 0) {
            out.push_back(static_cast<char>(hex(s[i + 1]) * 16 + hex(s[i + 2])));
            i += 2;
        } else {
            out.push_back(s[i]);
        }
    }
    return out;
}

std::string encode_name(const std::string& name) {
    if (name.empty()) return "unnamed";
    std::string out;
    for (char ch : name) {
        unsigned char c = static_cast<unsigned char>(ch);
        if (c <= 32 || c >= 127 || c == '%' || c == '"') {
            static const char* digits = "0123456789ABCDEF";
            out.push_back('%');
            out.push_back(digits[c >> 4]);
            out.push_back(digits[c & 15]);
        } else {
            out.push_back(ch);
        }
    }
    return out;
}

struct HeaderLine {
    std::vector<std::string_view> tokens;
    std::string where;  ///< "line N: " or "byte N: "
    std::string keyword() const { return tokens.empty() ? std::string() : upper(tokens[0]); }
};

class LegacyReader {
public:
    explicit LegacyReader(std::string_view content) : text_(content), scanner_(content) {}

    VolumeData read() {
        if (text_.empty()) fail("line 1: empty file");
        std::string_view first = scanner_.rest_of_line();
        if (first.substr(0, 22) != "# vtk DataFile Version")
            fail("line 1: not a VTK legacy file (expected '# vtk DataFile Version', found '" + TextScanner::shorten(first) + "')");
        if (scanner_.offset() >= text_.size()) fail("line 2: unexpected end of file, expected the title line");
        scanner_.rest_of_line();  // the title: free text
        auto format = next_line();
        if (!format) fail(scanner_.where() + "unexpected end of file, expected ASCII or BINARY");
        if (format->keyword() == "BINARY") binary_ = true;
        else if (format->keyword() != "ASCII")
            fail(format->where + "expected ASCII or BINARY, found '" + TextScanner::shorten(format->tokens[0]) + "'");

        auto dataset = next_line();
        if (!dataset) fail(scanner_.where() + "unexpected end of file, expected DATASET");
        if (dataset->keyword() != "DATASET")
            fail(dataset->where + "expected DATASET, found '" + TextScanner::shorten(dataset->tokens[0]) + "'");
        if (dataset->tokens.size() < 2) fail(dataset->where + "DATASET without a type");
        if (upper(dataset->tokens[1]) != "UNSTRUCTURED_GRID")
            vtk::fail_unsupported(dataset->where + "DATASET " + TextScanner::shorten(dataset->tokens[1]) +
                                  " is not supported; hexsheet reads UNSTRUCTURED_GRID");

        while (auto line = next_line()) section(*line);

        std::string end = location();
        if (have_cells_ && !have_types_) fail(end + "unexpected end of file, CELLS without CELL_TYPES");
        vtk::append_hexes(cells_where_, cells_, 0, out_.points.size(), out_);
        return std::move(out_);
    }

private:
    std::string location() {
        scanner_.skip_space();
        return past_binary_ ? "byte " + std::to_string(scanner_.offset()) + ": " : scanner_.where();
    }

    std::optional<HeaderLine> next_line() {
        scanner_.skip_space();
        if (scanner_.offset() >= text_.size()) return std::nullopt;
        HeaderLine h;
        h.where = location();
        std::string_view l = scanner_.rest_of_line();
        std::size_t i = 0;
        while (i < l.size()) {
            while (i < l.size() && (l[i] == ' ' || l[i] == '\t' || l[i] == '\r' || l[i] == '\f' || l[i] == '\v')) ++i;
            std::size_t start = i;
            while (i < l.size() && !(l[i] == ' ' || l[i] == '\t' || l[i] == '\r' || l[i] == '\f' || l[i] == '\v')) ++i;
            if (i > start) h.tokens.push_back(l.substr(start, i - start));
        }
        return h;
    }

    /// The next text starts with `keyword` (after whitespace in ASCII; exactly in binary, where the
    /// bytes after a header line may be payload).
    bool next_starts_with(std::string_view keyword) {
        if (!binary_) return upper(scanner_.peek_token()) == keyword;
        std::size_t p = scanner_.offset();
        while (p < text_.size() && (text_[p] == '\n' || text_[p] == '\r')) ++p;
        return upper(text_.substr(p, keyword.size())) == keyword;
    }

    static std::int64_t parse_int(std::string_view t, const std::string& where, const char* what) {
        std::int64_t v = 0;
        auto [ptr, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
        if (ec != std::errc() || ptr != t.data() + t.size())
            fail(where + "expected " + what + " (an integer), found '" + TextScanner::shorten(t) + "'");
        return v;
    }
    /// A count from a header line: 0 .. 2^31-1 (point indices are 32-bit).
    static std::size_t parse_count(const HeaderLine& h, std::size_t index, const char* what) {
        if (index >= h.tokens.size()) fail(h.where + h.keyword() + " without " + what);
        std::int64_t v = parse_int(h.tokens[index], h.where, what);
        if (v < 0 || v > 2147483647)
            fail(h.where + std::string(what) + " " + std::to_string(v) + " is out of range [0, 2147483647]");
        return static_cast<std::size_t>(v);
    }
    static ScalarType parse_type(const HeaderLine& h, std::size_t index) {
        if (index >= h.tokens.size()) fail(h.where + h.keyword() + " without a data type");
        std::string_view name = h.tokens[index];
        auto t = legacy_type(name);
        if (!t) {
            std::string n = upper(name);
            if (n == "STRING" || n == "UTF8_STRING" || n == "BIT" || n == "VARIANT")
                vtk::fail_unsupported(h.where + "data type '" + std::string(name) + "' is not supported");
            fail(h.where + "unknown data type '" + TextScanner::shorten(name) + "'");
        }
        return *t;
    }

    /// Checks that `count` values can fit in what is left of the file, before anything is reserved.
    std::size_t begin_payload(ScalarType type, std::size_t count, const char* what) {
        std::size_t start = scanner_.offset();
        std::size_t remaining = text_.size() - start;
        if (binary_) {
            if (count > remaining / vtk::scalar_size(type))
                fail("byte " + std::to_string(start) + ": " + what + " needs " + std::to_string(count) + " values of " +
                     std::to_string(vtk::scalar_size(type)) + " bytes, but only " + std::to_string(remaining) + " bytes remain");
        } else if (count > remaining / 2 + 1) {
            fail(location() + what + " announces " + std::to_string(count) + " values, but only " + std::to_string(remaining) +
                 " bytes remain");
        }
        return start;
    }
    void end_payload(std::size_t start, ScalarType type, std::size_t count) {
        scanner_.set_offset(start + count * vtk::scalar_size(type));
        past_binary_ = true;
    }

    /// Reads `count` values; with `coordinates`, each must be finite.
    void read_values(ScalarType type, std::size_t count, std::vector<double>& out, const char* what, bool coordinates = false) {
        std::size_t start = begin_payload(type, count, what);
        out.reserve(out.size() + count);
        if (binary_) {
            const auto* p = reinterpret_cast<const unsigned char*>(text_.data()) + start;
            std::size_t size = vtk::scalar_size(type);
            for (std::size_t i = 0; i < count; ++i) {
                double v = vtk::load_scalar(p + i * size, type, true);
                if (coordinates && !std::isfinite(v))
                    fail("byte " + std::to_string(start + i * size) + ": point " + std::to_string(i / 3) + " has a non-finite coordinate");
                out.push_back(v);
            }
            end_payload(start, type, count);
            return;
        }
        for (std::size_t i = 0; i < count; ++i) {
            std::string_view t = scanner_.token(what);
            std::string_view digits = t.size() > 1 && t[0] == '+' ? t.substr(1) : t;
            double v = 0;
            auto [ptr, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), v);
            if (ec == std::errc::result_out_of_range)
                fail(scanner_.where() + std::string(what) + " value '" + TextScanner::shorten(t) + "' overflows");
            if (ec != std::errc() || ptr != digits.data() + digits.size())
                fail(scanner_.where() + "expected " + what + " (a number), found '" + TextScanner::shorten(t) + "'");
            if (coordinates && !std::isfinite(v))
                fail(scanner_.where() + "point " + std::to_string(i / 3) + " has a non-finite coordinate ('" + TextScanner::shorten(t) + "')");
            out.push_back(v);
        }
    }

    void read_indices(ScalarType type, std::size_t count, std::vector<std::int64_t>& out, const char* what) {
        std::size_t start = begin_payload(type, count, what);
        out.reserve(out.size() + count);
        if (binary_) {
            const auto* p = reinterpret_cast<const unsigned char*>(text_.data()) + start;
            for (std::size_t i = 0; i < count; ++i) out.push_back(vtk::load_index(p + i * vtk::scalar_size(type), type, true));
            end_payload(start, type, count);
            return;
        }
        for (std::size_t i = 0; i < count; ++i) out.push_back(parse_int(scanner_.token(what), scanner_.where(), what));
    }

    void skip_metadata() {
        // METADATA ends at the first blank line (VTK 9, vtkDataReader::ReadMetaData).
        while (scanner_.offset() < text_.size()) {
            std::string_view l = scanner_.rest_of_line();
            if (l.find_first_not_of(" \t\r\f\v") == std::string_view::npos) break;
        }
    }
    void skip_metadata_if_present() {
        if (!next_starts_with("METADATA")) return;
        next_line();
        skip_metadata();
    }

    void require_target(const HeaderLine& h) {
        if (target_ == Target::none) fail(h.where + h.keyword() + " outside CELL_DATA or POINT_DATA");
    }
    std::string name_at(const HeaderLine& h, std::size_t index) {
        if (index >= h.tokens.size()) fail(h.where + h.keyword() + " without a name");
        return decode_name(h.tokens[index]);
    }

    void add_array(std::string name, int components, ScalarType type, const char* what) {
        DataArray a;
        a.name = std::move(name);
        a.components = components;
        a.integer = vtk::scalar_is_integer(type);
        read_values(type, target_count_ * static_cast<std::size_t>(components), a.values, what);
        (target_ == Target::cell ? out_.cell_data : out_.point_data).push_back(std::move(a));
        skip_metadata_if_present();
    }

    void section(const HeaderLine& h) {
        const std::string key = h.keyword();
        if (key == "POINTS") {
            if (have_points_) fail(h.where + "a second POINTS section");
            have_points_ = true;
            std::size_t n = parse_count(h, 1, "point count");
            ScalarType type = parse_type(h, 2);
            std::vector<double> xyz;
            read_values(type, 3 * n, xyz, "point coordinates", true);
            out_.points.resize(n);
            for (std::size_t i = 0; i < n; ++i) out_.points[i] = {xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]};
            skip_metadata_if_present();
        } else if (key == "CELLS") {
            if (have_cells_) fail(h.where + "a second CELLS section");
            have_cells_ = true;
            cells_where_ = h.where;
            std::size_t a = parse_count(h, 1, "cell count");
            std::size_t b = parse_count(h, 2, "cell list size");
            if (next_starts_with("OFFSETS")) read_cells_51(h, a, b);
            else read_cells_4(h, a, b);
        } else if (key == "CELL_TYPES") {
            if (!have_cells_) fail(h.where + "CELL_TYPES before CELLS");
            if (have_types_) fail(h.where + "a second CELL_TYPES section");
            have_types_ = true;
            std::size_t n = parse_count(h, 1, "cell type count");
            if (n != cells_.count())
                fail(h.where + "CELL_TYPES " + std::to_string(n) + " does not match the " + std::to_string(cells_.count()) + " cells");
            std::size_t start = begin_payload(ScalarType::int32, n, "cell types");
            cells_.types.reserve(n);
            for (std::size_t i = 0; i < n; ++i) {
                std::int64_t type;
                std::string where;
                if (binary_) {
                    std::size_t at = start + 4 * i;
                    type = vtk::load_index(reinterpret_cast<const unsigned char*>(text_.data()) + at, ScalarType::int32, true);
                    where = "byte " + std::to_string(at) + ": ";
                } else {
                    std::string_view t = scanner_.token("cell type");
                    where = scanner_.where();
                    type = parse_int(t, where, "cell type");
                }
                vtk::check_cell_type(where, i, type);
                cells_.types.push_back(type);
            }
            if (binary_) end_payload(start, ScalarType::int32, n);
        } else if (key == "CELL_DATA" || key == "POINT_DATA") {
            std::size_t n = parse_count(h, 1, "entity count");
            bool cell = key == "CELL_DATA";
            std::size_t expected = cell ? cells_.count() : out_.points.size();
            if (n != expected)
                fail(h.where + key + " " + std::to_string(n) + " does not match the " + std::to_string(expected) +
                     (cell ? " cells" : " points"));
            target_ = cell ? Target::cell : Target::point;
            target_count_ = n;
        } else if (key == "SCALARS") {
            require_target(h);
            std::string name = name_at(h, 1);
            ScalarType type = parse_type(h, 2);
            int components = 1;
            if (h.tokens.size() > 3) {
                std::int64_t c = parse_int(h.tokens[3], h.where, "component count");
                if (c < 1 || c > 4) fail(h.where + "SCALARS component count " + std::to_string(c) + " is out of range [1, 4]");
                components = static_cast<int>(c);
            }
            if (next_starts_with("LOOKUP_TABLE")) next_line();
            add_array(std::move(name), components, type, "SCALARS values");
        } else if (key == "VECTORS" || key == "NORMALS" || key == "TENSORS" || key == "TENSORS6" || key == "GLOBAL_IDS" ||
                   key == "PEDIGREE_IDS") {
            require_target(h);
            int components = key == "TENSORS" ? 9 : key == "TENSORS6" ? 6 : (key == "GLOBAL_IDS" || key == "PEDIGREE_IDS") ? 1 : 3;
            add_array(name_at(h, 1), components, parse_type(h, 2), "attribute values");
        } else if (key == "TEXTURE_COORDINATES") {
            require_target(h);
            std::string name = name_at(h, 1);
            std::size_t dim = parse_count(h, 2, "texture dimension");
            if (dim < 1 || dim > 3) fail(h.where + "texture dimension " + std::to_string(dim) + " is out of range [1, 3]");
            add_array(std::move(name), static_cast<int>(dim), parse_type(h, 3), "texture coordinates");
        } else if (key == "COLOR_SCALARS") {
            require_target(h);
            std::string name = name_at(h, 1);
            std::size_t n = parse_count(h, 2, "color component count");
            if (n < 1 || n > 4) fail(h.where + "color component count " + std::to_string(n) + " is out of range [1, 4]");
            // Floats in [0, 1] in ASCII, unsigned chars in binary.
            DataArray a{std::move(name), static_cast<int>(n), false, {}};
            read_values(binary_ ? ScalarType::uint8 : ScalarType::float32, target_count_ * n, a.values, "color values");
            if (binary_) for (double& v : a.values) v /= 255.0;
            (target_ == Target::cell ? out_.cell_data : out_.point_data).push_back(std::move(a));
        } else if (key == "LOOKUP_TABLE") {
            std::size_t n = parse_count(h, 2, "lookup table size");
            std::vector<double> discarded;
            read_values(binary_ ? ScalarType::uint8 : ScalarType::float32, 4 * n, discarded, "lookup table values");
        } else if (key == "FIELD") {
            read_field(h);
        } else if (key == "METADATA") {
            skip_metadata();
        } else {
            fail(h.where + "unknown section '" + TextScanner::shorten(h.tokens[0]) + "'");
        }
    }

    void read_cells_51(const HeaderLine& h, std::size_t offset_count, std::size_t connectivity_size) {
        auto offsets_line = next_line();
        ScalarType offset_type = parse_type(*offsets_line, 1);
        cells_.offsets.clear();
        read_indices(offset_type, offset_count, cells_.offsets, "cell offsets");
        auto connectivity_line = next_line();
        if (!connectivity_line || connectivity_line->keyword() != "CONNECTIVITY")
            fail((connectivity_line ? connectivity_line->where : location()) + "expected CONNECTIVITY after OFFSETS");
        ScalarType connectivity_type = parse_type(*connectivity_line, 1);
        read_indices(connectivity_type, connectivity_size, cells_.connectivity, "cell connectivity");
        if (offset_count == 0) cells_.offsets.push_back(0);  // "CELLS 0 0": no cells
        vtk::check_offsets(h.where, cells_.offsets, cells_.connectivity.size());
    }

    void read_cells_4(const HeaderLine& h, std::size_t cell_count, std::size_t list_size) {
        std::vector<std::int64_t> list;
        read_indices(ScalarType::int32, list_size, list, "cell list");
        if (cell_count > list_size)
            fail(h.where + "CELLS announces " + std::to_string(cell_count) + " cells in a list of " + std::to_string(list_size) + " entries");
        cells_.offsets.reserve(cell_count + 1);
        std::size_t pos = 0;
        for (std::size_t c = 0; c < cell_count; ++c) {
            if (pos >= list_size) fail(h.where + "the cell list ends before cell " + std::to_string(c));
            std::int64_t k = list[pos++];
            if (k < 0 || static_cast<std::uint64_t>(k) > list_size - pos)
                fail(h.where + "cell " + std::to_string(c) + " has " + std::to_string(k) + " points, more than are left in the list");
            cells_.connectivity.insert(cells_.connectivity.end(), list.begin() + static_cast<std::ptrdiff_t>(pos),
                                       list.begin() + static_cast<std::ptrdiff_t>(pos + static_cast<std::size_t>(k)));
            pos += static_cast<std::size_t>(k);
            cells_.offsets.push_back(static_cast<std::int64_t>(cells_.connectivity.size()));
        }
        if (pos != list_size)
            fail(h.where + "CELLS size is " + std::to_string(list_size) + ", but the cells use " + std::to_string(pos) + " entries");
    }

    void read_field(const HeaderLine& h) {
        std::size_t arrays = parse_count(h, 2, "array count");
        for (std::size_t i = 0; i < arrays; ++i) {
            auto a = next_line();
            if (!a) fail(location() + "unexpected end of file, expected field array " + std::to_string(i));
            if (a->keyword() == "NULL_ARRAY") continue;
            std::string name = decode_name(a->tokens[0]);
            std::size_t components = parse_count(*a, 1, "component count");
            std::size_t tuples = parse_count(*a, 2, "tuple count");
            ScalarType type = parse_type(*a, 3);
            if (components < 1) fail(a->where + "field array '" + name + "' has 0 components");
            if (target_ == Target::none) {
                // Dataset-level field data (TIME, CYCLE, ...) is not part of VolumeData.
                std::vector<double> discarded;
                read_values(type, components * tuples, discarded, "field values");
                skip_metadata_if_present();
                continue;
            }
            if (tuples != target_count_)
                fail(a->where + "field array '" + name + "' has " + std::to_string(tuples) + " tuples, expected " +
                     std::to_string(target_count_));
            add_array(std::move(name), static_cast<int>(components), type, "field values");
        }
    }

    enum class Target { none, cell, point };

    std::string_view text_;
    TextScanner scanner_;
    bool binary_ = false;
    bool past_binary_ = false;  ///< after a binary payload, locations are byte offsets
    VolumeData out_;
    bool have_points_ = false, have_cells_ = false, have_types_ = false;
    vtk::RawCells cells_;
    std::string cells_where_ = "line 1: ";
    Target target_ = Target::none;
    std::size_t target_count_ = 0;
};

void append_payload_value(std::string& out, double v, bool as_int, bool binary) {
    if (binary) {
        if (as_int) vtk::store_int32(out, static_cast<std::int32_t>(v), true);
        else vtk::store_double(out, v, true);
    } else if (as_int) {
        vtk::append_int(out, static_cast<std::int64_t>(v));
    } else {
        vtk::append_real(out, v);
    }
}

void write_array_values(std::string& out, const DataArray& a, bool as_int, bool binary) {
    std::size_t components = static_cast<std::size_t>(a.components);
    for (std::size_t i = 0; i < a.values.size(); ++i) {
        append_payload_value(out, a.values[i], as_int, binary);
        if (!binary) out.push_back((i + 1) % components == 0 ? '\n' : ' ');
    }
    if (binary) out.push_back('\n');
}

void write_attributes(std::string& out, const char* section, std::size_t count, const std::vector<DataArray>& arrays,
                      bool binary, bool v5) {
    if (count == 0 || arrays.empty()) return;
    out += section;
    out += ' ';
    vtk::append_int(out, static_cast<std::int64_t>(count));
    out += '\n';
    std::vector<const DataArray*> field;
    const char* int_type = v5 ? "vtktypeint32" : "int";
    for (const auto& a : arrays) {
        if (a.components > 4) { field.push_back(&a); continue; }
        bool as_int = vtk::fits_int32(a);
        out += "SCALARS " + encode_name(a.name) + " " + (as_int ? int_type : "double") + " " + std::to_string(a.components) +
               "\nLOOKUP_TABLE default\n";
        write_array_values(out, a, as_int, binary);
    }
    if (field.empty()) return;
    out += "FIELD FieldData " + std::to_string(field.size()) + "\n";
    for (const DataArray* a : field) {
        bool as_int = vtk::fits_int32(*a);
        out += encode_name(a->name) + " " + std::to_string(a->components) + " " + std::to_string(count) + " " +
               (as_int ? int_type : "double") + "\n";
        write_array_values(out, *a, as_int, binary);
    }
}

}  // namespace

Result<VolumeData> parse_vtk_legacy(std::string_view content, const std::string& source_name) {
    try {
        return LegacyReader(content).read();
    } catch (const ParseFailure& f) {
        return io_detail::parse_error(source_name, f.message);
    } catch (const vtk::UnsupportedFailure& f) {
        return make_error(ErrorCode::unsupported, source_name + ": " + f.message);
    } catch (const std::bad_alloc&) {
        return io_detail::parse_error(source_name, "out of memory");
    }
}

std::string format_vtk_legacy(const VolumeData& data, const WriteOptions& options) {
    if (options.vtk_legacy_version != 4 && options.vtk_legacy_version != 5)
        throw std::invalid_argument("format_vtk_legacy: vtk_legacy_version must be 4 or 5, not " +
                                    std::to_string(options.vtk_legacy_version));
    vtk::check_writable(data, "format_vtk_legacy");
    const bool binary = options.binary;
    const bool v5 = options.vtk_legacy_version == 5;
    const std::size_t n_points = data.points.size(), n_hexes = data.hexes.size();

    std::string out;
    out.reserve(128 + n_points * (binary ? 24 : 60) + n_hexes * (binary ? 80 : 100));
    out += v5 ? "# vtk DataFile Version 5.1\n" : "# vtk DataFile Version 4.2\n";
    out += "hexsheet\n";
    out += binary ? "BINARY\n" : "ASCII\n";
    out += "DATASET UNSTRUCTURED_GRID\n";

    out += "POINTS " + std::to_string(n_points) + " double\n";
    for (const Vec3& p : data.points)
        for (int c = 0; c < 3; ++c) {
            if (binary) vtk::store_double(out, p[c], true);
            else { vtk::append_real(out, p[c]); out.push_back(c == 2 ? '\n' : ' '); }
        }
    if (binary) out += '\n';

    auto put_index = [&](std::int64_t v, bool wide, char separator) {
        if (binary) {
            if (wide) vtk::store_int64(out, v, true);
            else vtk::store_int32(out, static_cast<std::int32_t>(v), true);
        } else {
            vtk::append_int(out, v);
            out.push_back(separator);
        }
    };
    if (v5) {
        out += "CELLS " + std::to_string(n_hexes + 1) + " " + std::to_string(8 * n_hexes) + "\nOFFSETS vtktypeint64\n";
        for (std::size_t c = 0; c <= n_hexes; ++c) put_index(static_cast<std::int64_t>(8 * c), true, '\n');
        if (binary) out += '\n';
        out += "CONNECTIVITY vtktypeint64\n";
        for (const auto& h : data.hexes)
            for (int k = 0; k < 8; ++k) put_index(h[static_cast<std::size_t>(k)], true, k == 7 ? '\n' : ' ');
    } else {
        out += "CELLS " + std::to_string(n_hexes) + " " + std::to_string(9 * n_hexes) + "\n";
        for (const auto& h : data.hexes) {
            put_index(8, false, ' ');
            for (int k = 0; k < 8; ++k) put_index(h[static_cast<std::size_t>(k)], false, k == 7 ? '\n' : ' ');
        }
    }
    if (binary) out += '\n';
    out += "CELL_TYPES " + std::to_string(n_hexes) + "\n";
    for (std::size_t c = 0; c < n_hexes; ++c) put_index(vtk::vtk_hexahedron, false, '\n');
    if (binary) out += '\n';

    write_attributes(out, "CELL_DATA", n_hexes, data.cell_data, binary, v5);
    write_attributes(out, "POINT_DATA", n_points, data.point_data, binary, v5);
    return out;
}

}  // namespace hexsheet
