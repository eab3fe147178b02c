// Private to libhex: a whitespace tokenizer over a file held in memory, tracking line numbers,
// shared by the text readers. Failures throw ParseFailure, which the reader's entry point turns
// into an Error naming the file and the line.
#pragma once

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <string_view>

#include "hexsheet/hex/result.h"

namespace hexsheet::io_detail {

/// Thrown inside readers; caught at the reader's entry point.
struct ParseFailure {
    std::string message;  ///< already carries the location ("line 12: ...", "byte 4096: ...")
};

[[noreturn]] inline void fail(std::string message) { throw ParseFailure{std::move(message)}; }

/// "FILE: MESSAGE", the form of every reader error.
inline Error parse_error(const std::string& source, const std::string& message) {
    return make_error(ErrorCode::parse, source + ": " + message);
}

class TextScanner {
public:
    explicit TextScanner(std::string_view text) : text_(text) {}

    /// Skips spaces, tabs, CR and newlines (counting lines).
    void skip_space() {
        while (pos_ < text_.size()) {
            char c = text_[pos_];
            if (c == '\n') { ++line_; ++pos_; }
            else if (c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v') ++pos_;
            else break;
        }
    }
    bool at_end() { skip_space(); return pos_ >= text_.size(); }

    /// The next whitespace-delimited token; fails at end of input with `what` in the message.
    std::string_view token(const char* what) {
        skip_space();
        if (pos_ >= text_.size()) fail(where() + "unexpected end of file, expected " + what);
        std::size_t start = pos_;
        while (pos_ < text_.size() && !is_space(text_[pos_])) ++pos_;
        return text_.substr(start, pos_ - start);
    }
    /// Peeks at the next token without consuming it ("" at end).
    std::string_view peek_token() {
        std::size_t p = pos_, l = line_;
        std::string_view t = at_end() ? std::string_view{} : token("token");
        pos_ = p; line_ = l;
        return t;
    }

    std::int64_t integer(const char* what) {
        std::string_view t = token(what);
        std::int64_t v = 0;
        auto [ptr, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
        if (ec != std::errc() || ptr != t.data() + t.size())
            fail(where_token() + "expected " + what + " (an integer), found '" + shorten(t) + "'");
        return v;
    }
    /// An integer in [lo, hi].
    std::int64_t integer_in(const char* what, std::int64_t lo, std::int64_t hi) {
        std::int64_t v = integer(what);
        if (v < lo || v > hi)
            fail(where_token() + std::string(what) + " " + std::to_string(v) + " is out of range [" +
                 std::to_string(lo) + ", " + std::to_string(hi) + "]");
        return v;
    }
    /// A finite real number.
    double real(const char* what) {
        std::string_view t = token(what);
        double v = 0;
        auto [ptr, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
        if (ec == std::errc::result_out_of_range) fail(where_token() + std::string(what) + " '" + shorten(t) + "' overflows");
        if (ec != std::errc() || ptr != t.data() + t.size())
            fail(where_token() + "expected " + what + " (a number), found '" + shorten(t) + "'");
        if (!std::isfinite(v)) fail(where_token() + std::string(what) + " is not finite ('" + shorten(t) + "')");
        return v;
    }
    /// Consumes the next token, failing unless it equals `expected` (case-sensitive).
    void expect(std::string_view expected) {
        std::string_view t = token(std::string(expected).c_str());
        if (t != expected) fail(where_token() + "expected '" + std::string(expected) + "', found '" + shorten(t) + "'");
    }
    /// The rest of the current line (without the newline), consuming it.
    std::string_view rest_of_line() {
        std::size_t start = pos_;
        while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
        std::string_view l = text_.substr(start, pos_ - start);
        if (pos_ < text_.size()) { ++pos_; ++line_; }
        while (!l.empty() && l.back() == '\r') l.remove_suffix(1);
        return l;
    }

    std::size_t line() const { return line_; }
    std::size_t offset() const { return pos_; }
    void set_offset(std::size_t pos) { pos_ = pos; }  ///< for binary sections; line counting stops being meaningful
    std::string_view text() const { return text_; }

    /// "line N: " for messages about what comes next.
    std::string where() const { return "line " + std::to_string(line_) + ": "; }
    /// "line N: " for the token just read (same line, since tokens do not span lines).
    std::string where_token() const { return where(); }

    static std::string shorten(std::string_view t) {
        std::string s(t.substr(0, 40));
        for (char& c : s) if (static_cast<unsigned char>(c) < 32 || static_cast<unsigned char>(c) > 126) c = '?';
        return t.size() > 40 ? s + "..." : s;
    }

private:
    static bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v'; }
    std::string_view text_;
    std::size_t pos_ = 0;
    std::size_t line_ = 1;
};

}  // namespace hexsheet::io_detail
