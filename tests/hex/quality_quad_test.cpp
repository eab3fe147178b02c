// Tests for libhex/src/quality_quad.cpp: every row and metric of Verdict 1.4.5's reference
// values (tests/data/verdict/quad_public.csv), plus a few properties that do not come from
// the CSV.
#include <hexsheet/hex/quality_quad.h>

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

const std::vector<VerdictRow>& quad_rows() {
    static const std::vector<VerdictRow> rows = test::read_verdict_rows<4>("quad_public.csv");
    return rows;
}

using Single = std::function<double(const QuadPoints&, double average)>;

std::map<std::string, Single> single_functions() {
    auto plain = [](double (*f)(const QuadPoints&)) {
        return Single([f](const QuadPoints& p, double) { return f(p); });
    };
    return {
        {"area", plain(quad_area)},
        {"jacobian", plain(quad_jacobian)},
        {"scaled_jacobian", plain(quad_scaled_jacobian)},
        {"condition", plain(quad_condition)},
        {"shape", plain(quad_shape)},
        {"shear", plain(quad_shear)},
        {"aspect_ratio", plain(quad_aspect_ratio)},
        {"edge_ratio", plain(quad_edge_ratio)},
        {"max_edge_ratio", plain(quad_max_edge_ratio)},
        {"radius_ratio", plain(quad_radius_ratio)},
        {"max_aspect_frobenius", plain(quad_max_aspect_frobenius)},
        {"med_aspect_frobenius", plain(quad_med_aspect_frobenius)},
        {"skew", plain(quad_skew)},
        {"equiangle_skew", plain(quad_equiangle_skew)},
        {"taper", plain(quad_taper)},
        {"warpage", plain(quad_warpage)},
        {"stretch", plain(quad_stretch)},
        {"oddy", plain(quad_oddy)},
        {"minimum_angle", plain(quad_minimum_angle)},
        {"maximum_angle", plain(quad_maximum_angle)},
        {"distortion", plain(quad_distortion)},
        {"relative_size_squared", quad_relative_size_squared},
        {"shape_and_size", quad_shape_and_size},
        {"shear_and_size", quad_shear_and_size},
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

TEST(QualityQuadVerdict, CsvHasAllRowsAndEveryColumnIsAMetric) {
    const std::vector<VerdictRow>& rows = quad_rows();
    ASSERT_EQ(rows.size(), 153u);
    const std::map<std::string, Single> functions = single_functions();
    for (const auto& [column, value] : rows.front().expected) {
        (void)value;
        const std::string metric = column_metric(column, rows.front()).first;
        EXPECT_TRUE(functions.count(metric) == 1) << "no function for column " << column;
        EXPECT_NE(std::find(quad_metric_names.begin(), quad_metric_names.end(), metric),
                  quad_metric_names.end())
            << column;
    }
    EXPECT_EQ(functions.size(), quad_metric_names.size());
}

TEST(QualityQuadVerdict, SingleFunctionsMatchEveryRow) {
    const std::map<std::string, Single> functions = single_functions();
    int compared = 0;
    int failed = 0;
    for (const VerdictRow& row : quad_rows()) {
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
    EXPECT_EQ(compared, 153 * 27);
    EXPECT_EQ(failed, 0);
}

TEST(QualityQuadVerdict, StructFunctionMatchesEveryRow) {
    int failed = 0;
    for (const VerdictRow& row : quad_rows()) {
        const QuadMetrics with_average = quad_metrics(row.points, row.average);
        const QuadMetrics with_one = quad_metrics(row.points, 1.0);
        for (const auto& [column, expected] : row.expected) {
            const auto [metric, average] = column_metric(column, row);
            const auto name = std::find(quad_metric_names.begin(), quad_metric_names.end(), metric);
            ASSERT_NE(name, quad_metric_names.end()) << column;
            const std::size_t index = static_cast<std::size_t>(name - quad_metric_names.begin());
            // The *_ref1 columns are the size metrics with an average of 1.
            const bool ref1 = column != metric;
            EXPECT_EQ(average, ref1 ? 1.0 : row.average);
            const double got = quad_metric_value(ref1 ? with_one : with_average, index);
            if (!matches(expected, got)) {
                ++failed;
                ADD_FAILURE() << describe(row, column, expected, got);
            }
        }
    }
    EXPECT_EQ(failed, 0);
}

TEST(QualityQuadVerdict, StructEqualsSingleFunctionsBitForBit) {
    const std::map<std::string, Single> functions = single_functions();
    for (const VerdictRow& row : quad_rows()) {
        const QuadMetrics m = quad_metrics(row.points, row.average);
        for (std::size_t i = 0; i < quad_metric_names.size(); ++i) {
            const double single = functions.at(std::string(quad_metric_names[i]))(row.points, row.average);
            const double field = quad_metric_value(m, i);
            EXPECT_TRUE((std::isnan(single) && std::isnan(field)) || single == field)
                << "row " << row.id << " " << quad_metric_names[i];
        }
    }
}

TEST(QualityQuadApi, MetricValueRejectsBadIndex) {
    EXPECT_THROW(quad_metric_value(QuadMetrics{}, quad_metric_names.size()), std::invalid_argument);
}

// ---- properties not taken from the CSV ----

const QuadPoints unit_square = {Vec3{0, 0, 0}, Vec3{1, 0, 0}, Vec3{1, 1, 0}, Vec3{0, 1, 0}};

TEST(QualityQuadProperties, UnitSquareHasIdealValues) {
    const QuadMetrics m = quad_metrics(unit_square, 1.0);
    EXPECT_DOUBLE_EQ(m.area, 1.0);
    EXPECT_DOUBLE_EQ(m.jacobian, 1.0);
    EXPECT_DOUBLE_EQ(m.scaled_jacobian, 1.0);
    EXPECT_DOUBLE_EQ(m.condition, 1.0);
    EXPECT_DOUBLE_EQ(m.shape, 1.0);
    EXPECT_DOUBLE_EQ(m.shear, 1.0);
    EXPECT_DOUBLE_EQ(m.aspect_ratio, 1.0);
    EXPECT_DOUBLE_EQ(m.edge_ratio, 1.0);
    EXPECT_DOUBLE_EQ(m.max_edge_ratio, 1.0);
    EXPECT_DOUBLE_EQ(m.radius_ratio, 1.0);
    EXPECT_DOUBLE_EQ(m.max_aspect_frobenius, 1.0);
    EXPECT_DOUBLE_EQ(m.med_aspect_frobenius, 1.0);
    EXPECT_DOUBLE_EQ(m.skew, 0.0);
    EXPECT_NEAR(m.equiangle_skew, 0.0, 1e-14);
    EXPECT_DOUBLE_EQ(m.taper, 0.0);
    EXPECT_DOUBLE_EQ(m.warpage, 1.0);
    EXPECT_DOUBLE_EQ(m.stretch, 1.0);
    EXPECT_DOUBLE_EQ(m.oddy, 0.0);
    EXPECT_DOUBLE_EQ(m.minimum_angle, 90.0);
    EXPECT_DOUBLE_EQ(m.maximum_angle, 90.0);
    EXPECT_NEAR(m.distortion, 1.0, 1e-12);
    EXPECT_DOUBLE_EQ(m.relative_size_squared, 1.0);
    EXPECT_DOUBLE_EQ(m.shape_and_size, 1.0);
    EXPECT_DOUBLE_EQ(m.shear_and_size, 1.0);
}

QuadPoints transformed(const QuadPoints& p, double scale, const Vec3& shift) {
    QuadPoints q;
    for (int i = 0; i < 4; ++i) {
        // A rotation by 30 degrees about z, then scaling and translation.
        const double c = std::cos(std::numbers::pi / 6);
        const double s = std::sin(std::numbers::pi / 6);
        q[i] = Vec3{c * p[i].x - s * p[i].y, s * p[i].x + c * p[i].y, p[i].z} * scale + shift;
    }
    return q;
}

TEST(QualityQuadProperties, DimensionlessMetricsAreSimilarityInvariant) {
    const QuadPoints trapezoid = {Vec3{0, 0, 0}, Vec3{2, 0, 0}, Vec3{1.5, 1, 0.1}, Vec3{0.3, 0.9, 0}};
    for (double scale : {1e-3, 1.0, 7.5, 1e4}) {
        const QuadPoints q = transformed(trapezoid, scale, Vec3{3, -2, 5});
        EXPECT_NEAR(quad_scaled_jacobian(q), quad_scaled_jacobian(trapezoid), 1e-12) << scale;
        EXPECT_NEAR(quad_shape(q), quad_shape(trapezoid), 1e-12) << scale;
        EXPECT_NEAR(quad_condition(q), quad_condition(trapezoid), 1e-12) << scale;
        EXPECT_NEAR(quad_edge_ratio(q), quad_edge_ratio(trapezoid), 1e-12) << scale;
        EXPECT_NEAR(quad_skew(q), quad_skew(trapezoid), 1e-12) << scale;
        EXPECT_NEAR(quad_minimum_angle(q), quad_minimum_angle(trapezoid), 1e-10) << scale;
        // Area is L^2.
        EXPECT_NEAR(quad_area(q), quad_area(trapezoid) * scale * scale, 1e-12 * scale * scale);
    }
}

TEST(QualityQuadProperties, OrientationAndDegeneracyConventions) {
    // Clockwise order scores like counter-clockwise: the reference normal is the element's own.
    const QuadPoints clockwise = {unit_square[0], unit_square[3], unit_square[2], unit_square[1]};
    EXPECT_DOUBLE_EQ(quad_scaled_jacobian(clockwise), 1.0);
    EXPECT_DOUBLE_EQ(quad_area(clockwise), 1.0);

    // A non-convex (arrowhead) quad has a negative corner and its reflex angle reported > 180.
    const QuadPoints arrow = {Vec3{0, 0, 0}, Vec3{2, 1, 0}, Vec3{0, 2, 0}, Vec3{0.5, 1, 0}};
    EXPECT_LT(quad_scaled_jacobian(arrow), 0.0);
    EXPECT_GT(quad_maximum_angle(arrow), 180.0);
    EXPECT_EQ(quad_condition(arrow), 1e30);
    EXPECT_EQ(quad_shape(arrow), 0.0);

    // All corners coincident: the documented sentinels.
    const QuadPoints point = {Vec3{1, 2, 3}, Vec3{1, 2, 3}, Vec3{1, 2, 3}, Vec3{1, 2, 3}};
    EXPECT_EQ(quad_edge_ratio(point), 1e30);
    EXPECT_EQ(quad_shape(point), 0.0);
    EXPECT_EQ(quad_skew(point), 0.0);
    EXPECT_EQ(quad_taper(point), 1e30);
}

TEST(QualityQuadProperties, CollapsedQuadUsesTriangleMetrics) {
    // Corner 3 == corner 2: a right isosceles triangle 0-1-2.
    const QuadPoints collapsed = {Vec3{0, 0, 0}, Vec3{1, 0, 0}, Vec3{0, 1, 0}, Vec3{0, 1, 0}};
    EXPECT_DOUBLE_EQ(quad_jacobian(collapsed), 1.0);  // twice the triangle area
    EXPECT_NEAR(quad_minimum_angle(collapsed), 45.0, 1e-12);
    EXPECT_NEAR(quad_maximum_angle(collapsed), 90.0, 1e-12);
    // Equilateral reference: 2/sqrt(3) * 1 / (1 * sqrt 2).
    EXPECT_NEAR(quad_scaled_jacobian(collapsed), 2.0 / std::sqrt(3.0) / std::sqrt(2.0), 1e-15);
}

TEST(QualityQuadProperties, RelativeSizeIsSymmetricInTheRatio) {
    const QuadPoints big = transformed(unit_square, 2.0, Vec3{});
    EXPECT_NEAR(quad_relative_size_squared(big, 1.0), 1.0 / 16.0, 1e-15);
    EXPECT_NEAR(quad_relative_size_squared(unit_square, 4.0), 1.0 / 16.0, 1e-15);
    EXPECT_EQ(quad_relative_size_squared(unit_square, 0.0), 0.0);
    EXPECT_EQ(quad_relative_size_squared(unit_square, -1.0), 0.0);
}

}  // namespace
}  // namespace hexsheet
