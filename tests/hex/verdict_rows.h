// Shared by the Verdict oracle tests of quads and tets (4-point elements): reading a
// tests/data/verdict/*.csv file into rows, and the 1e-9 comparison.
#pragma once

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "hexsheet/hex/vec3.h"

namespace hexsheet::test {

/// One row: id, family, N corners, avg_size_param, then metric columns by name.
template <std::size_t N>
struct VerdictRow {
    std::string id;
    std::string family;
    std::array<Vec3, N> points;
    double average = 0.0;
    std::map<std::string, double> expected;  // metric column -> value
};

inline std::vector<std::string> split_csv_line(const std::string& line) {
    std::vector<std::string> fields;
    std::stringstream stream(line);
    std::string field;
    while (std::getline(stream, field, ',')) {
        fields.push_back(field);
    }
    return fields;
}

inline double parse_number(const std::string& text) {
    // strtod accepts "nan", "1e+30" and the %.17g output the file was written with.
    char* end = nullptr;
    const double value = std::strtod(text.c_str(), &end);
    EXPECT_EQ(*end, '\0') << "not a number: '" << text << "'";
    return value;
}

/// Reads tests/data/verdict/FILE (a compile definition gives the folder).
template <std::size_t N>
std::vector<VerdictRow<N>> read_verdict_rows(const std::string& file) {
    const std::string path = std::string(HEXSHEET_TEST_DATA_DIR "/verdict/") + file;
    std::ifstream in(path);
    if (!in) {
        ADD_FAILURE() << "cannot open " << path;
        return {};
    }
    std::string line;
    std::getline(in, line);
    const std::vector<std::string> header = split_csv_line(line);
    // id, family, 3N coordinates, avg_size_param, then the metrics.
    constexpr std::size_t average_column = 2 + 3 * N;
    EXPECT_EQ(header.at(average_column), "avg_size_param");
    std::vector<VerdictRow<N>> rows;
    while (std::getline(in, line)) {
        if (line.empty()) continue;
        const std::vector<std::string> fields = split_csv_line(line);
        EXPECT_EQ(fields.size(), header.size()) << line;
        if (fields.size() != header.size()) continue;
        VerdictRow<N> row;
        row.id = fields[0];
        row.family = fields[1];
        for (std::size_t i = 0; i < N; ++i) {
            row.points[i] = Vec3{parse_number(fields[2 + 3 * i]), parse_number(fields[3 + 3 * i]),
                                 parse_number(fields[4 + 3 * i])};
        }
        row.average = parse_number(fields[average_column]);
        for (std::size_t c = average_column + 1; c < header.size(); ++c) {
            row.expected[header[c]] = parse_number(fields[c]);
        }
        rows.push_back(std::move(row));
    }
    return rows;
}

/// 1e-9 relative, or 1e-12 absolute for values near zero; NaN matches only NaN.
inline bool matches(double expected, double got) {
    if (std::isnan(expected) || std::isnan(got)) {
        return std::isnan(expected) && std::isnan(got);
    }
    const double difference = std::fabs(expected - got);
    return difference <= 1e-9 * std::fabs(expected) || difference <= 1e-12;
}

template <std::size_t N>
std::string describe(const VerdictRow<N>& row, const std::string& metric, double expected, double got) {
    std::ostringstream out;
    out.precision(17);
    out << "row " << row.id << " (" << row.family << ") metric " << metric << ": expected "
        << expected << ", got " << got;
    return out.str();
}

}  // namespace hexsheet::test
