// Verdict-exactness of the hex quality metrics against the reference values of Verdict 1.4.5
// (tests/data/verdict/hex_public.csv), plus a few properties that do not come from the CSV.
#include <gtest/gtest.h>
#include <hexsheet/hex/quality_hex.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace hexsheet {
namespace {

struct CsvTable {
    std::vector<std::string> header;
    std::vector<std::vector<std::string>> rows;

    std::size_t column(const std::string& name) const {
        for (std::size_t i = 0; i < header.size(); ++i)
            if (header[i] == name) return i;
        throw std::invalid_argument("no column " + name);
    }
};

std::vector<std::string> split_csv_line(const std::string& line) {
    std::vector<std::string> fields;
    std::stringstream stream(line);
    std::string field;
    while (std::getline(stream, field, ',')) fields.push_back(field);
    return fields;
}

CsvTable read_csv(const std::string& path) {
    CsvTable table;
    std::ifstream in(path);
    if (!in) return table;
    std::string line;
    if (std::getline(in, line)) table.header = split_csv_line(line);
    while (std::getline(in, line))
        if (!line.empty()) table.rows.push_back(split_csv_line(line));
    return table;
}

double parse_double(const std::string& text) { return std::strtod(text.c_str(), nullptr); }

// Metrics with a physical dimension get a purely relative tolerance; the dimensionless ones
// also accept an absolute 1e-12 near zero.
bool is_dimensional(const std::string& metric) {
    return metric == "volume" || metric == "jacobian" || metric == "dimension" || metric == "timestep";
}

bool matches(const std::string& metric, double expected, double got) {
    if (std::isnan(expected)) return std::isnan(got);
    if (std::isnan(got)) return false;
    if (expected == got) return true;
    const double difference = std::fabs(expected - got);
    if (difference <= 1e-9 * std::fmax(std::fabs(expected), std::fabs(got))) return true;
    return !is_dimensional(metric) && difference <= 1e-12;
}

using SingleMetric = std::function<double(const HexPoints&, double average_volume)>;

const std::map<std::string, SingleMetric>& single_functions() {
    static const std::map<std::string, SingleMetric> functions = {
        {"volume", [](const HexPoints& p, double) { return hex_volume(p); }},
        {"jacobian", [](const HexPoints& p, double) { return hex_jacobian(p); }},
        {"scaled_jacobian", [](const HexPoints& p, double) { return hex_scaled_jacobian(p); }},
        {"nodal_jacobian_ratio", [](const HexPoints& p, double) { return hex_nodal_jacobian_ratio(p); }},
        {"condition", [](const HexPoints& p, double) { return hex_condition(p); }},
        {"shape", [](const HexPoints& p, double) { return hex_shape(p); }},
        {"shear", [](const HexPoints& p, double) { return hex_shear(p); }},
        {"edge_ratio", [](const HexPoints& p, double) { return hex_edge_ratio(p); }},
        {"max_edge_ratio", [](const HexPoints& p, double) { return hex_max_edge_ratio(p); }},
        {"max_aspect_frobenius", [](const HexPoints& p, double) { return hex_max_aspect_frobenius(p); }},
        {"med_aspect_frobenius", [](const HexPoints& p, double) { return hex_med_aspect_frobenius(p); }},
        {"oddy", [](const HexPoints& p, double) { return hex_oddy(p); }},
        {"skew", [](const HexPoints& p, double) { return hex_skew(p); }},
        {"equiangle_skew", [](const HexPoints& p, double) { return hex_equiangle_skew(p); }},
        {"taper", [](const HexPoints& p, double) { return hex_taper(p); }},
        {"stretch", [](const HexPoints& p, double) { return hex_stretch(p); }},
        {"diagonal", [](const HexPoints& p, double) { return hex_diagonal(p); }},
        {"dimension", [](const HexPoints& p, double) { return hex_dimension(p); }},
        {"distortion", [](const HexPoints& p, double) { return hex_distortion(p); }},
        {"timestep", [](const HexPoints& p, double) { return hex_timestep(p); }},
        {"relative_size_squared", [](const HexPoints& p, double a) { return hex_relative_size_squared(p, a); }},
        {"shape_and_size", [](const HexPoints& p, double a) { return hex_shape_and_size(p, a); }},
        {"shear_and_size", [](const HexPoints& p, double a) { return hex_shear_and_size(p, a); }},
    };
    return functions;
}

bool bitwise_equal(double a, double b) { return (std::isnan(a) && std::isnan(b)) || a == b; }

TEST(QualityHex, MatchesVerdictReferenceValues) {
    const std::string path = std::string(HEXSHEET_TEST_DATA_DIR) + "/verdict/hex_public.csv";
    const CsvTable table = read_csv(path);
    if (table.rows.empty()) GTEST_SKIP() << "reference data not found: " << path;

    const std::size_t id_column = table.column("id");
    const std::size_t family_column = table.column("family");
    const std::size_t x0_column = table.column("x0");
    const std::size_t average_column = table.column("avg_size_param");

    std::size_t compared = 0, failed = 0, bit_exact = 0;
    std::map<std::string, int> failures_per_metric;
    for (const auto& row : table.rows) {
        ASSERT_EQ(row.size(), table.header.size()) << "malformed row " << row[0];
        HexPoints p;
        for (int i = 0; i < 8; ++i)
            p[i] = Vec3{parse_double(row[x0_column + 3 * i]), parse_double(row[x0_column + 3 * i + 1]),
                        parse_double(row[x0_column + 3 * i + 2])};
        const double average = parse_double(row[average_column]);
        const HexMetrics all = hex_metrics(p, average);
        const HexMetrics all_ref1 = hex_metrics(p, 1.0);

        for (std::size_t index = 0; index < hex_metric_names.size(); ++index) {
            const std::string metric(hex_metric_names[index]);
            const SingleMetric& single = single_functions().at(metric);
            const bool is_size = metric == "relative_size_squared" || metric == "shape_and_size" || metric == "shear_and_size";
            struct Case {
                std::string column;
                double average;
                const HexMetrics* metrics;
            };
            std::vector<Case> cases = {{metric, average, &all}};
            if (is_size) cases.push_back({metric + "_ref1", 1.0, &all_ref1});
            for (const Case& c : cases) {
                const double expected = parse_double(row[table.column(c.column)]);
                const double got_single = single(p, c.average);
                const double got_all = hex_metric_value(*c.metrics, index);
                ++compared;
                const bool ok = matches(metric, expected, got_single);
                if (bitwise_equal(expected, got_single)) ++bit_exact;
                if (!ok) {
                    ++failed;
                    ++failures_per_metric[c.column];
                }
                EXPECT_TRUE(ok) << "row " << row[id_column] << " (" << row[family_column] << ") " << c.column << ": expected "
                                << row[table.column(c.column)] << ", got " << testing::PrintToString(got_single);
                EXPECT_TRUE(bitwise_equal(got_single, got_all))
                    << "row " << row[id_column] << " " << c.column << ": hex_metrics gives " << testing::PrintToString(got_all)
                    << ", the single function " << testing::PrintToString(got_single);
            }
        }
    }
    std::cout << "[ verdict  ] " << table.rows.size() << " rows, " << compared << " values, " << failed << " mismatches, " << bit_exact
              << " bit-exact\n";
    for (const auto& [column, count] : failures_per_metric) std::cout << "[ verdict  ]   " << column << ": " << count << " mismatches\n";
}

HexPoints unit_cube() {
    return {Vec3{0, 0, 0}, Vec3{1, 0, 0}, Vec3{1, 1, 0}, Vec3{0, 1, 0}, Vec3{0, 0, 1}, Vec3{1, 0, 1}, Vec3{1, 1, 1}, Vec3{0, 1, 1}};
}

HexPoints perturbed_hex() {
    HexPoints p = unit_cube();
    const double offsets[8][3] = {{0.05, -0.02, 0.03}, {0.1, 0.04, -0.06},  {-0.07, 0.12, 0.02}, {0.03, -0.05, 0.08},
                                  {-0.04, 0.06, -0.1}, {0.09, -0.03, 0.05}, {0.02, 0.07, 0.11},  {-0.08, -0.01, -0.04}};
    for (int i = 0; i < 8; ++i) p[i] += Vec3{offsets[i][0], offsets[i][1], offsets[i][2]};
    return p;
}

TEST(QualityHex, UnitCubeValues) {
    const HexMetrics m = hex_metrics(unit_cube(), 1.0);
    EXPECT_DOUBLE_EQ(m.volume, 1.0);
    EXPECT_EQ(m.jacobian, 1.0);
    EXPECT_EQ(m.scaled_jacobian, 1.0);
    EXPECT_DOUBLE_EQ(m.condition, 1.0);
    EXPECT_DOUBLE_EQ(m.shape, 1.0);
    EXPECT_EQ(m.oddy, 0.0);
    EXPECT_DOUBLE_EQ(m.dimension, std::sqrt(3.0) / 3.0);
    EXPECT_DOUBLE_EQ(m.relative_size_squared, 1.0);
    EXPECT_THROW(hex_metric_value(m, hex_metric_names.size()), std::invalid_argument);
}

TEST(QualityHex, ScaleInvariantMetrics) {
    const HexPoints p = perturbed_hex();
    HexPoints big = p;
    for (Vec3& v : big) v *= 1e3;
    EXPECT_NEAR(hex_scaled_jacobian(big), hex_scaled_jacobian(p), 1e-12);
    EXPECT_NEAR(hex_condition(big), hex_condition(p), 1e-12);
    EXPECT_NEAR(hex_shape(big), hex_shape(p), 1e-12);
    EXPECT_NEAR(hex_volume(big), 1e9 * hex_volume(p), 1e-12 * 1e9);
}

// Orientation-preserving relabelings: rotations of the cube's vertex labels (start at another
// bottom corner; flip the hex upside down) keep every corner frame, only permuted.
TEST(QualityHex, InvariantUnderOrientationPreservingRelabeling) {
    const HexPoints p = perturbed_hex();
    const int relabelings[][8] = {
        {1, 2, 3, 0, 5, 6, 7, 4}, {2, 3, 0, 1, 6, 7, 4, 5}, {3, 0, 1, 2, 7, 4, 5, 6}, {4, 7, 6, 5, 0, 3, 2, 1}, {1, 5, 6, 2, 0, 4, 7, 3}};
    const HexMetrics reference = hex_metrics(p, 1.0);
    for (const auto& map : relabelings) {
        HexPoints r;
        for (int i = 0; i < 8; ++i) r[i] = p[map[i]];
        const HexMetrics m = hex_metrics(r, 1.0);
        EXPECT_NEAR(m.volume, reference.volume, 1e-12);
        EXPECT_NEAR(m.jacobian, reference.jacobian, 1e-12);
        EXPECT_NEAR(m.scaled_jacobian, reference.scaled_jacobian, 1e-12);
        EXPECT_NEAR(m.condition, reference.condition, 1e-12);
        EXPECT_NEAR(m.shape, reference.shape, 1e-12);
        EXPECT_NEAR(m.shear, reference.shear, 1e-12);
        EXPECT_NEAR(m.oddy, reference.oddy, 1e-12);
        EXPECT_NEAR(m.nodal_jacobian_ratio, reference.nodal_jacobian_ratio, 1e-12);
        EXPECT_NEAR(m.distortion, reference.distortion, 1e-12);
        EXPECT_NEAR(m.relative_size_squared, reference.relative_size_squared, 1e-12);
    }
}

TEST(QualityHex, MirrorCubeIsInverted) {
    HexPoints mirror = unit_cube();
    for (Vec3& v : mirror) v.x = -v.x;
    EXPECT_EQ(hex_scaled_jacobian(mirror), -1.0);
    EXPECT_LT(hex_volume(mirror), 0.0);
    EXPECT_EQ(hex_shape(mirror), 0.0);
    EXPECT_EQ(hex_condition(mirror), 1e30);
}

}  // namespace
}  // namespace hexsheet
