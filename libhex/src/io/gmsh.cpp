// Gmsh MSH 4.1 (ASCII and binary) and MSH 2.2 (ASCII) reading, MSH 4.1 writing.
// Format reference: https://gmsh.info/doc/texinfo/gmsh.html#MSH-file-format
#include "hexsheet/hex/io/gmsh.h"

#include <algorithm>
#include <charconv>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <map>
#include <numeric>
#include <stdexcept>
#include <unordered_map>

#include "io/text_scanner.h"

namespace hexsheet {
namespace {

using io_detail::fail;
using io_detail::ParseFailure;
using io_detail::TextScanner;

/// Thrown for valid input the reader does not handle; becomes ErrorCode::unsupported.
struct Unsupported {
    std::string message;
};
[[noreturn]] void unsupported(std::string message) { throw Unsupported{std::move(message)}; }

constexpr int hex_type = 5;

/// Node count of the 0D, 1D and 2D element types the reader skips (Gmsh's GmshDefines.h), or 0.
int skipped_type_node_count(std::int64_t type) {
    switch (type) {
        case 15: return 1;   // point
        case 1: return 2;    // lines of order 1..10
        case 8: return 3;
        case 26: return 4;
        case 27: return 5;
        case 28: return 6;
        case 62: return 7;
        case 63: return 8;
        case 64: return 9;
        case 65: return 10;
        case 66: return 11;
        case 2: return 3;    // triangles
        case 9: return 6;
        case 20: return 9;
        case 21: return 10;
        case 22: return 12;
        case 23: return 15;
        case 24: return 15;
        case 25: return 21;
        case 42: return 28;
        case 43: return 36;
        case 44: return 45;
        case 45: return 55;
        case 46: return 66;
        case 52: return 18;
        case 53: return 21;
        case 54: return 24;
        case 55: return 27;
        case 56: return 30;
        case 3: return 4;    // quadrangles
        case 10: return 9;
        case 16: return 8;
        case 36: return 16;
        case 37: return 25;
        case 38: return 36;
        case 39: return 12;
        case 40: return 16;
        case 41: return 20;
        case 47: return 49;
        case 48: return 64;
        case 49: return 81;
        case 50: return 100;
        case 51: return 121;
        case 57: return 24;
        case 58: return 28;
        case 59: return 32;
        case 60: return 36;
        case 61: return 40;
        default: return 0;
    }
}

std::string type_description(std::int64_t type) {
    switch (type) {
        case 4: return "type 4 (4-node tetrahedron)";
        case 6: return "type 6 (6-node prism)";
        case 7: return "type 7 (5-node pyramid)";
        case 11: return "type 11 (10-node tetrahedron)";
        case 12: return "type 12 (27-node hexahedron)";
        case 13: return "type 13 (18-node prism)";
        case 14: return "type 14 (14-node pyramid)";
        case 17: return "type 17 (20-node hexahedron)";
        case 18: return "type 18 (15-node prism)";
        case 19: return "type 19 (13-node pyramid)";
        default: return "type " + std::to_string(type);
    }
}

/// Maps sparse tags to 0-based positions in their sorted order.
class TagIndex {
public:
    /// `sorted` must be strictly increasing.
    void assign(std::vector<std::uint64_t> sorted) {
        tags_ = std::move(sorted);
        contiguous_ = tags_.empty() || tags_.back() - tags_.front() + 1 == tags_.size();
    }
    /// The position of `tag`, or -1.
    std::int64_t find(std::uint64_t tag) const {
        if (tags_.empty()) return -1;
        if (contiguous_) {
            if (tag < tags_.front() || tag > tags_.back()) return -1;
            return static_cast<std::int64_t>(tag - tags_.front());
        }
        auto it = std::lower_bound(tags_.begin(), tags_.end(), tag);
        if (it == tags_.end() || *it != tag) return -1;
        return it - tags_.begin();
    }
    std::size_t size() const { return tags_.size(); }

private:
    std::vector<std::uint64_t> tags_;
    bool contiguous_ = true;
};

/// The permutation that sorts `tags` (stable), or an empty vector when they already are sorted.
std::vector<std::size_t> sorting_permutation(const std::vector<std::uint64_t>& tags) {
    if (std::is_sorted(tags.begin(), tags.end())) return {};
    std::vector<std::size_t> order(tags.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return tags[a] < tags[b]; });
    return order;
}

/// The first tag that occurs twice in sorted `tags`, or 0.
std::uint64_t first_duplicate(const std::vector<std::uint64_t>& sorted) {
    auto it = std::adjacent_find(sorted.begin(), sorted.end());
    return it == sorted.end() ? 0 : *it;
}

struct HexRecord {
    std::uint64_t tag = 0;
    std::array<std::int32_t, 8> nodes{};
    std::int64_t entity = 0;    ///< MSH 4: volume entity tag; MSH 2: elementary tag
    std::int64_t physical = 0;  ///< MSH 2: physical tag (0 = none)
};

struct DataSection {
    DataArray array;
    std::int64_t time_step = 0;
};

class MshReader {
public:
    explicit MshReader(std::string_view text) : text_(text), scanner_(text), data_budget_(text.size() + data_allowance) {}

    VolumeData read() {
        try {
            return read_sections();
        } catch (ParseFailure& failure) {
            // Text tokens of a binary file: line numbers stop meaning anything after the first
            // binary payload, so report the byte offset instead.
            if (binary_ && failure.message.rfind("line ", 0) == 0) {
                std::size_t colon = failure.message.find(": ");
                if (colon != std::string::npos)
                    failure.message = "byte " + std::to_string(scanner_.offset()) + failure.message.substr(colon);
            }
            throw;
        }
    }

private:
    // ---- location and low-level reading -------------------------------------------------------

    std::string where() const {
        return binary_ ? "byte " + std::to_string(scanner_.offset()) + ": " : scanner_.where();
    }
    std::size_t remaining() const { return text_.size() - std::min(scanner_.offset(), text_.size()); }

    /// Fails unless `count` items of at least `binary_bytes` (binary) or `ascii_tokens` tokens
    /// (ASCII, each at least two bytes with its separator) fit in what is left of the file.
    void check_count(std::uint64_t count, std::size_t binary_bytes, std::size_t ascii_tokens, const std::string& what) {
        std::size_t each = binary_ ? binary_bytes : 2 * ascii_tokens;
        if (each == 0) return;
        std::uint64_t fit = (remaining() + 1) / each;
        if (count > fit)
            fail(where() + what + " count " + std::to_string(count) + " exceeds what the remaining " +
                 std::to_string(remaining()) + " bytes can hold");
    }

    template <typename T>
    T raw(const char* what) {
        std::size_t pos = scanner_.offset();
        if (pos > text_.size() || text_.size() - pos < sizeof(T))
            fail("byte " + std::to_string(pos) + ": unexpected end of file, expected " + what + " (" +
                 std::to_string(sizeof(T)) + " bytes)");
        unsigned char bytes[sizeof(T)];
        std::memcpy(bytes, text_.data() + pos, sizeof(T));
        if (swap_) std::reverse(bytes, bytes + sizeof(T));
        T value;
        std::memcpy(&value, bytes, sizeof(T));
        scanner_.set_offset(pos + sizeof(T));
        return value;
    }

    /// An unsigned count or tag (size_t in binary files) in [lo, hi].
    std::uint64_t size_value(const char* what, std::uint64_t lo, std::uint64_t hi) {
        if (!binary_) {
            std::int64_t limit = static_cast<std::int64_t>(std::min<std::uint64_t>(hi, INT64_MAX));
            return static_cast<std::uint64_t>(scanner_.integer_in(what, static_cast<std::int64_t>(lo), limit));
        }
        std::size_t pos = scanner_.offset();
        std::uint64_t v = raw<std::uint64_t>(what);
        if (v < lo || v > hi)
            fail("byte " + std::to_string(pos) + ": " + what + " " + std::to_string(v) + " is out of range [" +
                 std::to_string(lo) + ", " + std::to_string(hi) + "]");
        return v;
    }
    /// An int (4 bytes in binary files) in [lo, hi].
    std::int64_t int_value(const char* what, std::int64_t lo = INT32_MIN, std::int64_t hi = INT32_MAX) {
        if (!binary_) return scanner_.integer_in(what, lo, hi);
        std::size_t pos = scanner_.offset();
        std::int64_t v = raw<std::int32_t>(what);
        if (v < lo || v > hi)
            fail("byte " + std::to_string(pos) + ": " + what + " " + std::to_string(v) + " is out of range [" +
                 std::to_string(lo) + ", " + std::to_string(hi) + "]");
        return v;
    }
    /// A finite double.
    double real_value(const char* what) {
        if (!binary_) return scanner_.real(what);
        std::size_t pos = scanner_.offset();
        double v = raw<double>(what);
        if (!std::isfinite(v)) fail("byte " + std::to_string(pos) + ": " + what + " is not finite");
        return v;
    }

    /// Consumes the end of the header line before a binary payload.
    void begin_payload() {
        if (!binary_) return;
        std::string_view rest = scanner_.rest_of_line();
        if (rest.find_first_not_of(" \t") != std::string_view::npos)
            fail(where() + "unexpected '" + TextScanner::shorten(rest) + "' before the binary data");
    }

    void expect_end(const char* end_marker) {
        std::string_view t = scanner_.token(end_marker);
        if (t != end_marker)
            fail(where() + "expected '" + end_marker + "', found '" + TextScanner::shorten(t) + "'");
    }

    // ---- sections -----------------------------------------------------------------------------

    VolumeData read_sections() {
        if (scanner_.at_end()) fail("line 1: empty file");
        std::string_view first = scanner_.token("$MeshFormat");
        if (first != "$MeshFormat")
            fail(scanner_.where() + "expected '$MeshFormat', found '" + TextScanner::shorten(first) +
                 "' (not a Gmsh MSH file)");
        read_mesh_format();
        while (!scanner_.at_end()) {
            std::size_t section_line = scanner_.line();
            std::string_view t = scanner_.token("section");
            if (t.empty() || t[0] != '$')
                fail(where() + "expected a section header ($Name), found '" + TextScanner::shorten(t) + "'");
            std::string name(t.substr(1));
            if (name == "MeshFormat") fail(where() + "second $MeshFormat section");
            else if (name == "PhysicalNames") read_physical_names();
            else if (name == "Entities" && version_ == 4) read_entities();
            else if (name == "PartitionedEntities")
                unsupported(where() + "partitioned meshes ($PartitionedEntities) are not supported");
            else if (name == "Nodes") read_nodes(section_line);
            else if (name == "Elements") read_elements();
            else if (name == "NodeData") read_data(false);
            else if (name == "ElementData") read_data(true);
            else skip_section(name);
        }
        // A mesh needs both; a file cut at a section boundary must not read as an empty mesh.
        if (!nodes_read_) fail(where() + "unexpected end of file, no $Nodes section");
        if (!elements_read_) fail(where() + "unexpected end of file, no $Elements section");
        return assemble();
    }

    void read_mesh_format() {
        std::string_view version = scanner_.token("MSH version");
        std::int64_t file_type = scanner_.integer_in("file-type", 0, 1);
        std::int64_t data_size = scanner_.integer_in("data-size", 1, 64);
        if (version == "4.1") version_ = 4;
        else if (version == "2.2" || version == "2.1" || version == "2.0" || version == "2") version_ = 2;
        else if (version == "4" || version == "4.0")
            unsupported(scanner_.where() + "MSH 4.0 is not supported (Gmsh 4.2 and later write 4.1)");
        else
            unsupported(scanner_.where() + "MSH version '" + TextScanner::shorten(version) +
                        "' is not supported (only 4.1 and 2.2)");
        if (file_type == 1) {
            if (version_ == 2) unsupported(scanner_.where() + "binary MSH 2 files are not supported (only ASCII)");
            if (data_size != 8)
                unsupported(scanner_.where() + "binary data-size " + std::to_string(data_size) +
                            " is not supported (only 8)");
            binary_ = true;
            begin_payload();
            std::size_t pos = scanner_.offset();
            std::uint32_t one = raw<std::uint32_t>("endianness check int");
            if (one == 0x01000000u) swap_ = true;
            else if (one != 1u)
                fail("byte " + std::to_string(pos) + ": endianness check int is " + std::to_string(one) +
                     ", expected 1 (in either byte order)");
        }
        expect_end("$EndMeshFormat");
    }

    void read_physical_names() {
        std::int64_t count = scanner_.integer_in("number of physical names", 0, INT32_MAX);
        bool was_binary = binary_;
        binary_ = false;  // this section is ASCII even in binary files
        check_count(static_cast<std::uint64_t>(count), 0, 3, "physical name");
        binary_ = was_binary;
        for (std::int64_t i = 0; i < count; ++i) {
            scanner_.integer_in("physical dimension", 0, 3);
            scanner_.integer_in("physical tag", INT32_MIN, INT32_MAX);
            scanner_.skip_space();
            if (scanner_.rest_of_line().empty()) fail(where() + "physical name missing");
        }
        expect_end("$EndPhysicalNames");
    }

    void read_entities() {
        begin_payload();
        std::uint64_t counts[4];
        for (auto& c : counts) c = size_value("number of entities", 0, UINT64_MAX);
        for (int dim = 0; dim < 4; ++dim) {
            std::size_t doubles = dim == 0 ? 3 : 6;
            check_count(counts[dim], 4 + 8 * doubles + 8 + (dim > 0 ? 8 : 0), 2 + doubles + (dim > 0 ? 1 : 0),
                        "entity");
            for (std::uint64_t e = 0; e < counts[dim]; ++e) {
                std::int64_t tag = int_value("entity tag");
                for (std::size_t k = 0; k < doubles; ++k) real_value("entity bounding box coordinate");
                std::uint64_t physicals = size_value("number of physical tags", 0, UINT64_MAX);
                check_count(physicals, 4, 1, "physical tag");
                std::int64_t first_physical = 0;
                for (std::uint64_t p = 0; p < physicals; ++p) {
                    std::int64_t physical = int_value("physical tag");
                    if (p == 0) first_physical = physical;
                }
                if (dim == 3 && physicals > 0) volume_physical_.emplace(tag, first_physical);
                if (dim > 0) {
                    std::uint64_t bounding = size_value("number of bounding entities", 0, UINT64_MAX);
                    check_count(bounding, 4, 1, "bounding entity");
                    for (std::uint64_t b = 0; b < bounding; ++b) int_value("bounding entity tag");
                }
            }
        }
        expect_end("$EndEntities");
    }

    void read_nodes(std::size_t section_line) {
        if (nodes_read_) fail(where() + "second $Nodes section");
        nodes_read_ = true;
        nodes_line_ = section_line;
        begin_payload();
        std::vector<std::uint64_t> tags;
        std::vector<Vec3> coordinates;
        if (version_ == 2) {
            std::int64_t count = scanner_.integer_in("number of nodes", 0, INT32_MAX);
            check_count(static_cast<std::uint64_t>(count), 0, 4, "node");
            tags.reserve(static_cast<std::size_t>(count));
            coordinates.reserve(static_cast<std::size_t>(count));
            for (std::int64_t i = 0; i < count; ++i) {
                tags.push_back(static_cast<std::uint64_t>(scanner_.integer_in("node tag", 1, INT64_MAX)));
                Vec3 p;
                p.x = scanner_.real("x coordinate");
                p.y = scanner_.real("y coordinate");
                p.z = scanner_.real("z coordinate");
                coordinates.push_back(p);
            }
        } else {
            std::uint64_t blocks = size_value("number of node blocks", 0, UINT64_MAX);
            std::uint64_t total = size_value("number of nodes", 0, INT32_MAX);
            size_value("minimum node tag", 0, UINT64_MAX);
            size_value("maximum node tag", 0, UINT64_MAX);
            check_count(total, 32, 4, "node");
            check_count(blocks, 20, 4, "node block");
            tags.reserve(total);
            coordinates.reserve(total);
            for (std::uint64_t b = 0; b < blocks; ++b) {
                std::int64_t dim = int_value("entity dimension", 0, 3);
                int_value("entity tag");
                std::int64_t parametric = int_value("parametric flag", 0, 1);
                std::uint64_t in_block = size_value("number of nodes in block", 0, UINT64_MAX);
                if (in_block > total - tags.size())
                    fail(where() + "node blocks hold more nodes than the " + std::to_string(total) +
                         " of the $Nodes header");
                std::size_t extra = parametric ? static_cast<std::size_t>(dim) : 0;
                check_count(in_block, 8 + 8 * (3 + extra), 4 + extra, "node");
                for (std::uint64_t i = 0; i < in_block; ++i)
                    tags.push_back(size_value("node tag", 1, UINT64_MAX));
                for (std::uint64_t i = 0; i < in_block; ++i) {
                    Vec3 p;
                    p.x = real_value("x coordinate");
                    p.y = real_value("y coordinate");
                    p.z = real_value("z coordinate");
                    for (std::size_t k = 0; k < extra; ++k) real_value("parametric coordinate");
                    coordinates.push_back(p);
                }
            }
            if (tags.size() != total)
                fail(where() + "the $Nodes header announces " + std::to_string(total) + " nodes, its blocks hold " +
                     std::to_string(tags.size()));
        }
        if (binary_) scanner_.skip_space();
        expect_end("$EndNodes");

        std::vector<std::size_t> order = sorting_permutation(tags);
        if (!order.empty()) {
            std::vector<std::uint64_t> sorted_tags(tags.size());
            points_.resize(tags.size());
            for (std::size_t i = 0; i < order.size(); ++i) {
                sorted_tags[i] = tags[order[i]];
                points_[i] = coordinates[order[i]];
            }
            tags = std::move(sorted_tags);
        } else {
            points_ = std::move(coordinates);
        }
        if (std::uint64_t dup = first_duplicate(tags))
            fail("line " + std::to_string(nodes_line_) + ": $Nodes section has node tag " + std::to_string(dup) +
                 " twice");
        node_index_.assign(std::move(tags));
    }

    std::int32_t node_for(std::uint64_t tag, std::uint64_t element_tag, std::size_t pos) {
        std::int64_t index = node_index_.find(tag);
        if (index < 0) {
            std::string at = binary_ ? "byte " + std::to_string(pos) + ": " : scanner_.where();
            fail(at + "element " + std::to_string(element_tag) + " refers to node tag " + std::to_string(tag) +
                 ", which is not in $Nodes");
        }
        return static_cast<std::int32_t>(index);
    }

    void read_elements() {
        if (!nodes_read_) fail(where() + "$Elements before $Nodes");
        if (elements_read_) fail(where() + "second $Elements section");
        elements_read_ = true;
        begin_payload();
        if (version_ == 2) {
            read_elements_2();
        } else {
            std::uint64_t blocks = size_value("number of element blocks", 0, UINT64_MAX);
            std::uint64_t total = size_value("number of elements", 0, UINT64_MAX);
            size_value("minimum element tag", 0, UINT64_MAX);
            size_value("maximum element tag", 0, UINT64_MAX);
            check_count(total, 16, 2, "element");
            check_count(blocks, 20, 4, "element block");
            std::uint64_t seen = 0;
            for (std::uint64_t b = 0; b < blocks; ++b) {
                int_value("entity dimension", 0, 3);
                std::int64_t entity = int_value("entity tag");
                std::int64_t type = int_value("element type");
                std::uint64_t in_block = size_value("number of elements in block", 0, UINT64_MAX);
                if (in_block > total - seen)
                    fail(where() + "element blocks hold more elements than the " + std::to_string(total) +
                         " of the $Elements header");
                seen += in_block;
                int skipped_nodes = skipped_type_node_count(type);
                if (type == hex_type) {
                    check_count(in_block, 72, 9, "element");
                    hexes_.reserve(hexes_.size() + in_block);
                    for (std::uint64_t i = 0; i < in_block; ++i) {
                        HexRecord h;
                        h.tag = size_value("element tag", 1, UINT64_MAX);
                        h.entity = entity;
                        for (auto& n : h.nodes) {
                            std::size_t pos = scanner_.offset();
                            n = node_for(size_value("node tag", 1, UINT64_MAX), h.tag, pos);
                        }
                        hexes_.push_back(h);
                    }
                } else if (skipped_nodes > 0) {
                    check_count(in_block, 8 * (1 + static_cast<std::size_t>(skipped_nodes)),
                                1 + static_cast<std::size_t>(skipped_nodes), "element");
                    for (std::uint64_t i = 0; i < in_block; ++i) {
                        skipped_tags_.push_back(size_value("element tag", 1, UINT64_MAX));
                        for (int k = 0; k < skipped_nodes; ++k) size_value("node tag", 1, UINT64_MAX);
                    }
                } else {
                    std::string at = where();
                    std::string element = in_block > 0
                        ? "element " + std::to_string(size_value("element tag", 0, UINT64_MAX)) + " has "
                        : "an element block has ";
                    unsupported(at + element + type_description(type) +
                                "; only 8-node hexahedra (type 5) are read, and lower-dimensional elements skipped");
                }
            }
            if (seen != total)
                fail(where() + "the $Elements header announces " + std::to_string(total) +
                     " elements, its blocks hold " + std::to_string(seen));
            if (binary_) scanner_.skip_space();
        }
        expect_end("$EndElements");
        finish_elements();
    }

    void read_elements_2() {
        std::int64_t count = scanner_.integer_in("number of elements", 0, INT64_MAX);
        check_count(static_cast<std::uint64_t>(count), 0, 4, "element");
        for (std::int64_t i = 0; i < count; ++i) {
            std::uint64_t tag = static_cast<std::uint64_t>(scanner_.integer_in("element tag", 1, INT64_MAX));
            std::int64_t type = scanner_.integer_in("element type", INT32_MIN, INT32_MAX);
            std::int64_t tag_count = scanner_.integer_in("number of element tags", 0, INT32_MAX);
            check_count(static_cast<std::uint64_t>(tag_count), 0, 1, "element tag");
            std::int64_t physical = 0, elementary = 0;
            for (std::int64_t k = 0; k < tag_count; ++k) {
                std::int64_t v = scanner_.integer_in("element tag value", INT32_MIN, INT32_MAX);
                if (k == 0) physical = v;
                if (k == 1) elementary = v;
            }
            if (type == hex_type) {
                HexRecord h;
                h.tag = tag;
                h.physical = physical;
                h.entity = elementary;
                for (auto& n : h.nodes)
                    n = node_for(static_cast<std::uint64_t>(scanner_.integer_in("node tag", 1, INT64_MAX)), tag, 0);
                hexes_.push_back(h);
            } else if (int skipped_nodes = skipped_type_node_count(type); skipped_nodes > 0) {
                skipped_tags_.push_back(tag);
                for (int k = 0; k < skipped_nodes; ++k) scanner_.integer_in("node tag", 1, INT64_MAX);
            } else {
                unsupported(where() + "element " + std::to_string(tag) + " has " + type_description(type) +
                            "; only 8-node hexahedra (type 5) are read, and lower-dimensional elements skipped");
            }
        }
    }

    void finish_elements() {
        std::vector<std::uint64_t> tags(hexes_.size());
        for (std::size_t i = 0; i < hexes_.size(); ++i) tags[i] = hexes_[i].tag;
        std::vector<std::size_t> order = sorting_permutation(tags);
        if (!order.empty()) {
            std::vector<HexRecord> sorted(hexes_.size());
            for (std::size_t i = 0; i < order.size(); ++i) sorted[i] = hexes_[order[i]];
            hexes_ = std::move(sorted);
            for (std::size_t i = 0; i < hexes_.size(); ++i) tags[i] = hexes_[i].tag;
        }
        std::sort(skipped_tags_.begin(), skipped_tags_.end());
        std::uint64_t dup = first_duplicate(tags);
        if (dup == 0) {
            // A tag shared by a hex and a skipped element is a duplicate too.
            for (std::uint64_t t : tags)
                if (std::binary_search(skipped_tags_.begin(), skipped_tags_.end(), t)) { dup = t; break; }
        }
        if (dup == 0) dup = first_duplicate(skipped_tags_);
        if (dup != 0) fail(where() + "$Elements section has element tag " + std::to_string(dup) + " twice");
        hex_index_.assign(std::move(tags));
    }

    void read_data(bool element_data) {
        const char* section = element_data ? "$ElementData" : "$NodeData";
        if (element_data && !elements_read_) fail(where() + "$ElementData before $Elements");
        if (!element_data && !nodes_read_) fail(where() + "$NodeData before $Nodes");
        // The headers are ASCII in binary files too.
        bool was_binary = binary_;
        binary_ = false;
        std::int64_t string_count = scanner_.integer_in("number of string tags", 0, INT32_MAX);
        check_count(static_cast<std::uint64_t>(string_count), 0, 1, "string tag");
        std::string name;
        for (std::int64_t i = 0; i < string_count; ++i) {
            scanner_.skip_space();
            std::string_view line = scanner_.rest_of_line();
            while (!line.empty() && (line.back() == ' ' || line.back() == '\t')) line.remove_suffix(1);
            if (line.size() >= 2 && line.front() == '"' && line.back() == '"') line = line.substr(1, line.size() - 2);
            if (i == 0) name = std::string(line);
        }
        if (name.empty()) fail(where() + std::string(section) + " has no name (first string tag)");
        std::int64_t real_count = scanner_.integer_in("number of real tags", 0, INT32_MAX);
        check_count(static_cast<std::uint64_t>(real_count), 0, 1, "real tag");
        for (std::int64_t i = 0; i < real_count; ++i) scanner_.real("real tag");
        std::int64_t integer_count = scanner_.integer_in("number of integer tags", 0, INT32_MAX);
        if (integer_count < 3)
            fail(where() + std::string(section) + " '" + TextScanner::shorten(name) + "' has " +
                 std::to_string(integer_count) + " integer tags, expected at least 3 (time step, components, count)");
        check_count(static_cast<std::uint64_t>(integer_count), 0, 1, "integer tag");
        std::int64_t time_step = scanner_.integer_in("time step", INT32_MIN, INT32_MAX);
        std::int64_t components = scanner_.integer_in("number of components", 1, 1024);
        std::int64_t count = scanner_.integer_in("number of values", 0, INT64_MAX);
        for (std::int64_t i = 3; i < integer_count; ++i) scanner_.integer_in("integer tag", INT64_MIN, INT64_MAX);
        binary_ = was_binary;
        begin_payload();
        std::size_t comps = static_cast<std::size_t>(components);
        check_count(static_cast<std::uint64_t>(count), 4 + 8 * comps, 1 + comps, "value");

        std::size_t entities = element_data ? hex_index_.size() : node_index_.size();
        auto& sections = element_data ? cell_sections_ : point_sections_;
        auto it = sections.find(name);
        bool keep = true;
        if (it == sections.end()) {
            // Each named array is dense (one entry per node or hex) even when the section lists
            // a few entries, so many small sections could otherwise ask for far more memory than
            // the file holds: the arrays together may have as many values as the file has bytes,
            // plus 8 Mi.
            std::uint64_t needed = static_cast<std::uint64_t>(entities) * comps;
            if (needed > data_budget_)
                unsupported(where() + std::string(section) + " '" + TextScanner::shorten(name) +
                            "' would take the data arrays past " + std::to_string(text_.size() + data_allowance) +
                            " values, more than a file of this size justifies");
            data_budget_ -= needed;
            DataSection s;
            s.array.name = name;
            s.array.components = static_cast<int>(components);
            s.array.values.assign(entities * comps, 0.0);
            s.time_step = time_step;
            it = sections.emplace(name, std::move(s)).first;
            order_.push_back({element_data, name});
        } else if (it->second.time_step != time_step) {
            keep = false;  // a later time step: only the first one is kept
        } else if (it->second.array.components != components) {
            fail(where() + std::string(section) + " '" + TextScanner::shorten(name) + "' has " +
                 std::to_string(components) + " components here and " +
                 std::to_string(it->second.array.components) + " before");
        }
        std::vector<double>& values = it->second.array.values;
        for (std::int64_t i = 0; i < count; ++i) {
            std::size_t pos = scanner_.offset();
            std::string at = binary_ ? "byte " + std::to_string(pos) + ": " : std::string();
            std::int64_t tag = binary_ ? int_value("entity tag", 1, INT32_MAX) : scanner_.integer_in("entity tag", 1, INT64_MAX);
            if (!binary_) at = scanner_.where();
            std::int64_t index = element_data ? hex_index_.find(static_cast<std::uint64_t>(tag))
                                              : node_index_.find(static_cast<std::uint64_t>(tag));
            if (index < 0) {
                bool skipped = element_data &&
                               std::binary_search(skipped_tags_.begin(), skipped_tags_.end(), static_cast<std::uint64_t>(tag));
                if (!skipped)
                    fail(at + std::string(section) + " '" + TextScanner::shorten(name) + "' refers to " +
                         (element_data ? "element" : "node") + " tag " + std::to_string(tag) + ", which does not exist");
            }
            for (std::size_t c = 0; c < comps; ++c) {
                double v = real_value("data value");
                if (keep && index >= 0) values[static_cast<std::size_t>(index) * comps + c] = v;
            }
        }
        if (binary_) scanner_.skip_space();
        expect_end(element_data ? "$EndElementData" : "$EndNodeData");
    }

    void skip_section(const std::string& name) {
        std::size_t start_line = scanner_.line();
        std::size_t start = scanner_.offset();
        std::string end_marker = "$End" + name;
        scanner_.rest_of_line();
        while (scanner_.offset() < text_.size()) {
            std::string_view line = scanner_.rest_of_line();
            std::size_t b = line.find_first_not_of(" \t");
            if (b == std::string_view::npos) continue;
            line = line.substr(b);
            while (!line.empty() && (line.back() == ' ' || line.back() == '\t')) line.remove_suffix(1);
            if (line == end_marker) return;
        }
        fail((binary_ ? "byte " + std::to_string(start) : "line " + std::to_string(start_line)) + ": section $" +
             TextScanner::shorten(name) + " is not closed by " + TextScanner::shorten(end_marker));
    }

    VolumeData assemble() {
        VolumeData d;
        d.points = std::move(points_);
        d.hexes.reserve(hexes_.size());
        DataArray material{"material", 1, true, {}};
        material.values.reserve(hexes_.size());
        for (const HexRecord& h : hexes_) {
            d.hexes.push_back(h.nodes);
            std::int64_t m = h.entity;
            if (version_ == 2) {
                if (h.physical != 0) m = h.physical;
            } else if (auto it = volume_physical_.find(h.entity); it != volume_physical_.end()) {
                m = it->second;
            }
            material.values.push_back(static_cast<double>(m));
        }
        bool material_in_data = cell_sections_.count("material") > 0;
        if (!material_in_data) d.cell_data.push_back(std::move(material));
        for (const auto& [is_cell, name] : order_) {
            auto& sections = is_cell ? cell_sections_ : point_sections_;
            DataArray a = std::move(sections.at(name).array);
            if (is_cell && name == "material") a.integer = true;
            (is_cell ? d.cell_data : d.point_data).push_back(std::move(a));
        }
        return d;
    }

    static constexpr std::uint64_t data_allowance = std::uint64_t{1} << 23;

    std::string_view text_;
    TextScanner scanner_;
    std::uint64_t data_budget_;  ///< values the data arrays may still take
    int version_ = 4;
    bool binary_ = false;
    bool swap_ = false;
    bool nodes_read_ = false;
    bool elements_read_ = false;
    std::size_t nodes_line_ = 0;
    std::vector<Vec3> points_;
    TagIndex node_index_;
    std::vector<HexRecord> hexes_;
    TagIndex hex_index_;
    std::vector<std::uint64_t> skipped_tags_;
    std::unordered_map<std::int64_t, std::int64_t> volume_physical_;
    std::map<std::string, DataSection> cell_sections_;
    std::map<std::string, DataSection> point_sections_;
    std::vector<std::pair<bool, std::string>> order_;  ///< data sections in file order (is_cell, name)
};

// ---- writing ------------------------------------------------------------------------------------

class MshWriter {
public:
    MshWriter(std::string& out, bool binary) : out_(out), binary_(binary) {}

    void text(std::string_view s) { out_.append(s); }
    void space_or_newline(bool newline) {
        if (!binary_) out_.push_back(newline ? '\n' : ' ');
    }
    /// A size_t field: 8 bytes in binary files.
    void size(std::uint64_t v, bool newline = false) {
        if (binary_) append_raw(v);
        else { append_integer(static_cast<std::int64_t>(v)); space_or_newline(newline); }
    }
    /// An int field: 4 bytes in binary files.
    void integer(std::int64_t v, bool newline = false) {
        if (binary_) append_raw(static_cast<std::int32_t>(v));
        else { append_integer(v); space_or_newline(newline); }
    }
    void real(double v, bool newline = false) {
        if (binary_) append_raw(v);
        else { append_real(v); space_or_newline(newline); }
    }
    /// Ends a binary payload (Gmsh writes a newline before the $End line).
    void end_payload() {
        if (binary_) out_.push_back('\n');
    }
    void append_integer(std::int64_t v) {
        char buffer[24];
        auto r = std::to_chars(buffer, buffer + sizeof buffer, v);
        out_.append(buffer, r.ptr);
    }
    void append_real(double v) {
        char buffer[32];
        auto r = std::to_chars(buffer, buffer + sizeof buffer, v);
        out_.append(buffer, r.ptr);
    }
    template <typename T>
    void append_raw(T v) {
        char bytes[sizeof(T)];
        std::memcpy(bytes, &v, sizeof(T));
        out_.append(bytes, sizeof(T));
    }

private:
    std::string& out_;
    bool binary_;
};

std::string sanitized_name(const std::string& name) {
    std::string s = name.empty() ? std::string("data") : name;
    for (char& c : s)
        if (c == '"' || static_cast<unsigned char>(c) < 32) c = '_';
    return s;
}

void check_writable(const VolumeData& d) {
    if (d.points.size() > static_cast<std::size_t>(INT32_MAX))
        throw std::invalid_argument("format_msh: more than INT32_MAX points");
    for (const Vec3& p : d.points)
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
            throw std::invalid_argument("format_msh: a point coordinate is not finite");
    for (std::size_t i = 0; i < d.hexes.size(); ++i)
        for (std::int32_t v : d.hexes[i])
            if (v < 0 || static_cast<std::size_t>(v) >= d.points.size())
                throw std::invalid_argument("format_msh: hex " + std::to_string(i) + " has vertex index " +
                                            std::to_string(v) + " out of range");
    auto check = [](const DataArray& a, std::size_t n, const char* kind) {
        if (a.components < 1 || a.values.size() != n * static_cast<std::size_t>(a.components))
            throw std::invalid_argument(std::string("format_msh: ") + kind + " data '" + a.name +
                                        "' does not have one entry per " + (kind[0] == 'c' ? "hex" : "point"));
        for (double v : a.values)
            if (!std::isfinite(v))
                throw std::invalid_argument(std::string("format_msh: ") + kind + " data '" + a.name +
                                            "' has a value that is not finite");
    };
    for (const DataArray& a : d.cell_data) check(a, d.hexes.size(), "cell");
    for (const DataArray& a : d.point_data) check(a, d.points.size(), "point");
}

void write_data(std::string& out, bool binary, bool element_data, const DataArray& a) {
    std::size_t n = a.entity_count();
    if (n == 0) return;
    MshWriter w(out, binary);
    const char* section = element_data ? "ElementData" : "NodeData";
    w.text("$");
    w.text(section);
    w.text("\n1\n\"");
    w.text(sanitized_name(a.name));
    w.text("\"\n1\n0\n3\n0\n");
    w.append_integer(a.components);
    w.text("\n");
    w.append_integer(static_cast<std::int64_t>(n));
    w.text("\n");
    std::size_t comps = static_cast<std::size_t>(a.components);
    for (std::size_t i = 0; i < n; ++i) {
        // Tags in data sections are ints (4 bytes) in binary files.
        w.integer(static_cast<std::int64_t>(i + 1));
        for (std::size_t c = 0; c < comps; ++c) w.real(a.values[i * comps + c], c + 1 == comps);
    }
    w.end_payload();
    w.text("$End");
    w.text(section);
    w.text("\n");
}

}  // namespace

Result<VolumeData> parse_msh(std::string_view content, const std::string& source_name) {
    try {
        return MshReader(content).read();
    } catch (const ParseFailure& failure) {
        return io_detail::parse_error(source_name, failure.message);
    } catch (const Unsupported& failure) {
        return make_error(ErrorCode::unsupported, source_name + ": " + failure.message);
    } catch (const std::bad_alloc&) {
        return make_error(ErrorCode::io, source_name + ": out of memory");
    }
}

std::string format_msh(const VolumeData& d, const WriteOptions& options) {
    check_writable(d);
    const bool binary = options.binary;
    const DataArray* material = d.find_cell_data("material");
    bool material_as_entities = material != nullptr && material->components == 1 && !d.hexes.empty();
    if (material_as_entities)
        for (double m : material->values)
            if (!(m >= 1.0 && m <= static_cast<double>(INT32_MAX) && m == std::floor(m))) {
                material_as_entities = false;
                break;
            }
    std::vector<std::int32_t> hex_entity(d.hexes.size(), 1);
    if (material_as_entities)
        for (std::size_t i = 0; i < d.hexes.size(); ++i) hex_entity[i] = static_cast<std::int32_t>(material->values[i]);

    // Distinct entities, with bounding boxes.
    struct Box {
        Vec3 lo{std::numeric_limits<double>::max(), std::numeric_limits<double>::max(), std::numeric_limits<double>::max()};
        Vec3 hi{-std::numeric_limits<double>::max(), -std::numeric_limits<double>::max(), -std::numeric_limits<double>::max()};
        void add(const Vec3& p) {
            for (int c = 0; c < 3; ++c) {
                lo[c] = std::min(lo[c], p[c]);
                hi[c] = std::max(hi[c], p[c]);
            }
        }
    };
    std::map<std::int32_t, Box> entities;
    for (std::size_t i = 0; i < d.hexes.size(); ++i) {
        Box& box = entities[hex_entity[i]];
        for (std::int32_t v : d.hexes[i]) box.add(d.points[static_cast<std::size_t>(v)]);
    }
    if (entities.empty()) {
        Box& box = entities[1];
        for (const Vec3& p : d.points) box.add(p);
        if (d.points.empty()) box = Box{{0, 0, 0}, {0, 0, 0}};
    }

    std::string out;
    out.reserve(256 + d.points.size() * (binary ? 32 : 64) + d.hexes.size() * (binary ? 80 : 72));
    MshWriter w(out, binary);
    w.text(binary ? "$MeshFormat\n4.1 1 8\n" : "$MeshFormat\n4.1 0 8\n");
    if (binary) {
        w.append_raw(std::int32_t{1});
        w.text("\n");
    }
    w.text("$EndMeshFormat\n");

    if (material_as_entities) {
        w.text("$PhysicalNames\n");
        w.append_integer(static_cast<std::int64_t>(entities.size()));
        w.text("\n");
        for (const auto& entry : entities) {
            w.text("3 ");
            w.append_integer(entry.first);
            w.text(" \"material_");
            w.append_integer(entry.first);
            w.text("\"\n");
        }
        w.text("$EndPhysicalNames\n");
    }

    w.text("$Entities\n");
    w.size(0);
    w.size(0);
    w.size(0);
    w.size(entities.size(), true);
    for (const auto& [tag, box] : entities) {
        w.integer(tag);
        for (int c = 0; c < 3; ++c) w.real(box.lo[c]);
        for (int c = 0; c < 3; ++c) w.real(box.hi[c]);
        if (material_as_entities) {
            w.size(1);
            w.integer(tag);
        } else {
            w.size(0);
        }
        w.size(0, true);
    }
    w.end_payload();
    w.text("$EndEntities\n");

    const std::uint64_t n = d.points.size();
    const std::int32_t node_entity = entities.begin()->first;
    w.text("$Nodes\n");
    w.size(n == 0 ? 0 : 1);
    w.size(n);
    w.size(n == 0 ? 0 : 1);
    w.size(n, true);
    if (n > 0) {
        w.integer(3);
        w.integer(node_entity);
        w.integer(0);
        w.size(n, true);
        for (std::uint64_t i = 1; i <= n; ++i) w.size(i, true);
        for (const Vec3& p : d.points) {
            w.real(p.x);
            w.real(p.y);
            w.real(p.z, true);
        }
    }
    w.end_payload();
    w.text("$EndNodes\n");

    // One block per run of hexes with the same entity, so the hex order is kept.
    std::vector<std::pair<std::size_t, std::size_t>> runs;  // [begin, end)
    for (std::size_t i = 0; i < d.hexes.size(); ++i) {
        if (runs.empty() || hex_entity[i] != hex_entity[runs.back().first]) runs.push_back({i, i + 1});
        else runs.back().second = i + 1;
    }
    const std::uint64_t m = d.hexes.size();
    w.text("$Elements\n");
    w.size(runs.size());
    w.size(m);
    w.size(m == 0 ? 0 : 1);
    w.size(m, true);
    for (const auto& [begin, end] : runs) {
        w.integer(3);
        w.integer(hex_entity[begin]);
        w.integer(hex_type);
        w.size(end - begin, true);
        for (std::size_t i = begin; i < end; ++i) {
            w.size(i + 1);
            for (int k = 0; k < 8; ++k) w.size(static_cast<std::uint64_t>(d.hexes[i][k]) + 1, k == 7);
        }
    }
    w.end_payload();
    w.text("$EndElements\n");

    for (const DataArray& a : d.cell_data)
        if (!(material_as_entities && &a == material)) write_data(out, binary, true, a);
    for (const DataArray& a : d.point_data) write_data(out, binary, false, a);
    return out;
}

}  // namespace hexsheet
