// The distribution of the scaled Jacobians of a hex mesh as an SVG picture, the way Shepherd &
// Johnson's figures show mesh quality: one bar of element counts per scaled-Jacobian bin over
// [-1, 1] (or from the minimum), a log or linear count axis, and the figures a reader looks for
// written underneath. Self-contained (no hexsheet library), so tests/tools can compile it directly.
#pragma once

#include <span>
#include <string>

namespace hexsheet::cli {

struct HistogramOptions {
    /// Shown above the plot and as the SVG <title>; "Scaled Jacobian" when empty. Any text: it is
    /// escaped, and bytes that XML cannot carry (control characters, invalid UTF-8) become '?'.
    std::string title;
    /// Equal bins over [lo, hi]; in [1, 10000].
    int bins = 40;
    /// Log count axis: bar heights follow log10(1 + count), so a single element still shows and an
    /// empty bin stays at the baseline; ticks at 0, 1, 10, 100, ... Linear otherwise.
    bool log_counts = true;
    /// The value axis. `lo` NaN means "from the minimum value" (hi - 1 when no value lies below
    /// hi). hi must be finite and greater than lo.
    double lo = -1.0, hi = 1.0;
};

/// SVG 1.1 text (a standalone document with xmlns and viewBox) of the histogram of `values`, the
/// scaled Jacobians of the cells of a mesh.
///
/// Bins are [lo + i w, lo + (i + 1) w), the last one closed at hi; values within 1e-9 (hi - lo)
/// beyond an end count in the end bin. What is not drawn is counted and written as a note:
/// non-finite values (NaN, ±inf); degenerate cells, whose value is above 1 (Verdict's 1e30 sentinel;
/// values up to 1 + 1e-9 are round-off and count as 1); other values outside [lo, hi].
/// Written as text: the count n (every value), the minimum and mean (over finite values that are
/// not degenerate), and the shares of all n below 0.2, below 0.3 and inside Verdict's acceptable
/// range [0.5, 1]. Each bar is a <rect class="bar ..."> with a <title> tooltip giving its bin and
/// count. Cost: linear in values.size() plus bins.
/// @param[in] values   scaled Jacobians, one per cell, in any order
/// @param[in] options  title, bins, axis
/// @throws std::invalid_argument when bins is outside [1, 10000], or hi is not finite, or lo is
///         infinite or not below hi
std::string scaled_jacobian_histogram_svg(std::span<const double> values, const HistogramOptions& options = {});

}  // namespace hexsheet::cli
