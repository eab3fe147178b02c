// Tests of the whole-mesh quality summaries (libhex/src/quality_summary.cpp).
#include <gtest/gtest.h>

#include <cmath>

#include "hexsheet/hex/grid.h"
#include "hexsheet/hex/quality_summary.h"

namespace hexsheet {
namespace {

TEST(QualitySummary, CubeAndMirroredCube) {
    // Raw cells need not form a valid mesh: a unit cube and its mirror image, sharing points.
    std::vector<Vec3> points{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
    std::vector<std::array<std::int32_t, 8>> hexes{{0, 1, 2, 3, 4, 5, 6, 7}, {0, 3, 2, 1, 4, 7, 6, 5}};
    double mean = 0;
    auto metrics = cell_metrics(points, hexes, &mean);
    ASSERT_EQ(metrics.size(), 2u);
    EXPECT_NEAR(mean, 0.0, 1e-15);  // +1 and -1
    QualitySummary s = summarize_quality(metrics, mean, 4);
    EXPECT_EQ(s.cells, 2u);
    EXPECT_EQ(s.inverted, 1u);
    const MetricSummary* sj = s.find("scaled_jacobian");
    ASSERT_NE(sj, nullptr);
    EXPECT_DOUBLE_EQ(sj->min, -1.0);
    EXPECT_DOUBLE_EQ(sj->max, 1.0);
    EXPECT_NEAR(sj->mean, 0.0, 1e-15);
    ASSERT_EQ(sj->histogram.size(), 4u);
    EXPECT_EQ(sj->histogram.front(), 1u);
    EXPECT_EQ(sj->histogram.back(), 1u);
    ASSERT_TRUE(sj->acceptable.has_value());
    EXPECT_EQ(sj->in_acceptable, 1u);
    // Condition is Verdict's 1e30 sentinel for the inverted cube: counted apart, not in the mean.
    const MetricSummary* condition = s.find("condition");
    EXPECT_EQ(condition->sentinels, 1u);
    EXPECT_EQ(condition->finite, 1u);
    EXPECT_NEAR(condition->mean, 1.0, 1e-12);
    EXPECT_FALSE(s.find("edge_ratio")->acceptable.has_value());
    EXPECT_EQ(s.find("nonexistent"), nullptr);
    EXPECT_THROW(cell_metrics(points, std::vector<std::array<std::int32_t, 8>>{{0, 1, 2, 3, 4, 5, 6, 99}}), std::invalid_argument);
}

TEST(QualitySummary, GridOfBoxesIsPerfectAndSizeMetricsUseTheMeanVolume) {
    HexMesh mesh = make_grid(3, 2, 2, {0.1, -0.3, 0.7}, {3.1, 3.7, 1.7});  // 12 boxes of 1 x 2 x 0.5, off the origin
    EXPECT_NEAR(mean_cell_volume(mesh), 1.0, 1e-12);
    QualitySummary s = summarize_quality(mesh);
    EXPECT_EQ(s.inverted, 0u);
    EXPECT_NEAR(s.find("scaled_jacobian")->min, 1.0, 1e-12);
    EXPECT_NEAR(s.find("volume")->mean, 1.0, 1e-12);
    EXPECT_NEAR(s.find("relative_size_squared")->min, 1.0, 1e-12);  // every cell has the mean volume
    EXPECT_EQ(s.find("scaled_jacobian")->in_acceptable, 12u);
    std::size_t total = 0;
    for (auto n : s.find("scaled_jacobian")->histogram) total += n;
    EXPECT_EQ(total, 12u);
}

TEST(QualitySummary, RoundOffAtTheEndsOfARangeIsStillAcceptable) {
    // The README's example grid: Verdict's arithmetic gives 1 + 1 ulp (scaled Jacobian) and
    // 1 - 1 ulp (condition) for many of these perfect cubes; all must count as acceptable.
    HexMesh mesh = make_grid(20, 20, 20, {-1, -1, -1}, {1, 1, 1});
    QualitySummary s = summarize_quality(mesh);
    const MetricSummary* sj = s.find("scaled_jacobian");
    EXPECT_GT(sj->max, 1.0);  // the round-off this test is about is really there
    EXPECT_EQ(sj->in_acceptable, 8000u);
    EXPECT_LT(s.find("condition")->min, 1.0);
    EXPECT_EQ(s.find("condition")->in_acceptable, 8000u);
    EXPECT_EQ(sj->histogram.front(), 8000u);  // a round-off spread is one bin
}

}  // namespace
}  // namespace hexsheet

namespace hexsheet {
namespace {

TEST(MeanEdgeLength, CountsEveryEdgeOnce) {
    EXPECT_EQ(mean_edge_length(HexMesh{}), 0.0);
    EXPECT_DOUBLE_EQ(mean_edge_length(make_grid(2, 1, 1, {0, 0, 0}, {2, 1, 1})), 1.0);
    // 2 x 1 x 1 cells of 2 x 1 x 1: 8 edges of length 2 along x, 6 along y and 6 along z of 1.
    EXPECT_DOUBLE_EQ(mean_edge_length(make_grid(2, 1, 1, {0, 0, 0}, {4, 1, 1})), (8 * 2.0 + 12 * 1.0) / 20.0);
}

}  // namespace
}  // namespace hexsheet
