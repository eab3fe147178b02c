#include "hexsheet/opt/hex_quality_measures.h"

#include <oneapi/tbb/blocked_range.h>
#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/parallel_reduce.h>

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <string>

#include "hexsheet/hex/quality_hex.h"

namespace hexsheet {
namespace {

// Unusable: a non-positive (or NaN) Jacobian, or a hex so degenerate (an edge of almost zero
// length) that Verdict's scaled Jacobian returns its 1e30 sentinel instead of a value in [-1, 1].
bool unusable(const HexPoints& p, double scaled_jacobian) { return !(hex_jacobian(p) > 0.0) || !(scaled_jacobian <= 1.0 + 1e-9); }

// Partial sums over a range of cells. Min and max start at the identities so that empty ranges
// join cleanly; the caller maps "no cells" to zeros.
struct Accumulator {
    std::size_t cells = 0;
    std::size_t inverted = 0;
    double min_scaled_jacobian = std::numeric_limits<double>::infinity();
    double sum_scaled_jacobian = 0.0;
    double max_condition = -std::numeric_limits<double>::infinity();
    double sum_condition = 0.0;

    void add(const HexPoints& p) {
        ++cells;
        double scaled_jacobian = hex_scaled_jacobian(p);
        if (unusable(p, scaled_jacobian)) ++inverted;
        // A degenerate hex counts as 0 (its limit), not Verdict's 1e30, in the min and the mean.
        if (!(scaled_jacobian <= 1.0 + 1e-9)) scaled_jacobian = 0.0;
        min_scaled_jacobian = std::min(min_scaled_jacobian, scaled_jacobian);
        sum_scaled_jacobian += scaled_jacobian;
        const double condition = hex_condition(p);
        max_condition = std::max(max_condition, condition);
        sum_condition += condition;
    }
    void join(const Accumulator& o) {
        cells += o.cells;
        inverted += o.inverted;
        min_scaled_jacobian = std::min(min_scaled_jacobian, o.min_scaled_jacobian);
        sum_scaled_jacobian += o.sum_scaled_jacobian;
        max_condition = std::max(max_condition, o.max_condition);
        sum_condition += o.sum_condition;
    }
};

// Cells per task: a hex costs well under a microsecond, so smaller chunks would cost more in
// scheduling than they gain.
constexpr std::size_t grain = 1024;

// The deterministic reduce splits and joins the same way on every run, so the means do not
// change in the last bits with the thread count or timing.
template <typename CellAt>
HexQualityMeasures reduce(const HexMesh& mesh, std::size_t n, CellAt cell_at) {
    const Accumulator total = tbb::parallel_deterministic_reduce(
        tbb::blocked_range<std::size_t>(0, n, grain), Accumulator{},
        [&](const tbb::blocked_range<std::size_t>& range, Accumulator acc) {
            for (std::size_t i = range.begin(); i != range.end(); ++i) {
                const Cell c = cell_at(i);
                if (c.is_valid()) acc.add(mesh.cell_points(c));
            }
            return acc;
        },
        [](Accumulator a, const Accumulator& b) {
            a.join(b);
            return a;
        });
    HexQualityMeasures m;
    if (total.cells == 0) return m;
    m.cells = total.cells;
    m.inverted = total.inverted;
    m.min_scaled_jacobian = total.min_scaled_jacobian;
    m.mean_scaled_jacobian = total.sum_scaled_jacobian / static_cast<double>(total.cells);
    m.max_condition = total.max_condition;
    m.mean_condition = total.sum_condition / static_cast<double>(total.cells);
    return m;
}

}  // namespace

HexQualityMeasures measure_hex_quality(const HexMesh& mesh) {
    return reduce(mesh, mesh.cell_slots(), [&](std::size_t i) {
        const Cell c(static_cast<std::int32_t>(i));
        return mesh.is_deleted(c) ? Cell() : c;
    });
}

HexQualityMeasures measure_hex_quality(const HexMesh& mesh, std::span<const Cell> cells) {
    // Checked before the parallel loop, so that a bad handle throws here and not from a task.
    for (Cell c : cells) mesh.require(c);
    return reduce(mesh, cells.size(), [&](std::size_t i) { return cells[i]; });
}

std::vector<Cell> inverted_cells(const HexMesh& mesh) {
    std::vector<std::uint8_t> inverted(mesh.cell_slots(), 0);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, mesh.cell_slots(), grain), [&](const tbb::blocked_range<std::size_t>& range) {
        for (std::size_t i = range.begin(); i != range.end(); ++i) {
            const Cell c(static_cast<std::int32_t>(i));
            if (mesh.is_deleted(c)) continue;
            const HexPoints p = mesh.cell_points(c);
            if (unusable(p, hex_scaled_jacobian(p))) inverted[i] = 1;
        }
    });
    std::vector<Cell> out;
    for (std::size_t i = 0; i < inverted.size(); ++i)
        if (inverted[i]) out.push_back(Cell(static_cast<std::int32_t>(i)));
    return out;
}

}  // namespace hexsheet
