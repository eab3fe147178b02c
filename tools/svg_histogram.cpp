// The scaled-Jacobian histogram as SVG (see svg_histogram.h).
#include "svg_histogram.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace hexsheet::cli {

namespace {

// Layout in SVG user units.
constexpr double width = 720;
constexpr double plot_left = 72, plot_right = 700, plot_top = 60, plot_bottom = 320;
constexpr double plot_height = plot_bottom - plot_top;

// Verdict's scaled Jacobian never exceeds 1 except by round-off; above this it is the 1e30 sentinel
// (a collapsed edge) or garbage, so the cell is degenerate.
constexpr double round_off = 1e-9;

std::string format(const char* spec, double v) {
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, spec, v);
    return buffer;
}

// Coordinates: two decimals are below a pixel at any reasonable zoom.
std::string coordinate(double v) { return format("%.2f", v); }
// Values shown to a reader.
std::string number(double v) {
    if (v == 0) v = 0;  // no "-0"
    return format("%.4g", v);
}
std::string percent(std::size_t part, std::size_t whole) {
    if (!whole) return "-";
    double share = 100.0 * static_cast<double>(part) / static_cast<double>(whole);
    // A few bad hexes among many must not read as "0.0 %".
    return format(part && share < 0.1 ? "%.2g %%" : "%.1f %%", share);
}

// Decodes one UTF-8 sequence at s[i]; returns its length, or 0 when it is malformed, overlong, a
// surrogate or beyond U+10FFFF.
std::size_t utf8_sequence(const std::string& s, std::size_t i, char32_t& code) {
    auto byte = [&](std::size_t k) { return static_cast<unsigned char>(s[k]); };
    unsigned char b0 = byte(i);
    std::size_t length = b0 < 0x80 ? 1 : (b0 >> 5) == 0x6 ? 2 : (b0 >> 4) == 0xE ? 3 : (b0 >> 3) == 0x1E ? 4 : 0;
    if (length == 0 || i + length > s.size()) return 0;
    code = length == 1 ? b0 : length == 2 ? (b0 & 0x1F) : length == 3 ? (b0 & 0x0F) : (b0 & 0x07);
    for (std::size_t k = 1; k < length; ++k) {
        if ((byte(i + k) & 0xC0) != 0x80) return 0;
        code = (code << 6) | (byte(i + k) & 0x3F);
    }
    static constexpr char32_t smallest[] = {0, 0, 0x80, 0x800, 0x10000};
    if (code < smallest[length] || code > 0x10FFFF || (code >= 0xD800 && code <= 0xDFFF)) return 0;
    return length;
}

// Text for XML character data and attribute values: markup characters escaped, and whatever XML 1.0
// cannot carry at all (control characters, U+FFFE/U+FFFF, invalid UTF-8) replaced by '?', so any
// title gives a well-formed document.
std::string xml_escape(const std::string& s) {
    std::string out;
    out.reserve(s.size());
    for (std::size_t i = 0; i < s.size();) {
        char32_t code = 0;
        std::size_t length = utf8_sequence(s, i, code);
        bool allowed = length && (code == 0x9 || code == 0xA || code == 0xD || (code >= 0x20 && code != 0xFFFE && code != 0xFFFF));
        if (!allowed) {
            out += '?';
            i += length ? length : 1;
            continue;
        }
        switch (code) {
            case '&':
                out += "&amp;";
                break;
            case '<':
                out += "&lt;";
                break;
            case '>':
                out += "&gt;";
                break;
            case '"':
                out += "&quot;";
                break;
            case '\'':
                out += "&apos;";
                break;
            default:
                out.append(s, i, length);
        }
        i += length;
    }
    return out;
}

// A round tick spacing: about `target` steps over `range`, 1, 2, 2.5 or 5 times a power of ten
// (2.5 only where `allow_quarter`; counts want whole numbers).
double nice_step(double range, int target, bool allow_quarter) {
    double raw = range / target;
    double power = std::pow(10.0, std::floor(std::log10(raw)));
    for (double m : {1.0, 2.0, 2.5, 5.0, 10.0}) {
        if (m == 2.5 && !allow_quarter) continue;
        if (m * power >= raw * (1 - 1e-12)) return m * power;
    }
    return 10 * power;
}

struct Counts {
    std::vector<std::size_t> bins;
    std::size_t total = 0, valid = 0, non_finite = 0, degenerate = 0, outside = 0;
    std::size_t below_02 = 0, below_03 = 0, acceptable = 0;
    double min = std::numeric_limits<double>::infinity(), sum = 0;
};

}  // namespace

std::string scaled_jacobian_histogram_svg(std::span<const double> values, const HistogramOptions& options) {
    if (options.bins < 1 || options.bins > 10000) throw std::invalid_argument("scaled_jacobian_histogram_svg: bins must be in [1, 10000]");
    if (!std::isfinite(options.hi)) throw std::invalid_argument("scaled_jacobian_histogram_svg: hi must be finite");
    if (std::isinf(options.lo) || options.lo >= options.hi)
        throw std::invalid_argument("scaled_jacobian_histogram_svg: lo must be finite (or NaN) and below hi");

    Counts c;
    c.total = values.size();
    for (double v : values) {
        if (!std::isfinite(v)) {
            ++c.non_finite;
            continue;
        }
        if (v > 1 + round_off) {
            ++c.degenerate;
            continue;
        }
        ++c.valid;
        c.min = std::min(c.min, v);
        c.sum += v;
        if (v < 0.2) ++c.below_02;
        if (v < 0.3) ++c.below_03;
        if (v >= 0.5) ++c.acceptable;
    }
    const double hi = options.hi;
    const double lo = !std::isnan(options.lo) ? options.lo : (c.valid && c.min < hi ? c.min : hi - 1);
    const double span = hi - lo, slack = round_off * span;
    // Bin edges from lo and the bin index (not by accumulating a width), so that 0 is 0, not 7e-17.
    auto edge = [&](std::size_t i) {
        double e = i == static_cast<std::size_t>(options.bins) ? hi : lo + span * static_cast<double>(i) / options.bins;
        return std::abs(e) < 1e-12 * span ? 0.0 : e;
    };
    c.bins.assign(static_cast<std::size_t>(options.bins), 0);
    for (double v : values) {
        if (!std::isfinite(v) || v > 1 + round_off) continue;
        if (v < lo - slack || v > hi + slack) {
            ++c.outside;
            continue;
        }
        auto i = std::min(static_cast<std::size_t>((std::clamp(v, lo, hi) - lo) / span * options.bins), c.bins.size() - 1);
        // The division can round across an edge; the edges as written decide.
        if (i > 0 && v < edge(i))
            --i;
        else if (i + 1 < c.bins.size() && v >= edge(i + 1))
            ++i;
        ++c.bins[i];
    }

    // The count axis: `height_of` maps a count to a bar height; ticks are (count, label) pairs.
    const std::size_t peak = *std::max_element(c.bins.begin(), c.bins.end());
    std::vector<double> ticks;
    double top = 0;
    if (options.log_counts) {
        int decades = std::max(1, static_cast<int>(std::ceil(std::log10(std::max<double>(1, static_cast<double>(peak))) - 1e-12)));
        top = std::pow(10.0, decades);
        ticks.push_back(0);
        for (int d = 0; d <= decades; ++d) ticks.push_back(std::pow(10.0, d));
    } else {
        double step = std::max(1.0, nice_step(std::max<double>(1, static_cast<double>(peak)), 5, false));
        top = std::max(1.0, std::ceil(static_cast<double>(peak) / step - 1e-12)) * step;
        for (double t = 0; t <= top * (1 + 1e-12); t += step) ticks.push_back(t);
    }
    auto height_of = [&](double count) {
        return options.log_counts ? plot_height * std::log10(1 + count) / std::log10(1 + top) : plot_height * count / top;
    };
    auto x_of = [&](double v) { return plot_left + (plot_right - plot_left) * (v - lo) / span; };

    std::vector<std::string> notes;
    if (c.total == 0) notes.push_back("no values");
    if (c.non_finite) notes.push_back(std::to_string(c.non_finite) + " non-finite value(s) (NaN or infinite), not drawn");
    if (c.degenerate)
        notes.push_back(std::to_string(c.degenerate) + " degenerate hex(es): scaled Jacobian above 1 (Verdict's 1e30 sentinel), not drawn");
    if (c.outside) notes.push_back(std::to_string(c.outside) + " value(s) outside [" + number(lo) + ", " + number(hi) + "], not drawn");
    const double height = 412 + 18 * static_cast<double>(notes.size());

    const std::string title = xml_escape(options.title.empty() ? std::string("Scaled Jacobian") : options.title);
    std::string svg;
    auto line = [&](const std::string& text) { svg += text + "\n"; };
    line(R"(<?xml version="1.0" encoding="UTF-8"?>)");
    line(R"(<svg xmlns="http://www.w3.org/2000/svg" version="1.1" width=")" + coordinate(width) + R"(" height=")" + coordinate(height) +
         R"(" viewBox="0 0 )" + coordinate(width) + " " + coordinate(height) + R"(" font-family="sans-serif" font-size="12">)");
    line("<title>" + title + "</title>");
    line(R"(<rect width="100%" height="100%" fill="#ffffff"/>)");
    line(R"(<text class="title" x=")" + coordinate(plot_left) + R"(" y="26" font-size="16" font-weight="bold">)" + title + "</text>");

    // Legend: the bar colours, by the centre of each bin.
    struct Band {
        const char* name;
        const char* fill;
        const char* label;
    };
    const Band bands[] = {
        {"inverted", "#c0392b", "inverted (&lt;= 0)"}, {"poor", "#e69f00", "(0, 0.5)"}, {"acceptable", "#3b75af", "acceptable [0.5, 1]"}};
    double legend_x = plot_left;
    for (const Band& b : bands) {
        line(R"(<rect x=")" + coordinate(legend_x) + R"(" y="37" width="10" height="10" fill=")" + b.fill + R"("/>)");
        line(R"(<text x=")" + coordinate(legend_x + 14) + R"(" y="46" font-size="11">)" + b.label + "</text>");
        legend_x += 140;
    }

    // Count axis: grid lines and labels.
    for (double t : ticks) {
        double y = plot_bottom - height_of(t);
        line(R"(<line x1=")" + coordinate(plot_left) + R"(" y1=")" + coordinate(y) + R"(" x2=")" + coordinate(plot_right) + R"(" y2=")" +
             coordinate(y) + R"(" stroke="#dddddd" stroke-width="1"/>)");
        line(R"(<text x=")" + coordinate(plot_left - 6) + R"(" y=")" + coordinate(y + 4) + R"(" text-anchor="end">)" + format("%.0f", t) +
             "</text>");
    }
    line("<text transform=\"translate(20 " + coordinate((plot_top + plot_bottom) / 2) + ") rotate(-90)\" text-anchor=\"middle\">" +
         std::string(options.log_counts ? "hexes (log scale)" : "hexes") + "</text>");

    // Bars: one rect per bin, empty bins at height 0 so that bin i is always the i-th bar.
    const double bar_width = (plot_right - plot_left) / options.bins;
    const double gap = bar_width > 4 ? 1 : 0;
    for (std::size_t i = 0; i < c.bins.size(); ++i) {
        double left = edge(i), right = edge(i + 1);
        double centre = (left + right) / 2;
        const Band& band = centre <= 0 ? bands[0] : centre < 0.5 ? bands[1] : bands[2];
        double h = height_of(static_cast<double>(c.bins[i]));
        line(std::string(R"(<rect class="bar )") + band.name + R"(" x=")" + coordinate(plot_left + bar_width * static_cast<double>(i)) +
             R"(" y=")" + coordinate(plot_bottom - h) + R"(" width=")" + coordinate(bar_width - gap) + R"(" height=")" + coordinate(h) +
             R"(" fill=")" + band.fill + R"("><title>[)" + number(left) + ", " + number(right) + (i + 1 == c.bins.size() ? "]" : ")") +
             ": " + std::to_string(c.bins[i]) + "</title></rect>");
    }

    // Reference lines where quality is usually judged: 0 (inverted), 0.2 and 0.3 (the thresholds
    // of the untangling literature), 0.5 (Verdict's acceptable range).
    for (double r : {0.0, 0.2, 0.3, 0.5}) {
        if (r <= lo || r >= hi) continue;
        double x = x_of(r);
        line(R"(<line x1=")" + coordinate(x) + R"(" y1=")" + coordinate(plot_top) + R"(" x2=")" + coordinate(x) + R"(" y2=")" +
             coordinate(plot_bottom) + R"(" stroke="#555555" stroke-width="1" stroke-dasharray=")" + (r == 0 ? "none" : "4 3") + R"("/>)");
        line(R"(<text x=")" + coordinate(x) + R"(" y=")" + coordinate(plot_top - 3) + R"(" font-size="10" text-anchor="middle">)" +
             number(r) + "</text>");
    }

    // Value axis.
    line(R"(<line x1=")" + coordinate(plot_left) + R"(" y1=")" + coordinate(plot_bottom) + R"(" x2=")" + coordinate(plot_right) +
         R"(" y2=")" + coordinate(plot_bottom) + R"(" stroke="#000000" stroke-width="1"/>)");
    line(R"(<line x1=")" + coordinate(plot_left) + R"(" y1=")" + coordinate(plot_top) + R"(" x2=")" + coordinate(plot_left) + R"(" y2=")" +
         coordinate(plot_bottom) + R"(" stroke="#000000" stroke-width="1"/>)");
    const double step = nice_step(span, 8, true);
    for (double k = std::ceil(lo / step - 1e-9); k * step <= hi + 1e-9 * step; k += 1) {
        double t = k * step, x = x_of(t);
        line(R"(<line x1=")" + coordinate(x) + R"(" y1=")" + coordinate(plot_bottom) + R"(" x2=")" + coordinate(x) + R"(" y2=")" +
             coordinate(plot_bottom + 5) + R"(" stroke="#000000" stroke-width="1"/>)");
        line(R"(<text x=")" + coordinate(x) + R"(" y=")" + coordinate(plot_bottom + 18) + R"(" text-anchor="middle">)" + number(t) +
             "</text>");
    }
    line(R"(<text x=")" + coordinate((plot_left + plot_right) / 2) + R"(" y=")" + coordinate(plot_bottom + 36) +
         R"(" text-anchor="middle">scaled Jacobian</text>)");

    // The figures, shares of all n values (a degenerate or NaN cell counts in n but in no share).
    std::string summary = "n = " + std::to_string(c.total);
    summary += c.valid ? ", min " + number(c.min) + ", mean " + number(c.sum / static_cast<double>(c.valid)) : ", min -, mean -";
    line(R"(<text class="stats" x=")" + coordinate(plot_left) + R"(" y=")" + coordinate(plot_bottom + 62) + R"(">)" + summary + "</text>");
    line(R"(<text class="stats" x=")" + coordinate(plot_left) + R"(" y=")" + coordinate(plot_bottom + 80) + R"(">below 0.2: )" +
         std::to_string(c.below_02) + " (" + percent(c.below_02, c.total) + "), below 0.3: " + std::to_string(c.below_03) + " (" +
         percent(c.below_03, c.total) + "), in Verdict's acceptable range [0.5, 1]: " + std::to_string(c.acceptable) + " (" +
         percent(c.acceptable, c.total) + ")</text>");
    for (std::size_t k = 0; k < notes.size(); ++k)
        line(R"(<text class="note" x=")" + coordinate(plot_left) + R"(" y=")" + coordinate(plot_bottom + 98 + 18 * static_cast<double>(k)) +
             R"(" fill="#a02020">)" + xml_escape(notes[k]) + "</text>");
    line("</svg>");
    return svg;
}

}  // namespace hexsheet::cli
