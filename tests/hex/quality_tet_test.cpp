// Tests for libhex/src/quality_tet.cpp: every row and metric of Verdict 1.4.5's reference
// values (tests/data/verdict/tet_public.csv), plus a few properties that do not come from
// the CSV.
#include <hexsheet/hex/quality_tet.h>

#include <gtest/gtest.h>

#include "hex/verdict_rows.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <map>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

namespace hexsheet {
namespace {

using VerdictRow = test::VerdictRow<4>;
using test::describe;
using test::matches;

const std::vector<VerdictRow>& tet_rows() {
    static const std::vector<VerdictRow> rows = test::read_verdict_rows<4>("tet_public.csv");
    return rows;
}

using Single = std::function<double(const TetPoints&, double average)>;

std::map<std::string, Single> single_functions() {
    auto plain = [](double (*f)(const TetPoints&)) {
        return Single([f](const TetPoints& p, double) { return f(p); });
    };
    return {
        {"volume", plain(tet_volume)},
        {"jacobian", plain(tet_jacobian)},
        {"scaled_jacobian", plain(tet_scaled_jacobian)},
        {"condition", plain(tet_condition)},
        {"shape", plain(tet_shape)},
        {"mean_ratio", plain(tet_mean_ratio)},
        {"aspect_ratio", plain(tet_aspect_ratio)},
        {"aspect_frobenius", plain(tet_aspect_frobenius)},
        {"aspect_gamma", plain(tet_aspect_gamma)},
        {"radius_ratio", plain(tet_radius_ratio)},
        {"edge_ratio", plain(tet_edge_ratio)},
        {"minimum_angle", plain(tet_minimum_angle)},
        {"collapse_ratio", plain(tet_collapse_ratio)},
        {"distortion", plain(tet_distortion)},
        {"inradius", plain(tet_inradius)},
        {"normalized_inradius", plain(tet_normalized_inradius)},
        {"equiangle_skew", plain(tet_equiangle_skew)},
        {"equivolume_skew", plain(tet_equivolume_skew)},
        {"squish_index", plain(tet_squish_index)},
        {"timestep", Single([](const TetPoints& p, double) { return tet_timestep(p); })},
        {"relative_size_squared", tet_relative_size_squared},
        {"shape_and_size", tet_shape_and_size},
    };
}

/// Splits a CSV metric column into (metric name, average to use).
std::pair<std::string, double> column_metric(const std::string& column, const VerdictRow& row) {
    const std::string suffix = "_ref1";
    if (column.size() > suffix.size() &&
        column.compare(column.size() - suffix.size(), suffix.size(), suffix) == 0) {
        return {column.substr(0, column.size() - suffix.size()), 1.0};
    }
    return {column, row.average};
}

TEST(QualityTetVerdict, CsvHasAllRowsAndEveryColumnIsAMetric) {
    const std::vector<VerdictRow>& rows = tet_rows();
    ASSERT_EQ(rows.size(), 96u);
    const std::map<std::string, Single> functions = single_functions();
    for (const auto& [column, value] : rows.front().expected) {
        (void)value;
        const std::string metric = column_metric(column, rows.front()).first;
        EXPECT_TRUE(functions.count(metric) == 1) << "no function for column " << column;
        EXPECT_NE(std::find(tet_metric_names.begin(), tet_metric_names.end(), metric),
                  tet_metric_names.end())
            << column;
    }
    EXPECT_EQ(functions.size(), tet_metric_names.size());
}

TEST(QualityTetVerdict, SingleFunctionsMatchEveryRow) {
    const std::map<std::string, Single> functions = single_functions();
    int compared = 0;
    int failed = 0;
    for (const VerdictRow& row : tet_rows()) {
        for (const auto& [column, expected] : row.expected) {
            const auto [metric, average] = column_metric(column, row);
            const auto function = functions.find(metric);
            ASSERT_NE(function, functions.end()) << column;
            const double got = function->second(row.points, average);
            ++compared;
            if (!matches(expected, got)) {
                ++failed;
                ADD_FAILURE() << describe(row, column, expected, got);
            }
        }
    }
    EXPECT_EQ(compared, 96 * 24);
    EXPECT_EQ(failed, 0);
}

TEST(QualityTetVerdict, StructFunctionMatchesEveryRow) {
    int failed = 0;
    for (const VerdictRow& row : tet_rows()) {
        const TetMetrics with_average = tet_metrics(row.points, row.average);
        const TetMetrics with_one = tet_metrics(row.points, 1.0);
        for (const auto& [column, expected] : row.expected) {
            const auto [metric, average] = column_metric(column, row);
            const auto name = std::find(tet_metric_names.begin(), tet_metric_names.end(), metric);
            ASSERT_NE(name, tet_metric_names.end()) << column;
            const std::size_t index = static_cast<std::size_t>(name - tet_metric_names.begin());
            // The *_ref1 columns are the size metrics with an average of 1.
            const bool ref1 = column != metric;
            EXPECT_EQ(average, ref1 ? 1.0 : row.average);
            const double got = tet_metric_value(ref1 ? with_one : with_average, index);
            if (!matches(expected, got)) {
                ++failed;
                ADD_FAILURE() << describe(row, column, expected, got);
            }
        }
    }
    EXPECT_EQ(failed, 0);
}

TEST(QualityTetVerdict, StructEqualsSingleFunctionsBitForBit) {
    const std::map<std::string, Single> functions = single_functions();
    for (const VerdictRow& row : tet_rows()) {
        const TetMetrics m = tet_metrics(row.points, row.average);
        for (std::size_t i = 0; i < tet_metric_names.size(); ++i) {
            const double single = functions.at(std::string(tet_metric_names[i]))(row.points, row.average);
            const double field = tet_metric_value(m, i);
            EXPECT_TRUE((std::isnan(single) && std::isnan(field)) || single == field)
                << "row " << row.id << " " << tet_metric_names[i];
        }
    }
}

TEST(QualityTetApi, MetricValueRejectsBadIndex) {
    EXPECT_THROW(tet_metric_value(TetMetrics{}, tet_metric_names.size()), std::invalid_argument);
}

// ---- properties not taken from the CSV ----

// Regular tet of edge 1, positively oriented.
const TetPoints regular = {Vec3{0, 0, 0}, Vec3{1, 0, 0}, Vec3{0.5, std::sqrt(3.0) / 2, 0},
                           Vec3{0.5, std::sqrt(3.0) / 6, std::sqrt(2.0 / 3.0)}};

TEST(QualityTetProperties, RegularTetHasIdealValues) {
    const double volume = std::sqrt(2.0) / 12;
    const TetMetrics m = tet_metrics(regular, volume);
    EXPECT_NEAR(m.volume, volume, 1e-15);
    EXPECT_NEAR(m.jacobian, std::sqrt(2.0) / 2, 1e-15);
    EXPECT_NEAR(m.scaled_jacobian, 1.0, 1e-14);
    EXPECT_NEAR(m.condition, 1.0, 1e-14);
    EXPECT_NEAR(m.shape, 1.0, 1e-14);
    EXPECT_NEAR(m.mean_ratio, 1.0, 1e-14);
    EXPECT_NEAR(m.aspect_ratio, 1.0, 1e-14);
    EXPECT_NEAR(m.aspect_frobenius, 1.0, 1e-14);
    EXPECT_NEAR(m.aspect_gamma, 1.0, 1e-12);
    EXPECT_NEAR(m.radius_ratio, 1.0, 1e-14);
    EXPECT_NEAR(m.edge_ratio, 1.0, 1e-14);
    EXPECT_NEAR(m.minimum_angle, std::acos(1.0 / 3.0) * 180 / std::numbers::pi, 1e-10);
    EXPECT_NEAR(m.collapse_ratio, std::sqrt(6.0) / 3, 1e-14);
    EXPECT_EQ(m.distortion, 1.0);
    EXPECT_NEAR(m.inradius, 1 / std::sqrt(24.0), 1e-15);
    EXPECT_NEAR(m.normalized_inradius, 1.0, 1e-14);
    EXPECT_NEAR(m.equiangle_skew, 0.0, 1e-14);
    EXPECT_NEAR(m.equivolume_skew, 0.0, 1e-14);
    EXPECT_NEAR(m.squish_index, 0.0, 1e-14);
    EXPECT_NEAR(m.timestep, 2 / std::sqrt(24.0) / std::sqrt(1.2), 1e-15);
    EXPECT_NEAR(m.relative_size_squared, 1.0, 1e-14);
    EXPECT_NEAR(m.shape_and_size, 1.0, 1e-14);
}

TetPoints transformed(const TetPoints& p, double scale, const Vec3& shift) {
    TetPoints q;
    const double c = std::cos(0.7);
    const double s = std::sin(0.7);
    for (int i = 0; i < 4; ++i) {
        // A rotation by 0.7 rad about x, then scaling and translation.
        q[i] = Vec3{p[i].x, c * p[i].y - s * p[i].z, s * p[i].y + c * p[i].z} * scale + shift;
    }
    return q;
}

TEST(QualityTetProperties, DimensionlessMetricsAreSimilarityInvariant) {
    const TetPoints skewed = {Vec3{0, 0, 0}, Vec3{2, 0.1, 0}, Vec3{0.4, 1.3, 0.2},
                              Vec3{0.3, 0.2, 0.6}};
    for (double scale : {1e-4, 1.0, 3.0, 1e5}) {
        // The shift is not scaled, so at scale 1e-4 the edge vectors lose ~4 digits to
        // cancellation: hence 1e-9 rather than machine precision.
        const TetPoints q = transformed(skewed, scale, Vec3{-4, 1, 2});
        EXPECT_NEAR(tet_scaled_jacobian(q), tet_scaled_jacobian(skewed), 1e-9) << scale;
        EXPECT_NEAR(tet_condition(q), tet_condition(skewed), 1e-9) << scale;
        EXPECT_NEAR(tet_shape(q), tet_shape(skewed), 1e-9) << scale;
        EXPECT_NEAR(tet_mean_ratio(q), tet_mean_ratio(skewed), 1e-9) << scale;
        EXPECT_NEAR(tet_aspect_ratio(q), tet_aspect_ratio(skewed), 1e-9) << scale;
        EXPECT_NEAR(tet_edge_ratio(q), tet_edge_ratio(skewed), 1e-9) << scale;
        EXPECT_NEAR(tet_minimum_angle(q), tet_minimum_angle(skewed), 1e-7) << scale;
        EXPECT_NEAR(tet_volume(q), tet_volume(skewed) * scale * scale * scale,
                    1e-9 * scale * scale * scale);
    }
}

TEST(QualityTetProperties, InversionFlipsSignedMetrics) {
    const TetPoints mirrored = {regular[1], regular[0], regular[2], regular[3]};
    EXPECT_LT(tet_volume(mirrored), 0.0);
    EXPECT_NEAR(tet_scaled_jacobian(mirrored), -1.0, 1e-14);
    EXPECT_NEAR(tet_condition(mirrored), -1.0, 1e-14);
    EXPECT_NEAR(tet_mean_ratio(mirrored), -1.0, 1e-14);
    EXPECT_EQ(tet_shape(mirrored), 0.0);
    EXPECT_EQ(tet_relative_size_squared(mirrored, 1.0), 0.0);
}

TEST(QualityTetProperties, DegenerateTetsGiveSentinels) {
    const TetPoints point = {Vec3{1, 1, 1}, Vec3{1, 1, 1}, Vec3{1, 1, 1}, Vec3{1, 1, 1}};
    EXPECT_EQ(tet_scaled_jacobian(point), 1e30);
    EXPECT_EQ(tet_edge_ratio(point), 1e30);
    EXPECT_EQ(tet_condition(point), 1e30);
    EXPECT_TRUE(std::isnan(tet_inradius(point)));
    // A flat tet (all four points in a plane) has zero volume but finite edges.
    const TetPoints flat = {Vec3{0, 0, 0}, Vec3{1, 0, 0}, Vec3{0, 1, 0}, Vec3{1, 1, 0}};
    EXPECT_EQ(tet_scaled_jacobian(flat), 0.0);
    EXPECT_EQ(tet_aspect_ratio(flat), 1e30);
    EXPECT_EQ(tet_mean_ratio(flat), 0.0);
}

TEST(QualityTetProperties, TimestepFollowsTheMaterial) {
    // Doubling the stiffness divides the time step by sqrt 2.
    EXPECT_NEAR(tet_timestep(regular, 1.0, 0.25, 2.0) * std::sqrt(2.0), tet_timestep(regular),
                1e-15);
}

}  // namespace
}  // namespace hexsheet
