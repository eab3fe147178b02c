// Whole-mesh quality: every hex metric per cell, and per-metric summaries (min / max / mean,
// histogram, share inside Verdict's acceptable range, inverted count).
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "hexsheet/hex/mesh.h"
#include "hexsheet/hex/quality_hex.h"

namespace hexsheet {

/// Verdict's acceptable range for a hex metric (Verdict User Manual 2007, tests/data/verdict/ranges.md),
/// or nullopt where the manual gives none (edge_ratio, nodal_jacobian_ratio, equiangle_skew,
/// dimension, timestep).
struct AcceptableRange {
    double low;
    double high;
};
std::optional<AcceptableRange> hex_acceptable_range(std::string_view metric);

/// The mean signed volume of the live cells (Verdict's `hex_volume`), the average that the size
/// metrics (relative_size_squared, shape_and_size, shear_and_size) compare against.
double mean_cell_volume(const HexMesh& mesh);

/// The mean length of the live edges (0 for a mesh without edges): the mesh's length scale.
double mean_edge_length(const HexMesh& mesh);

/// All hex metrics of every live cell, in cell order, size metrics against mean_cell_volume.
std::vector<HexMetrics> cell_metrics(const HexMesh& mesh);

/// The same for raw arrays (hexes as 8 indices into points, VTK order), which need not form a
/// valid mesh: collapsed and inverted hexes are evaluated like any other. Indices must be in range
/// (std::invalid_argument otherwise). `mean_volume` receives the average used for the size metrics.
std::vector<HexMetrics> cell_metrics(std::span<const Vec3> points, std::span<const std::array<std::int32_t, 8>> hexes,
                                     double* mean_volume = nullptr);

struct MetricSummary {
    std::string_view name;
    double min = 0, max = 0, mean = 0;  ///< over finite values other than Verdict's ±1e30 sentinels
    std::size_t finite = 0;             ///< values counted in min / max / mean
    std::size_t sentinels = 0;          ///< values equal to ±1e30
    std::size_t nans = 0;
    std::optional<AcceptableRange> acceptable;
    std::size_t in_acceptable = 0;      ///< values inside the acceptable range (if there is one), ends within 1e-12 relative
    /// `bins` equal bins over [min, max] of the finite values (all in the first bin when min and
    /// max differ by round-off only); empty if there are none.
    std::vector<std::size_t> histogram;
};

struct QualitySummary {
    std::size_t cells = 0;
    /// Cells whose Jacobian determinant is <= 0 at a corner or the centre (Verdict's hex_jacobian <= 0).
    std::size_t inverted = 0;
    double mean_volume = 0;
    std::vector<MetricSummary> metrics;  ///< in hex_metric_names order
    const MetricSummary* find(std::string_view name) const;
};

/// Summarises precomputed per-cell metrics. Cost: linear.
QualitySummary summarize_quality(const std::vector<HexMetrics>& metrics, double mean_volume, std::size_t bins = 10);
/// cell_metrics + summarize_quality.
QualitySummary summarize_quality(const HexMesh& mesh, std::size_t bins = 10);

}  // namespace hexsheet
