// tools/svg_histogram.cpp, compiled into tools_tests directly (it links no hexsheet library):
// well-formed SVG, bar heights that follow counts made by hand, the notes for what is not drawn,
// the escaped title.
#include "svg_histogram.h"

#include <gtest/gtest.h>

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "cli_test_support.h"

namespace {

using hexsheet::cli::HistogramOptions;
using hexsheet::cli::scaled_jacobian_histogram_svg;
using namespace hexsheet_cli_test;

// Four bins over [-1, 1]: [-1, -0.5) 1, [-0.5, 0) 0, [0, 0.5) 2, [0.5, 1] 5 (1.0 in the closed last bin).
const std::vector<double> by_hand = {-0.9, 0.1, 0.2, 0.6, 0.7, 0.8, 0.9, 1.0};
const std::vector<double> by_hand_counts = {1, 0, 2, 5};

struct Bar {
    std::string band;
    double height = 0;
    std::string tooltip;
};

// The value of attribute `name` inside the tag text `tag`, "" when absent.
std::string attribute(const std::string& tag, const std::string& name) {
    std::size_t at = tag.find(" " + name + "=\"");
    if (at == std::string::npos) return "";
    at += name.size() + 3;
    return tag.substr(at, tag.find('"', at) - at);
}

// The bars in document order, from the <rect class="bar ..."> elements and their <title> child.
// (Plain string search: std::regex trips GCC 12's -Wmaybe-uninitialized in the sanitizer build.)
std::vector<Bar> bars(const std::string& svg) {
    std::vector<Bar> out;
    for (std::size_t at = svg.find("<rect class=\"bar "); at != std::string::npos; at = svg.find("<rect class=\"bar ", at + 1)) {
        std::string tag = svg.substr(at, svg.find('>', at) - at);
        std::size_t title = svg.find("<title>", at) + 7;
        out.push_back({attribute(tag, "class").substr(4), std::strtod(attribute(tag, "height").c_str(), nullptr),
                       svg.substr(title, svg.find("</title>", title) - title)});
    }
    return out;
}

// Character data with the five predefined entities replaced (all the generator writes).
std::string unescape(std::string s) {
    for (auto [entity, ch] : {std::pair{"&lt;", "<"}, {"&gt;", ">"}, {"&quot;", "\""}, {"&apos;", "'"}, {"&amp;", "&"}})
        for (std::size_t at = s.find(entity); at != std::string::npos; at = s.find(entity, at + 1)) s.replace(at, std::strlen(entity), ch);
    return s;
}

// The text of the <text class="..."> elements of that class, in order, unescaped.
std::vector<std::string> texts(const std::string& svg, const std::string& cls) {
    std::vector<std::string> out;
    const std::string open = "<text class=\"" + cls + "\"";
    for (std::size_t at = svg.find(open); at != std::string::npos; at = svg.find(open, at + 1)) {
        std::size_t begin = svg.find('>', at) + 1;
        out.push_back(unescape(svg.substr(begin, svg.find("</text>", begin) - begin)));
    }
    return out;
}

// A small well-formedness check that needs nothing installed: one root <svg>, every tag closed in
// order, no raw '<' in character data and no '&' but the five predefined entities (all the
// generator writes).
::testing::AssertionResult balanced(const std::string& svg) {
    std::vector<std::string> open;
    std::size_t i = svg.find("<svg ");
    if (i == std::string::npos) return ::testing::AssertionFailure() << "no <svg> root";
    bool root_closed = false;
    while (i < svg.size()) {
        if (svg[i] == '&') {
            bool entity = false;
            for (const char* e : {"&amp;", "&lt;", "&gt;", "&quot;", "&apos;"}) entity = entity || svg.compare(i, std::strlen(e), e) == 0;
            if (!entity) return ::testing::AssertionFailure() << "bare & at " << i;
            ++i;
            continue;
        }
        if (svg[i] != '<') {
            if (root_closed && !std::isspace(static_cast<unsigned char>(svg[i])))
                return ::testing::AssertionFailure() << "text after the root";
            ++i;
            continue;
        }
        if (root_closed) return ::testing::AssertionFailure() << "a second root element at " << i;
        std::size_t end = svg.find('>', i);
        if (end == std::string::npos) return ::testing::AssertionFailure() << "unterminated tag at " << i;
        std::string tag = svg.substr(i + 1, end - i - 1);
        if (tag.find('<') != std::string::npos) return ::testing::AssertionFailure() << "'<' inside a tag at " << i;
        std::size_t quotes = 0;
        for (char ch : tag) quotes += ch == '"';
        if (quotes % 2) return ::testing::AssertionFailure() << "unbalanced quotes in <" << tag << ">";
        if (tag.front() == '/') {
            std::string name = tag.substr(1);
            if (open.empty() || open.back() != name) return ::testing::AssertionFailure() << "</" << name << "> closes nothing open";
            open.pop_back();
            root_closed = open.empty();
        } else if (tag.back() != '/') {
            open.push_back(tag.substr(0, tag.find_first_of(" \t\n")));
        }
        i = end + 1;
    }
    if (!open.empty()) return ::testing::AssertionFailure() << "<" << open.back() << "> never closed";
    return ::testing::AssertionSuccess();
}

bool have_python() {
    static const bool found = run_shell("python3 -c 'import xml.dom.minidom' >/dev/null 2>&1").status == 0;
    return found;
}

// Parses the file with Python's XML parser and checks the SVG root; returns what the script printed
// (the parsed <title> text on success), and its exit status.
CommandResult parse_with_python(const std::string& svg) {
    auto path = temp_dir() / "histogram.svg";
    std::ofstream(path, std::ios::binary) << svg;
    const std::string script =
        "import sys, xml.dom.minidom as m\n"
        "d = m.parse(sys.argv[1]); r = d.documentElement\n"
        "assert r.tagName == 'svg', r.tagName\n"
        "assert r.getAttribute('xmlns') == 'http://www.w3.org/2000/svg'\n"
        "assert r.getAttribute('version') == '1.1'\n"
        "assert len(r.getAttribute('viewBox').split()) == 4\n"
        "t = [n for n in r.childNodes if n.nodeType == n.ELEMENT_NODE][0]\n"
        "assert t.tagName == 'title'\n"
        "sys.stdout.buffer.write(''.join(c.data for c in t.childNodes).encode('utf-8'))\n";
    std::ofstream(path.parent_path() / "check.py") << script;
    return run_shell("python3 " + (path.parent_path() / "check.py").string() + " " + path.string() + " 2>&1");
}

TEST(SvgHistogram, WellFormedSvg) {
    for (bool log_counts : {true, false}) {
        HistogramOptions options;
        options.log_counts = log_counts;
        options.title = "grid 3x3x3";
        std::string svg = scaled_jacobian_histogram_svg(by_hand, options);
        EXPECT_EQ(svg.rfind("<?xml version=\"1.0\" encoding=\"UTF-8\"?>", 0), 0u);
        EXPECT_NE(svg.find("xmlns=\"http://www.w3.org/2000/svg\""), std::string::npos);
        EXPECT_NE(svg.find("viewBox=\"0 0 "), std::string::npos);
        EXPECT_TRUE(balanced(svg));
        if (!have_python()) {
            std::printf("python3 not found: the XML parser check is skipped (the balanced-tag check ran)\n");
            continue;
        }
        CommandResult parsed = parse_with_python(svg);
        EXPECT_EQ(parsed.status, 0) << parsed.out;
        EXPECT_EQ(parsed.out, "grid 3x3x3");
    }
}

TEST(SvgHistogram, LinearBarHeightsFollowCounts) {
    HistogramOptions options;
    options.bins = 4;
    options.log_counts = false;
    std::vector<Bar> b = bars(scaled_jacobian_histogram_svg(by_hand, options));
    ASSERT_EQ(b.size(), 4u);
    // The peak (5) is a tick, so the tallest bar fills the plot and the others are in proportion.
    ASSERT_GT(b[3].height, 0);
    for (std::size_t i = 0; i < 4; ++i) EXPECT_NEAR(b[i].height / b[3].height, by_hand_counts[i] / 5.0, 1e-3) << i;
    EXPECT_EQ(b[1].height, 0);
    EXPECT_EQ(b[0].tooltip, "[-1, -0.5): 1");
    EXPECT_EQ(b[1].tooltip, "[-0.5, 0): 0");
    EXPECT_EQ(b[2].tooltip, "[0, 0.5): 2");
    EXPECT_EQ(b[3].tooltip, "[0.5, 1]: 5");
    EXPECT_EQ(b[0].band, "inverted");
    EXPECT_EQ(b[2].band, "poor");
    EXPECT_EQ(b[3].band, "acceptable");
}

TEST(SvgHistogram, LogBarHeightsFollowLogCounts) {
    HistogramOptions options;
    options.bins = 4;
    std::vector<Bar> b = bars(scaled_jacobian_histogram_svg(by_hand, options));
    ASSERT_EQ(b.size(), 4u);
    // Heights follow log10(1 + count): a single hex still shows, an empty bin stays at the baseline.
    for (std::size_t i = 0; i < 4; ++i)
        EXPECT_NEAR(b[i].height / b[3].height, std::log10(1 + by_hand_counts[i]) / std::log10(6.0), 1e-3) << i;
    EXPECT_GT(b[0].height, 0);
    EXPECT_EQ(b[1].height, 0);

    // A hundred times the counts: the order of the bars stays, and 100 is one decade above 10.
    std::vector<double> many;
    for (int k = 0; k < 100; ++k) many.insert(many.end(), by_hand.begin(), by_hand.end());
    many.insert(many.end(), 10, -0.25);  // bin 1 gets 10
    std::vector<Bar> m = bars(scaled_jacobian_histogram_svg(many, options));
    ASSERT_EQ(m.size(), 4u);
    EXPECT_NEAR(m[0].height / m[1].height, std::log10(101.0) / std::log10(11.0), 1e-3);
    EXPECT_NEAR(m[3].height / m[2].height, std::log10(501.0) / std::log10(201.0), 1e-3);
}

TEST(SvgHistogram, StatisticsWrittenAsText) {
    HistogramOptions options;
    options.bins = 4;
    std::string svg = scaled_jacobian_histogram_svg(by_hand, options);
    std::vector<std::string> stats = texts(svg, "stats");
    ASSERT_EQ(stats.size(), 2u);
    // mean = 3.4 / 8; below 0.2: -0.9, 0.1; below 0.3: and 0.2; in [0.5, 1]: the five from 0.6 to 1.
    EXPECT_EQ(stats[0], "n = 8, min -0.9, mean 0.425");
    EXPECT_EQ(stats[1], "below 0.2: 2 (25.0 %), below 0.3: 3 (37.5 %), in Verdict's acceptable range [0.5, 1]: 5 (62.5 %)");
    EXPECT_TRUE(texts(svg, "note").empty());
}

TEST(SvgHistogram, NanAndSentinelNotedNotDrawn) {
    std::vector<double> values = by_hand;
    const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
    values.insert(values.end(), {nan, inf, 1e30, 1e30, 1e30, 1 + 1e-12});  // the last one is round-off: it counts as 1
    HistogramOptions options;
    options.bins = 4;
    options.log_counts = false;
    std::string svg = scaled_jacobian_histogram_svg(values, options);
    EXPECT_TRUE(balanced(svg));
    std::vector<Bar> b = bars(svg);
    ASSERT_EQ(b.size(), 4u);
    EXPECT_EQ(b[3].tooltip, "[0.5, 1]: 6");
    EXPECT_EQ(b[2].tooltip, "[0, 0.5): 2");
    std::vector<std::string> notes = texts(svg, "note");
    ASSERT_EQ(notes.size(), 2u);
    EXPECT_EQ(notes[0], "2 non-finite value(s) (NaN or infinite), not drawn");
    EXPECT_EQ(notes[1], "3 degenerate hex(es): scaled Jacobian above 1 (Verdict's 1e30 sentinel), not drawn");
    std::vector<std::string> stats = texts(svg, "stats");
    ASSERT_EQ(stats.size(), 2u);
    // n counts every value; min and mean only the 9 drawable ones; shares are of all 14.
    EXPECT_EQ(stats[0].substr(0, 23), "n = 14, min -0.9, mean ");
    EXPECT_NEAR(std::strtod(stats[0].substr(23).c_str(), nullptr), 4.4 / 9, 1e-4);
    EXPECT_NE(stats[1].find("in Verdict's acceptable range [0.5, 1]: 6 (42.9 %)"), std::string::npos) << stats[1];
}

TEST(SvgHistogram, AxisFromTheMinimumAndValuesOutside) {
    HistogramOptions options;
    options.bins = 2;
    options.log_counts = false;
    options.lo = std::numeric_limits<double>::quiet_NaN();  // from the minimum, 0.2
    std::vector<Bar> b = bars(scaled_jacobian_histogram_svg(std::vector<double>{0.2, 0.5, 0.7, 0.9}, options));
    ASSERT_EQ(b.size(), 2u);
    EXPECT_EQ(b[0].tooltip, "[0.2, 0.6): 2");
    EXPECT_EQ(b[1].tooltip, "[0.6, 1]: 2");

    options.lo = 0;  // -0.5 is a valid value off the axis: noted, and still in min, mean and shares
    std::string svg = scaled_jacobian_histogram_svg(std::vector<double>{-0.5, 0.25, 0.75}, options);
    ASSERT_EQ(texts(svg, "note").size(), 1u);
    EXPECT_EQ(texts(svg, "note")[0], "1 value(s) outside [0, 1], not drawn");
    EXPECT_EQ(texts(svg, "stats")[0], "n = 3, min -0.5, mean 0.1667");
    EXPECT_EQ(bars(svg)[0].tooltip, "[0, 0.5): 1");

    svg = scaled_jacobian_histogram_svg(std::vector<double>{});
    EXPECT_TRUE(balanced(svg));
    EXPECT_EQ(texts(svg, "note"), std::vector<std::string>{"no values"});
    EXPECT_EQ(bars(svg).size(), 40u);
}

TEST(SvgHistogram, TitleEscaped) {
    HistogramOptions options;
    options.title = "bunny <pillowed> & \"smoothed\" 'v2'";
    std::string svg = scaled_jacobian_histogram_svg(by_hand, options);
    EXPECT_EQ(svg.find("<pillowed>"), std::string::npos);
    EXPECT_NE(svg.find("<title>bunny &lt;pillowed&gt; &amp; &quot;smoothed&quot; &apos;v2&apos;</title>"), std::string::npos);
    EXPECT_EQ(texts(svg, "title").size(), 1u);
    EXPECT_TRUE(balanced(svg));
    if (have_python()) {
        CommandResult parsed = parse_with_python(svg);
        EXPECT_EQ(parsed.status, 0) << parsed.out;
        EXPECT_EQ(parsed.out, options.title);
    }

    // What XML cannot carry at all becomes '?'; valid UTF-8 passes through.
    options.title = std::string("a\x01") + "b\xff" + "c \xc3\xa9";
    svg = scaled_jacobian_histogram_svg(by_hand, options);
    EXPECT_NE(svg.find("<title>a?b?c \xc3\xa9</title>"), std::string::npos);
    if (have_python()) {
        CommandResult parsed = parse_with_python(svg);
        EXPECT_EQ(parsed.status, 0) << parsed.out;
        EXPECT_EQ(parsed.out, "a?b?c \xc3\xa9");
    }
}

TEST(SvgHistogram, BadOptionsThrow) {
    HistogramOptions options;
    options.bins = 0;
    EXPECT_THROW(scaled_jacobian_histogram_svg(by_hand, options), std::invalid_argument);
    options = {};
    options.lo = 1;
    EXPECT_THROW(scaled_jacobian_histogram_svg(by_hand, options), std::invalid_argument);
    options = {};
    options.hi = std::numeric_limits<double>::quiet_NaN();
    EXPECT_THROW(scaled_jacobian_histogram_svg(by_hand, options), std::invalid_argument);
    options = {};
    options.lo = -std::numeric_limits<double>::infinity();
    EXPECT_THROW(scaled_jacobian_histogram_svg(by_hand, options), std::invalid_argument);
}

}  // namespace
