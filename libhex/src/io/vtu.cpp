#include "hexsheet/hex/io/vtu.h"

#include <zlib.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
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

// --- a minimal XML reader ------------------------------------------------------------------
// VTK files use a small part of XML: elements, attributes, character data, comments and a
// prolog. The one irregular part is raw AppendedData, arbitrary bytes between "_" and
// </AppendedData>; it is located from the end of the file and never scanned as XML.

struct Element {
    std::string_view name;
    std::vector<std::pair<std::string_view, std::string>> attributes;
    std::vector<Element> children;
    std::size_t offset = 0;      ///< of '<'
    std::size_t text_begin = 0;  ///< character data (meaningful for elements without children)
    std::size_t text_end = 0;

    const std::string* attribute(std::string_view key) const {
        for (const auto& a : attributes)
            if (a.first == key) return &a.second;
        return nullptr;
    }
    const Element* child(std::string_view child_name) const {
        for (const auto& c : children)
            if (c.name == child_name) return &c;
        return nullptr;
    }
};

bool is_xml_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; }
bool is_name_char(char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == ':' || c == '-' ||
           c == '.' || static_cast<unsigned char>(c) >= 0x80;
}

class XmlReader {
public:
    explicit XmlReader(std::string_view text) : text_(text) {}

    /// "line N: " for a file offset.
    std::string line_at(std::size_t offset) const {
        offset = std::min(offset, text_.size());
        return "line " + std::to_string(1 + std::count(text_.begin(), text_.begin() + static_cast<std::ptrdiff_t>(offset), '\n')) + ": ";
    }

    Element parse_document() {
        if (text_.substr(0, 3) == "\xEF\xBB\xBF") pos_ = 3;
        skip_misc();
        if (pos_ >= text_.size()) fail(line_at(pos_) + (text_.find_first_not_of(" \t\r\n") == std::string_view::npos ? "empty file" : "no root element"));
        if (text_[pos_] != '<') fail(line_at(pos_) + "expected an XML element, found '" + TextScanner::shorten(text_.substr(pos_, 20)) + "'");
        return parse_element(0);
    }

    bool has_appended = false;
    std::size_t appended_begin = 0, appended_end = 0;  ///< content of <AppendedData>
    std::size_t appended_offset = 0;                   ///< of the <AppendedData> tag

private:
    void skip_space() { while (pos_ < text_.size() && is_xml_space(text_[pos_])) ++pos_; }
    void skip_past(std::string_view terminator, const char* what) {
        std::size_t start = pos_;
        std::size_t end = text_.find(terminator, pos_);
        if (end == std::string_view::npos) fail(line_at(start) + what + " is not closed");
        pos_ = end + terminator.size();
    }
    void skip_misc() {
        for (;;) {
            skip_space();
            std::string_view rest = text_.substr(pos_);
            if (rest.substr(0, 4) == "<!--") skip_past("-->", "comment");
            else if (rest.substr(0, 2) == "<?") skip_past("?>", "processing instruction");
            else if (rest.substr(0, 2) == "<!") skip_past(">", "declaration");
            else return;
        }
    }

    std::string_view name() {
        std::size_t start = pos_;
        while (pos_ < text_.size() && is_name_char(text_[pos_])) ++pos_;
        if (pos_ == start)
            fail(line_at(start) + "expected an XML name, found '" + TextScanner::shorten(text_.substr(start, 20)) + "'");
        return text_.substr(start, pos_ - start);
    }

    std::string decode_entities(std::string_view raw, std::size_t offset) const {
        std::string out;
        out.reserve(raw.size());
        for (std::size_t i = 0; i < raw.size(); ++i) {
            if (raw[i] != '&') { out.push_back(raw[i]); continue; }
            std::size_t semicolon = raw.find(';', i);
            if (semicolon == std::string_view::npos || semicolon - i > 12) fail(line_at(offset + i) + "unterminated XML entity");
            std::string_view entity = raw.substr(i + 1, semicolon - i - 1);
            if (entity == "lt") out.push_back('<');
            else if (entity == "gt") out.push_back('>');
            else if (entity == "amp") out.push_back('&');
            else if (entity == "quot") out.push_back('"');
            else if (entity == "apos") out.push_back('\'');
            else if (entity.size() > 1 && entity[0] == '#') {
                bool hex = entity[1] == 'x' || entity[1] == 'X';
                std::string_view digits = entity.substr(hex ? 2 : 1);
                std::uint32_t code = 0;
                auto [ptr, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), code, hex ? 16 : 10);
                if (ec != std::errc() || ptr != digits.data() + digits.size() || code == 0 || code > 0x10FFFF)
                    fail(line_at(offset + i) + "bad character reference '&" + TextScanner::shorten(entity) + ";'");
                // UTF-8
                if (code < 0x80) out.push_back(static_cast<char>(code));
                else if (code < 0x800) {
                    out.push_back(static_cast<char>(0xC0 | (code >> 6)));
                    out.push_back(static_cast<char>(0x80 | (code & 0x3F)));
                } else if (code < 0x10000) {
                    out.push_back(static_cast<char>(0xE0 | (code >> 12)));
                    out.push_back(static_cast<char>(0x80 | ((code >> 6) & 0x3F)));
                    out.push_back(static_cast<char>(0x80 | (code & 0x3F)));
                } else {
                    out.push_back(static_cast<char>(0xF0 | (code >> 18)));
                    out.push_back(static_cast<char>(0x80 | ((code >> 12) & 0x3F)));
                    out.push_back(static_cast<char>(0x80 | ((code >> 6) & 0x3F)));
                    out.push_back(static_cast<char>(0x80 | (code & 0x3F)));
                }
            } else {
                fail(line_at(offset + i) + "unknown XML entity '&" + TextScanner::shorten(entity) + ";'");
            }
            i = semicolon;
        }
        return out;
    }

    Element parse_element(int depth) {
        if (depth > 64) fail(line_at(pos_) + "XML elements nested more than 64 deep");
        Element e;
        e.offset = pos_;
        ++pos_;  // '<'
        e.name = name();
        for (;;) {
            skip_space();
            if (pos_ >= text_.size()) fail(line_at(e.offset) + "the tag <" + std::string(e.name) + "> is not closed");
            if (text_.substr(pos_, 2) == "/>") { pos_ += 2; return e; }
            if (text_[pos_] == '>') { ++pos_; break; }
            std::string_view key = name();
            skip_space();
            if (pos_ >= text_.size() || text_[pos_] != '=')
                fail(line_at(pos_) + "expected '=' after the attribute " + TextScanner::shorten(key));
            ++pos_;
            skip_space();
            if (pos_ >= text_.size() || (text_[pos_] != '"' && text_[pos_] != '\''))
                fail(line_at(pos_) + "expected a quoted value for the attribute " + TextScanner::shorten(key));
            char quote = text_[pos_++];
            std::size_t end = text_.find(quote, pos_);
            if (end == std::string_view::npos) fail(line_at(pos_) + "the value of the attribute " + TextScanner::shorten(key) + " is not closed");
            e.attributes.emplace_back(key, decode_entities(text_.substr(pos_, end - pos_), pos_));
            pos_ = end + 1;
        }
        if (e.name == "AppendedData") {
            if (has_appended) fail(line_at(e.offset) + "a second AppendedData element");
            std::size_t close = text_.rfind("</AppendedData>");
            if (close == std::string_view::npos || close < pos_) fail(line_at(e.offset) + "<AppendedData> is not closed");
            has_appended = true;
            appended_offset = e.offset;
            appended_begin = pos_;
            appended_end = close;
            e.text_begin = pos_;
            e.text_end = close;
            pos_ = close + 15;
            return e;
        }
        e.text_begin = pos_;
        for (;;) {
            std::size_t lt = text_.find('<', pos_);
            if (lt == std::string_view::npos) fail(line_at(e.offset) + "the element <" + std::string(e.name) + "> is not closed");
            pos_ = lt;
            std::string_view rest = text_.substr(pos_);
            if (rest.substr(0, 4) == "<!--") { skip_past("-->", "comment"); continue; }
            if (rest.substr(0, 2) == "<?") { skip_past("?>", "processing instruction"); continue; }
            if (rest.substr(0, 2) == "</") {
                e.text_end = pos_;
                pos_ += 2;
                std::size_t name_at = pos_;
                std::string_view closing = name();
                if (closing != e.name)
                    fail(line_at(name_at) + "</" + TextScanner::shorten(closing) + "> closes <" + std::string(e.name) + ">");
                skip_space();
                if (pos_ >= text_.size() || text_[pos_] != '>') fail(line_at(pos_) + "expected '>' to end </" + std::string(e.name) + ">");
                ++pos_;
                return e;
            }
            e.children.push_back(parse_element(depth + 1));
        }
    }

    std::string_view text_;
    std::size_t pos_ = 0;
};

// --- binary payloads -----------------------------------------------------------------------

/// Bytes of a binary DataArray, read in order: raw bytes of the file, or base64 text decoded on
/// the fly. VTK encodes a compressed array's header and its data as separate base64 runs, each
/// with its own padding, so padding may appear in the middle and decoding just carries on.
class ByteSource {
public:
    ByteSource(std::string_view text, std::size_t begin, std::size_t end, bool base64)
        : text_(text), pos_(begin), end_(end), base64_(base64) {}

    /// File offset of the next unread byte (of the next base64 character).
    std::size_t position() const { return pos_; }
    /// An upper bound on the bytes left.
    std::size_t remaining_bound() const {
        std::size_t left = end_ - pos_;
        return base64_ ? left / 4 * 3 + 3 + (pending_count_ - pending_next_) : left;
    }

    /// Reads `n` bytes (the caller has checked `n` against remaining_bound()).
    void read(std::size_t n, std::string& out, const char* what) {
        if (!base64_) {
            if (n > end_ - pos_)
                fail("byte " + std::to_string(pos_) + ": " + what + " needs " + std::to_string(n) + " bytes, but only " +
                     std::to_string(end_ - pos_) + " remain");
            out.append(text_.data() + pos_, n);
            pos_ += n;
            return;
        }
        out.reserve(out.size() + n);
        while (n > 0) {
            if (pending_next_ == pending_count_) decode_group(what);
            out.push_back(static_cast<char>(pending_[pending_next_++]));
            --n;
        }
    }
    std::uint64_t read_uint(std::size_t size, bool big_endian, const char* what) {
        std::string b;
        read(size, b, what);
        return static_cast<std::uint64_t>(vtk::load_index(reinterpret_cast<const unsigned char*>(b.data()),
                                                          size == 4 ? ScalarType::uint32 : ScalarType::uint64, big_endian));
    }

private:
    static int value_of(char c) {
        if (c >= 'A' && c <= 'Z') return c - 'A';
        if (c >= 'a' && c <= 'z') return c - 'a' + 26;
        if (c >= '0' && c <= '9') return c - '0' + 52;
        if (c == '+') return 62;
        if (c == '/') return 63;
        return -1;
    }
    void decode_group(const char* what) {
        int values[4];
        int count = 0, padding = 0;
        std::size_t group_start = pos_;
        while (count < 4) {
            if (pos_ >= end_) {
                if (count == 0) fail("byte " + std::to_string(pos_) + ": base64 data ends early in " + what);
                break;
            }
            char c = text_[pos_];
            if (is_xml_space(c)) { ++pos_; continue; }
            if (count == 0 && padding == 0) group_start = pos_;
            if (c == '=') {
                if (count < 2) fail("byte " + std::to_string(pos_) + ": misplaced base64 padding in " + what);
                ++padding;
                values[count++] = 0;
                ++pos_;
                continue;
            }
            int v = value_of(c);
            if (v < 0 || padding > 0)
                fail("byte " + std::to_string(pos_) + ": invalid base64 character '" + TextScanner::shorten(std::string_view(&c, 1)) +
                     "' in " + what);
            values[count++] = v;
            ++pos_;
        }
        if (count == 1) fail("byte " + std::to_string(group_start) + ": truncated base64 group in " + what);
        int bytes = (count == 4 ? 3 : count - 1) - padding;
        std::uint32_t bits = 0;
        for (int i = 0; i < 4; ++i) bits = (bits << 6) | static_cast<std::uint32_t>(i < count ? values[i] : 0);
        pending_[0] = static_cast<unsigned char>(bits >> 16);
        pending_[1] = static_cast<unsigned char>(bits >> 8);
        pending_[2] = static_cast<unsigned char>(bits);
        pending_count_ = static_cast<std::size_t>(bytes);
        pending_next_ = 0;
        if (bytes == 0) decode_group(what);
    }

    std::string_view text_;
    std::size_t pos_, end_;
    bool base64_;
    unsigned char pending_[3] = {0, 0, 0};
    std::size_t pending_count_ = 0, pending_next_ = 0;
};

std::optional<ScalarType> xml_type(std::string_view name) {
    if (name == "Int8") return ScalarType::int8;
    if (name == "UInt8") return ScalarType::uint8;
    if (name == "Int16") return ScalarType::int16;
    if (name == "UInt16") return ScalarType::uint16;
    if (name == "Int32") return ScalarType::int32;
    if (name == "UInt32") return ScalarType::uint32;
    if (name == "Int64") return ScalarType::int64;
    if (name == "UInt64") return ScalarType::uint64;
    if (name == "Float32") return ScalarType::float32;
    if (name == "Float64") return ScalarType::float64;
    return std::nullopt;
}

// --- the .vtu reader -----------------------------------------------------------------------

class VtuReader {
public:
    explicit VtuReader(std::string_view content) : text_(content), xml_(content) {}

    VolumeData read() {
        Element root = xml_.parse_document();
        if (root.name != "VTKFile")
            fail(xml_.line_at(root.offset) + "expected <VTKFile>, found <" + TextScanner::shorten(root.name) + ">");
        const std::string* type = root.attribute("type");
        if (!type) fail(xml_.line_at(root.offset) + "<VTKFile> without a type");
        if (*type != "UnstructuredGrid")
            vtk::fail_unsupported(xml_.line_at(root.offset) + "VTKFile type '" + TextScanner::shorten(*type) +
                                  "' is not supported; hexsheet reads UnstructuredGrid");
        if (const std::string* order = root.attribute("byte_order")) {
            if (*order == "BigEndian") big_endian_ = true;
            else if (*order != "LittleEndian") fail(xml_.line_at(root.offset) + "unknown byte_order '" + TextScanner::shorten(*order) + "'");
        }
        if (const std::string* header = root.attribute("header_type")) {
            if (*header == "UInt64") header_size_ = 8;
            else if (*header != "UInt32") fail(xml_.line_at(root.offset) + "unknown header_type '" + TextScanner::shorten(*header) + "'");
        }
        if (const std::string* compressor = root.attribute("compressor"); compressor && !compressor->empty()) {
            if (*compressor != "vtkZLibDataCompressor")
                vtk::fail_unsupported(xml_.line_at(root.offset) + "compressor '" + TextScanner::shorten(*compressor) +
                                      "' is not supported; hexsheet reads vtkZLibDataCompressor");
            compressed_ = true;
        }
        if (xml_.has_appended) locate_appended(root);

        const Element* grid = root.child("UnstructuredGrid");
        if (!grid) fail(xml_.line_at(root.offset) + "<VTKFile> without <UnstructuredGrid>");
        std::size_t piece_index = 0;
        for (const Element& piece : grid->children)
            if (piece.name == "Piece") read_piece(piece, piece_index++);
        auto check_complete = [&](const std::vector<DataArray>& arrays, std::size_t entities, const char* kind) {
            for (const auto& a : arrays)
                if (a.entity_count() != entities || a.values.size() % static_cast<std::size_t>(a.components) != 0)
                    fail(xml_.line_at(grid->offset) + std::string(kind) + " '" + a.name + "' is missing from some pieces");
        };
        check_complete(out_.cell_data, out_.hexes.size(), "cell data");
        check_complete(out_.point_data, out_.points.size(), "point data");
        return std::move(out_);
    }

private:
    void locate_appended(const Element& root) {
        const Element* appended = root.child("AppendedData");
        std::size_t tag = xml_.appended_offset;
        if (!appended) fail(xml_.line_at(tag) + "<AppendedData> must be a child of <VTKFile>");
        const std::string* encoding = appended->attribute("encoding");
        if (!encoding || (*encoding != "raw" && *encoding != "base64"))
            fail(xml_.line_at(tag) + "AppendedData encoding must be raw or base64");
        appended_base64_ = *encoding == "base64";
        std::size_t p = xml_.appended_begin;
        while (p < xml_.appended_end && is_xml_space(text_[p])) ++p;
        if (p >= xml_.appended_end || text_[p] != '_') fail(xml_.line_at(p) + "AppendedData must start with '_'");
        appended_data_ = p + 1;
    }

    std::size_t parse_count(const Element& e, std::string_view key, bool required) const {
        const std::string* v = e.attribute(key);
        if (!v) {
            if (required) fail(xml_.line_at(e.offset) + "<" + std::string(e.name) + "> without " + std::string(key));
            return 0;
        }
        std::int64_t n = 0;
        auto [ptr, ec] = std::from_chars(v->data(), v->data() + v->size(), n);
        if (ec != std::errc() || ptr != v->data() + v->size() || n < 0 || n > 2147483647)
            fail(xml_.line_at(e.offset) + std::string(key) + " '" + TextScanner::shorten(*v) + "' is not a count in [0, 2147483647]");
        return static_cast<std::size_t>(n);
    }

    static std::string array_name(const Element& e) {
        const std::string* n = e.attribute("Name");
        return n ? *n : std::string();
    }
    std::string describe(const Element& e) const { return "DataArray '" + TextScanner::shorten(array_name(e)) + "'"; }

    ScalarType array_type(const Element& e) const {
        const std::string* t = e.attribute("type");
        if (!t) fail(xml_.line_at(e.offset) + describe(e) + " without a type");
        auto type = xml_type(*t);
        if (!type) fail(xml_.line_at(e.offset) + describe(e) + " has unknown type '" + TextScanner::shorten(*t) + "'");
        return *type;
    }

    /// The binary bytes of `e`, exactly `count` values of `type`; fails on any size disagreement.
    std::string binary_bytes(const Element& e, const std::string& format, ScalarType type, std::size_t count) {
        const std::string what = describe(e);
        std::size_t begin, end;
        bool base64 = true;
        if (format == "binary") {
            begin = e.text_begin;
            end = e.text_end;
        } else {
            if (!xml_.has_appended) fail(xml_.line_at(e.offset) + what + " is appended, but the file has no AppendedData");
            std::size_t offset = parse_count(e, "offset", true);
            if (offset > xml_.appended_end - appended_data_)
                fail(xml_.line_at(e.offset) + what + " offset " + std::to_string(offset) + " is beyond the end of AppendedData");
            begin = appended_data_ + offset;
            end = xml_.appended_end;
            base64 = appended_base64_;
        }
        ByteSource source(text_, begin, end, base64);
        const std::size_t size = vtk::scalar_size(type);
        const std::size_t expected = count * size;  // count <= 2^31 * 9: no overflow
        std::string bytes;
        const char* c_what = what.c_str();
        if (!compressed_) {
            std::size_t at = source.position();
            std::uint64_t n = source.read_uint(header_size_, big_endian_, c_what);
            if (n != expected)
                fail("byte " + std::to_string(at) + ": " + what + " header says " + std::to_string(n) + " bytes, expected " +
                     std::to_string(expected) + " (" + std::to_string(count) + " values of " + std::to_string(size) + " bytes)");
            if (n > source.remaining_bound())
                fail("byte " + std::to_string(source.position()) + ": " + what + " needs " + std::to_string(n) + " bytes, but only " +
                     std::to_string(source.remaining_bound()) + " remain");
            source.read(static_cast<std::size_t>(n), bytes, c_what);
            return bytes;
        }
        std::size_t at = source.position();
        std::uint64_t blocks = source.read_uint(header_size_, big_endian_, c_what);
        std::uint64_t block_size = source.read_uint(header_size_, big_endian_, c_what);
        std::uint64_t last_size = source.read_uint(header_size_, big_endian_, c_what);
        if (blocks > source.remaining_bound() / header_size_)
            fail("byte " + std::to_string(at) + ": " + what + " header announces " + std::to_string(blocks) + " compressed blocks, more than the file holds");
        std::vector<std::uint64_t> compressed_sizes(static_cast<std::size_t>(blocks));
        std::uint64_t compressed_total = 0;
        for (auto& s : compressed_sizes) {
            s = source.read_uint(header_size_, big_endian_, c_what);
            if (s > source.remaining_bound() || compressed_total + s > source.remaining_bound())
                fail("byte " + std::to_string(at) + ": " + what + " compressed blocks are larger than the rest of the file");
            compressed_total += s;
        }
        if (last_size > block_size) fail("byte " + std::to_string(at) + ": " + what + " last block is larger than the block size");
        std::uint64_t total = 0;
        if (blocks > 0) {
            std::uint64_t full = 0;
            if (__builtin_mul_overflow(blocks - 1, block_size, &full) ||
                __builtin_add_overflow(full, last_size == 0 ? block_size : last_size, &total))
                fail("byte " + std::to_string(at) + ": " + what + " block sizes overflow");
        }
        if (total != expected)
            fail("byte " + std::to_string(at) + ": " + what + " header says " + std::to_string(total) + " uncompressed bytes, expected " +
                 std::to_string(expected) + " (" + std::to_string(count) + " values of " + std::to_string(size) + " bytes)");
        // zlib cannot expand more than about 1032:1; a larger claim is a corrupt header.
        if (total > compressed_total * 1032 + 64 * blocks)
            fail("byte " + std::to_string(at) + ": " + what + " header claims " + std::to_string(total) + " bytes from " +
                 std::to_string(compressed_total) + " compressed bytes");
        bytes.resize(static_cast<std::size_t>(total));
        std::size_t written = 0;
        std::string block;
        for (std::size_t b = 0; b < compressed_sizes.size(); ++b) {
            std::size_t block_at = source.position();
            block.clear();
            source.read(static_cast<std::size_t>(compressed_sizes[b]), block, c_what);
            std::uint64_t want = (b + 1 == compressed_sizes.size() && last_size != 0) ? last_size : block_size;
            uLongf produced = static_cast<uLongf>(want);
            int rc = uncompress(reinterpret_cast<Bytef*>(bytes.data() + written), &produced,
                                reinterpret_cast<const Bytef*>(block.data()), static_cast<uLong>(block.size()));
            if (rc != Z_OK || produced != want)
                fail("byte " + std::to_string(block_at) + ": " + what + " block " + std::to_string(b) + " does not decompress to " +
                     std::to_string(want) + " bytes (zlib: " + (rc == Z_OK ? "short output" : zError(rc)) + ")");
            written += static_cast<std::size_t>(want);
        }
        return bytes;
    }

    /// Calls sink(i, value, where) for the `count` values of `e` (value as double, or as an exact
    /// int64 when `indices`). `where` is computed only on demand (for messages).
    template <typename Sink>
    void for_each_value(const Element& e, std::size_t count, bool indices, Sink&& sink) {
        ScalarType type = array_type(e);
        const std::string* format_attr = e.attribute("format");
        std::string format = format_attr ? *format_attr : "ascii";
        if (format == "ascii") {
            std::string_view body = text_.substr(e.text_begin, e.text_end - e.text_begin);
            if (count > body.size() / 2 + 1)
                fail(xml_.line_at(e.text_begin) + describe(e) + " should hold " + std::to_string(count) + " values, but its text has only " +
                     std::to_string(body.size()) + " characters");
            std::size_t p = 0;
            for (std::size_t i = 0; i < count; ++i) {
                while (p < body.size() && is_xml_space(body[p])) ++p;
                if (p >= body.size())
                    fail(xml_.line_at(e.text_end) + describe(e) + " has " + std::to_string(i) + " values, expected " + std::to_string(count));
                std::size_t start = p;
                while (p < body.size() && !is_xml_space(body[p])) ++p;
                std::string_view token = body.substr(start, p - start);
                std::string_view digits = token.size() > 1 && token[0] == '+' ? token.substr(1) : token;
                std::size_t at = e.text_begin + start;
                auto where = [&] { return xml_.line_at(at); };
                if (indices && vtk::scalar_is_integer(type)) {
                    std::int64_t v = 0;
                    auto [ptr, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), v);
                    if (ec != std::errc() || ptr != digits.data() + digits.size())
                        fail(where() + describe(e) + ": expected an integer, found '" + TextScanner::shorten(token) + "'");
                    sink(i, static_cast<double>(v), v, where);
                } else {
                    double v = 0;
                    auto [ptr, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), v);
                    if (ec == std::errc::result_out_of_range)
                        fail(where() + describe(e) + ": value '" + TextScanner::shorten(token) + "' overflows");
                    if (ec != std::errc() || ptr != digits.data() + digits.size())
                        fail(where() + describe(e) + ": expected a number, found '" + TextScanner::shorten(token) + "'");
                    std::int64_t as_index = (v >= -9.0e18 && v <= 9.0e18 && v == std::floor(v)) ? static_cast<std::int64_t>(v) : -1;
                    sink(i, v, as_index, where);
                }
            }
            while (p < body.size() && is_xml_space(body[p])) ++p;
            if (p < body.size())
                fail(xml_.line_at(e.text_begin + p) + describe(e) + " has more than the expected " + std::to_string(count) + " values");
            return;
        }
        if (format != "binary" && format != "appended")
            fail(xml_.line_at(e.offset) + describe(e) + " has unknown format '" + TextScanner::shorten(format) + "'");
        std::size_t data_at = format == "binary" ? e.text_begin : appended_data_ + parse_count(e, "offset", true);
        std::string bytes = binary_bytes(e, format, type, count);
        const auto* p = reinterpret_cast<const unsigned char*>(bytes.data());
        const std::size_t size = vtk::scalar_size(type);
        auto where = [&] { return "byte " + std::to_string(data_at) + ": " + describe(e) + ": "; };
        for (std::size_t i = 0; i < count; ++i) {
            double v = indices ? 0.0 : vtk::load_scalar(p + i * size, type, big_endian_);
            std::int64_t index = indices ? vtk::load_index(p + i * size, type, big_endian_) : 0;
            sink(i, v, index, [&] { return where(); });
        }
    }

    const Element* find_array(const Element* parent, std::string_view name) const {
        if (!parent) return nullptr;
        for (const auto& c : parent->children)
            if (c.name == "DataArray" && array_name(c) == name) return &c;
        return nullptr;
    }

    int components_of(const Element& e) const {
        const std::string* c = e.attribute("NumberOfComponents");
        if (!c || c->empty()) return 1;
        std::int64_t n = 0;
        auto [ptr, ec] = std::from_chars(c->data(), c->data() + c->size(), n);
        if (ec != std::errc() || ptr != c->data() + c->size() || n < 1 || n > 1024)
            fail(xml_.line_at(e.offset) + describe(e) + " NumberOfComponents '" + TextScanner::shorten(*c) + "' is not in [1, 1024]");
        return static_cast<int>(n);
    }

    std::vector<std::int64_t> read_indices(const Element& e, std::size_t count) {
        std::vector<std::int64_t> v;
        v.reserve(std::min(count, text_.size()));
        for_each_value(e, count, true, [&](std::size_t, double, std::int64_t index, auto&&) { v.push_back(index); });
        return v;
    }

    void read_piece(const Element& piece, std::size_t piece_index) {
        const std::size_t n_points = parse_count(piece, "NumberOfPoints", true);
        const std::size_t n_cells = parse_count(piece, "NumberOfCells", true);
        const std::size_t first_point = out_.points.size();
        const std::size_t first_cell = out_.hexes.size();
        if (first_point + n_points > 2147483647) fail(xml_.line_at(piece.offset) + "more than 2^31-1 points in all pieces");

        const Element* points = piece.child("Points");
        const Element* points_array = nullptr;
        if (points)
            for (const auto& c : points->children)
                if (c.name == "DataArray") { points_array = &c; break; }
        if (!points_array && n_points > 0) fail(xml_.line_at(piece.offset) + "<Piece> with points but without <Points><DataArray>");
        if (points_array) {
            if (components_of(*points_array) != 3) fail(xml_.line_at(points_array->offset) + "Points must have NumberOfComponents=\"3\"");
            // Collected first: NumberOfPoints is only a claim until the values are there.
            std::vector<double> xyz;
            xyz.reserve(std::min(3 * n_points, text_.size()));
            for_each_value(*points_array, 3 * n_points, false, [&](std::size_t i, double v, std::int64_t, auto&& where) {
                if (!std::isfinite(v)) fail(where() + "point " + std::to_string(i / 3) + " has a non-finite coordinate");
                xyz.push_back(v);
            });
            out_.points.reserve(first_point + n_points);
            for (std::size_t i = 0; i < n_points; ++i) out_.points.push_back({xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]});
        }

        const Element* cells = piece.child("Cells");
        if (n_cells > 0) {
            if (!cells) fail(xml_.line_at(piece.offset) + "<Piece> with cells but without <Cells>");
            const Element* connectivity = find_array(cells, "connectivity");
            const Element* offsets = find_array(cells, "offsets");
            const Element* types = find_array(cells, "types");
            if (!connectivity || !offsets || !types)
                fail(xml_.line_at(cells->offset) + "<Cells> needs DataArrays named connectivity, offsets and types");
            vtk::RawCells raw;
            std::vector<std::int64_t> ends = read_indices(*offsets, n_cells);
            raw.offsets.reserve(n_cells + 1);
            raw.offsets.insert(raw.offsets.end(), ends.begin(), ends.end());
            std::int64_t connectivity_size = raw.offsets.back();
            for (std::size_t i = 1; i < raw.offsets.size(); ++i)
                if (raw.offsets[i] < raw.offsets[i - 1])
                    fail(xml_.line_at(offsets->offset) + "cell offsets decrease at cell " + std::to_string(i - 1));
            // 8 entries per cell at most are of any use, and the connectivity cannot be larger than the file.
            if (connectivity_size < 0 || static_cast<std::uint64_t>(connectivity_size) > 8 * static_cast<std::uint64_t>(n_cells) + text_.size())
                fail(xml_.line_at(offsets->offset) + "cell offsets end at " + std::to_string(connectivity_size) + ", more than the file can hold");
            raw.connectivity = read_indices(*connectivity, static_cast<std::size_t>(connectivity_size));
            vtk::check_offsets(xml_.line_at(offsets->offset), raw.offsets, raw.connectivity.size());
            raw.types.reserve(n_cells);
            for_each_value(*types, n_cells, true, [&](std::size_t i, double, std::int64_t type, auto&& where) {
                // The location is worked out only for a bad cell: line_at counts lines from the
                // start of the file, which for every cell made reading quadratic.
                if (type != vtk::vtk_hexahedron && type != vtk::vtk_voxel) vtk::check_cell_type(where(), first_cell + i, type);
                raw.types.push_back(type);
            });
            vtk::append_hexes(xml_.line_at(connectivity->offset), raw, first_point, n_points, out_);
        }

        read_data(piece.child("PointData"), n_points, first_point, piece_index, out_.point_data);
        read_data(piece.child("CellData"), n_cells, first_cell, piece_index, out_.cell_data);
    }

    void read_data(const Element* parent, std::size_t entities, std::size_t first_entity, std::size_t piece_index,
                   std::vector<DataArray>& arrays) {
        if (!parent) return;
        for (const auto& e : parent->children) {
            if (e.name != "DataArray") continue;
            const std::string* type_name = e.attribute("type");
            if (type_name && (*type_name == "String" || *type_name == "Bit")) continue;  // not representable in VolumeData
            std::string name = array_name(e);
            int components = components_of(e);
            DataArray* target = nullptr;
            for (auto& a : arrays)
                if (a.name == name) target = &a;
            if (!target) {
                if (piece_index > 0) fail(xml_.line_at(e.offset) + describe(e) + " appears in piece " + std::to_string(piece_index) + " but not in piece 0");
                arrays.push_back({name, components, vtk::scalar_is_integer(array_type(e)), {}});
                target = &arrays.back();
            } else if (target->components != components || target->entity_count() != first_entity) {
                fail(xml_.line_at(e.offset) + describe(e) + " appears twice or with different components in different pieces");
            }
            std::size_t count = entities * static_cast<std::size_t>(components);
            target->values.reserve(target->values.size() + std::min(count, text_.size()));
            for_each_value(e, count, false, [&](std::size_t, double v, std::int64_t, auto&&) { target->values.push_back(v); });
        }
    }

    std::string_view text_;
    XmlReader xml_;
    bool big_endian_ = false;
    std::size_t header_size_ = 4;
    bool compressed_ = false;
    bool appended_base64_ = false;
    std::size_t appended_data_ = 0;  ///< file offset just after the '_'
    VolumeData out_;
};

// --- the .vtu writer -----------------------------------------------------------------------

std::string xml_escape(const std::string& s) {
    std::string out;
    for (char c : s) {
        switch (c) {
            case '&': out += "&amp;"; break;
            case '<': out += "&lt;"; break;
            case '>': out += "&gt;"; break;
            case '"': out += "&quot;"; break;
            case '\'': out += "&apos;"; break;
            case '\t': out += "&#9;"; break;
            case '\n': out += "&#10;"; break;
            case '\r': out += "&#13;"; break;
            default:
                // XML 1.0 cannot carry other control characters at all, not even as &#N;.
                out.push_back(static_cast<unsigned char>(c) < 32 ? '_' : c);
        }
    }
    return out;
}

class VtuWriter {
public:
    VtuWriter(const VolumeData& data, bool binary) : data_(data), binary_(binary) {}

    std::string write() {
        out_ += "<?xml version=\"1.0\"?>\n";
        out_ += "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n";
        out_ += "  <UnstructuredGrid>\n";
        out_ += "    <Piece NumberOfPoints=\"" + std::to_string(data_.points.size()) + "\" NumberOfCells=\"" +
                std::to_string(data_.hexes.size()) + "\">\n";
        write_data("PointData", data_.point_data);
        write_data("CellData", data_.cell_data);

        out_ += "      <Points>\n";
        array_begin("Float64", "Points", 3);
        for (const Vec3& p : data_.points)
            for (int c = 0; c < 3; ++c) put_real(p[c], c == 2 ? '\n' : ' ');
        array_end(8 * 3 * data_.points.size());
        out_ += "      </Points>\n";

        out_ += "      <Cells>\n";
        array_begin("Int64", "connectivity", 1);
        for (const auto& h : data_.hexes)
            for (int k = 0; k < 8; ++k) put_int64(h[static_cast<std::size_t>(k)], k == 7 ? '\n' : ' ');
        array_end(8 * 8 * data_.hexes.size());
        array_begin("Int64", "offsets", 1);
        for (std::size_t c = 1; c <= data_.hexes.size(); ++c) put_int64(static_cast<std::int64_t>(8 * c), '\n');
        array_end(8 * data_.hexes.size());
        array_begin("UInt8", "types", 1);
        for (std::size_t c = 0; c < data_.hexes.size(); ++c) {
            if (binary_) appended_.push_back(static_cast<char>(vtk::vtk_hexahedron));
            else out_ += "12\n";
        }
        array_end(data_.hexes.size());
        out_ += "      </Cells>\n";
        out_ += "    </Piece>\n  </UnstructuredGrid>\n";
        if (binary_) {
            out_ += "  <AppendedData encoding=\"raw\">\n   _";
            out_ += appended_;
            out_ += "\n  </AppendedData>\n";
        }
        out_ += "</VTKFile>\n";
        return std::move(out_);
    }

private:
    void array_begin(const char* type, const std::string& name, int components) {
        out_ += "        <DataArray type=\"" + std::string(type) + "\" Name=\"" + xml_escape(name) + "\" NumberOfComponents=\"" +
                std::to_string(components) + "\" format=\"";
        if (binary_) {
            out_ += "appended\" offset=\"" + std::to_string(appended_.size()) + "\"/>\n";
            header_at_ = appended_.size();
            vtk::store_int64(appended_, 0, false);  // byte count, filled in by array_end
        } else {
            out_ += "ascii\">\n";
        }
    }
    void array_end(std::size_t bytes) {
        if (binary_) {
            std::string size;
            vtk::store_int64(size, static_cast<std::int64_t>(bytes), false);
            appended_.replace(header_at_, 8, size);
        } else {
            out_ += "        </DataArray>\n";
        }
    }
    void put_real(double v, char separator) {
        if (binary_) vtk::store_double(appended_, v, false);
        else { vtk::append_real(out_, v); out_.push_back(separator); }
    }
    void put_int64(std::int64_t v, char separator) {
        if (binary_) vtk::store_int64(appended_, v, false);
        else { vtk::append_int(out_, v); out_.push_back(separator); }
    }
    void write_data(const char* section, const std::vector<DataArray>& arrays) {
        if (arrays.empty()) return;
        out_ += "      <" + std::string(section) + ">\n";
        for (const auto& a : arrays) {
            bool as_int = vtk::fits_int32(a);
            array_begin(as_int ? "Int32" : "Float64", a.name, a.components);
            std::size_t components = static_cast<std::size_t>(a.components);
            for (std::size_t i = 0; i < a.values.size(); ++i) {
                char separator = (i + 1) % components == 0 ? '\n' : ' ';
                if (!as_int) put_real(a.values[i], separator);
                else if (binary_) vtk::store_int32(appended_, static_cast<std::int32_t>(a.values[i]), false);
                else { vtk::append_int(out_, static_cast<std::int64_t>(a.values[i])); out_.push_back(separator); }
            }
            array_end(a.values.size() * (as_int ? 4 : 8));
        }
        out_ += "      </" + std::string(section) + ">\n";
    }

    const VolumeData& data_;
    bool binary_;
    std::string out_, appended_;
    std::size_t header_at_ = 0;
};

}  // namespace

Result<VolumeData> parse_vtu(std::string_view content, const std::string& source_name) {
    try {
        return VtuReader(content).read();
    } catch (const ParseFailure& f) {
        return io_detail::parse_error(source_name, f.message);
    } catch (const vtk::UnsupportedFailure& f) {
        return make_error(ErrorCode::unsupported, source_name + ": " + f.message);
    } catch (const std::bad_alloc&) {
        return io_detail::parse_error(source_name, "out of memory");
    }
}

std::string format_vtu(const VolumeData& data, const WriteOptions& options) {
    vtk::check_writable(data, "format_vtu");
    return VtuWriter(data, options.binary).write();
}

}  // namespace hexsheet
