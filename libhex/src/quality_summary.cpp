#include "hexsheet/hex/quality_summary.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace hexsheet {

std::optional<AcceptableRange> hex_acceptable_range(std::string_view metric) {
    constexpr double inf = std::numeric_limits<double>::infinity();
    struct Row { std::string_view name; double low, high; };
    // Verdict User Manual (2007), the acceptable column of each hex metric's table.
    static constexpr Row rows[] = {
        {"volume", 0, inf}, {"jacobian", 0, inf}, {"scaled_jacobian", 0.5, 1}, {"condition", 1, 3},
        {"shape", 0.3, 1}, {"shear", 0.3, 1}, {"max_edge_ratio", 1, 1.3}, {"max_aspect_frobenius", 1, 3},
        {"med_aspect_frobenius", 1, 3}, {"oddy", 0, 0.5}, {"skew", 0, 0.5}, {"taper", 0, 0.5},
        {"stretch", 0.25, 1}, {"diagonal", 0.65, 1}, {"distortion", 0.5, 1}, {"relative_size_squared", 0.5, 1},
        {"shape_and_size", 0.2, 1}, {"shear_and_size", 0.2, 1},
    };
    for (const Row& r : rows)
        if (r.name == metric) return AcceptableRange{r.low, r.high};
    return std::nullopt;
}

double mean_cell_volume(const HexMesh& mesh) {
    double sum = 0;
    std::size_t n = 0;
    for (Cell c : mesh.cells()) { sum += hex_volume(mesh.cell_points(c)); ++n; }
    return n ? sum / static_cast<double>(n) : 0.0;
}

double mean_edge_length(const HexMesh& mesh) {
    double sum = 0.0;
    std::size_t n = 0;
    for (Edge e : mesh.edges()) {
        const auto& ends = mesh.edge_vertices(e);
        sum += length(mesh.position(ends[1]) - mesh.position(ends[0]));
        ++n;
    }
    return n == 0 ? 0.0 : sum / static_cast<double>(n);
}

std::vector<HexMetrics> cell_metrics(const HexMesh& mesh) {
    const double average = mean_cell_volume(mesh);
    std::vector<HexMetrics> out;
    out.reserve(mesh.cell_count());
    for (Cell c : mesh.cells()) out.push_back(hex_metrics(mesh.cell_points(c), average));
    return out;
}

std::vector<HexMetrics> cell_metrics(std::span<const Vec3> points, std::span<const std::array<std::int32_t, 8>> hexes, double* mean_volume) {
    auto corners = [&](const std::array<std::int32_t, 8>& h) {
        HexPoints p;
        for (int i = 0; i < 8; ++i) {
            if (h[i] < 0 || static_cast<std::size_t>(h[i]) >= points.size())
                throw std::invalid_argument("cell_metrics: point index " + std::to_string(h[i]) + " out of range");
            p[i] = points[static_cast<std::size_t>(h[i])];
        }
        return p;
    };
    double sum = 0;
    for (const auto& h : hexes) sum += hex_volume(corners(h));
    const double average = hexes.empty() ? 0.0 : sum / static_cast<double>(hexes.size());
    if (mean_volume) *mean_volume = average;
    std::vector<HexMetrics> out;
    out.reserve(hexes.size());
    for (const auto& h : hexes) out.push_back(hex_metrics(corners(h), average));
    return out;
}

namespace {
/// Inside the range, allowing round-off at its ends: a perfect cube's scaled Jacobian is
/// 1 + 1 ulp and its condition 1 - 1 ulp in Verdict's arithmetic, and both are acceptable.
bool in_range(double v, const AcceptableRange& r) {
    auto slack = [](double bound) { return std::isfinite(bound) ? 1e-12 * std::max(1.0, std::abs(bound)) : 0.0; };
    return v >= r.low - slack(r.low) && v <= r.high + slack(r.high);
}
}  // namespace

const MetricSummary* QualitySummary::find(std::string_view name) const {
    for (const auto& m : metrics) if (m.name == name) return &m;
    return nullptr;
}

QualitySummary summarize_quality(const std::vector<HexMetrics>& metrics, double mean_volume, std::size_t bins) {
    QualitySummary s;
    s.cells = metrics.size();
    s.mean_volume = mean_volume;
    constexpr std::size_t count = hex_metric_names.size();
    constexpr double sentinel = 1e30;
    s.metrics.resize(count);
    std::array<double, count> sums{};
    for (std::size_t k = 0; k < count; ++k) {
        MetricSummary& ms = s.metrics[k];
        ms.name = hex_metric_names[k];
        ms.acceptable = hex_acceptable_range(ms.name);
        ms.min = std::numeric_limits<double>::infinity();
        ms.max = -std::numeric_limits<double>::infinity();
    }
    // Two passes over the cells (statistics, then histograms), each visiting a cell's metrics
    // together: the per-cell records are read in order, which matters at millions of cells.
    for (const HexMetrics& m : metrics) {
        s.inverted += m.jacobian <= 0 ? 1 : 0;
        for (std::size_t k = 0; k < count; ++k) {
            MetricSummary& ms = s.metrics[k];
            const double v = hex_metric_value(m, k);
            if (std::isnan(v)) { ++ms.nans; continue; }
            if (std::abs(v) >= sentinel) { ++ms.sentinels; continue; }  // Verdict's "undefined", never acceptable
            if (ms.acceptable && in_range(v, *ms.acceptable)) ++ms.in_acceptable;
            ++ms.finite;
            sums[k] += v;
            ms.min = std::min(ms.min, v);
            ms.max = std::max(ms.max, v);
        }
    }
    std::array<double, count> widths{};
    for (std::size_t k = 0; k < count; ++k) {
        MetricSummary& ms = s.metrics[k];
        if (ms.finite == 0) {
            ms.min = ms.max = ms.mean = std::numeric_limits<double>::quiet_NaN();
            continue;
        }
        ms.mean = sums[k] / static_cast<double>(ms.finite);
        if (bins > 0) ms.histogram.assign(bins, 0);
        // Values that differ by round-off only (a perfect grid's 1 and 1 + 1 ulp) share one bin.
        const double scale = std::max({std::abs(ms.min), std::abs(ms.max), 1e-300});
        widths[k] = ms.max - ms.min > 1e-12 * scale ? (ms.max - ms.min) / static_cast<double>(bins) : 0.0;
    }
    if (bins > 0) {
        for (const HexMetrics& m : metrics)
            for (std::size_t k = 0; k < count; ++k) {
                MetricSummary& ms = s.metrics[k];
                const double v = hex_metric_value(m, k);
                if (ms.histogram.empty() || std::isnan(v) || std::abs(v) >= sentinel) continue;
                std::size_t b = widths[k] > 0 ? static_cast<std::size_t>((v - ms.min) / widths[k]) : 0;
                ms.histogram[std::min(b, bins - 1)]++;
            }
    }
    return s;
}

QualitySummary summarize_quality(const HexMesh& mesh, std::size_t bins) {
    // cell_metrics computes the mean volume; taking it from the metrics avoids a second pass.
    std::vector<HexMetrics> metrics = cell_metrics(mesh);
    double sum = 0;
    for (const HexMetrics& m : metrics) sum += m.volume;
    return summarize_quality(metrics, metrics.empty() ? 0.0 : sum / static_cast<double>(metrics.size()), bins);
}

}  // namespace hexsheet
