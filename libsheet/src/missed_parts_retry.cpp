// surface_to_hex: the pipeline, run a second time on a grid refined where the first run's
// uniform grid missed parts of the surface (a tail thinner than a cell) or left hexes inverted (a
// wall about a cell thick), keeping the better mesh.
#include <algorithm>
#include <chrono>
#include <string>
#include <utility>
#include <vector>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include "hexsheet/hex/quality_hex.h"
#include "hexsheet/sheet/surface_to_hex.h"
#include "stage_clock.h"
#include "surface_to_hex_once.h"

namespace hexsheet {

namespace {
// Issue 5: a minimum scaled Jacobian below this fails a mesh.
constexpr double acceptable_minimum = 0.3;
}  // namespace

bool missed_retry_is_better(const SurfaceToHexReport& uniform, const SurfaceToHexReport& refined, double acceptable) {
    if (refined.quality.inverted != uniform.quality.inverted) return refined.quality.inverted < uniform.quality.inverted;
    const double floor = std::min(uniform.quality.min_scaled_jacobian, acceptable);
    if (refined.fidelity.hausdorff < uniform.fidelity.hausdorff && refined.quality.min_scaled_jacobian >= floor) return true;
    // Nearly as close, and acceptable where the uniform mesh is not.
    return uniform.quality.min_scaled_jacobian < acceptable && refined.quality.min_scaled_jacobian >= acceptable &&
           refined.fidelity.hausdorff <= 1.05 * uniform.fidelity.hausdorff;
}

Result<SurfaceToHexResult> surface_to_hex(const TriangleSurface& surface, const SurfaceToHexOptions& options) {
    const bool uniform = !options.background && options.keep == KeepSides::inside && options.refine_thin <= 0.0 && options.refine_missed <= 0.0 &&
                         options.refine_at.empty();
    SurfaceToHexOptions first_options = options;
    if (!uniform) first_options.retry_missed = 0.0;
    std::vector<Vec3> refine_at;  // the cells to refine around for the parts the first solid misses
    auto first = detail::surface_to_hex_once(surface, first_options, &refine_at);
    if (!first || !uniform || options.retry_missed <= 0.0) return first;
    // Where else the uniform grid failed: the hexes its optimised mesh left inverted, by their
    // centres (a mesh not optimised is tangled by design).
    std::size_t inverted = 0;
    for (Cell c : first->mesh.cells())
        if (const auto p = first->mesh.cell_points(c); options.optimize && hex_scaled_jacobian(p) <= 0.0) {
            Vec3 centre{0.0, 0.0, 0.0};
            for (const Vec3& x : p) centre += x / 8.0;
            refine_at.push_back(centre);
            ++inverted;
        }
    const std::size_t missed = first->report.missed_triangles;
    if (missed == 0 && inverted == 0) return first;

    const std::string cells = std::to_string(options.retry_missed);
    std::string what;
    if (missed > 0) what = std::to_string(missed) + " triangles lay more than " + cells + " cells from every cell of the uniform grid's solid";
    if (inverted > 0) what += (what.empty() ? "the uniform grid's mesh had " : " and its mesh had ") + std::to_string(inverted) + " hexes inverted";
    if (options.progress) options.progress("retry: " + what + ": meshing again with the grid refined around them");
#if defined(__GLIBC__)
    // The first run's freed memory goes back to the system before the second run's peak: else the
    // process's peak counts it twice.
    malloc_trim(0);
#endif
    const detail::StageClock clock("refined retry");
    SurfaceToHexOptions again = options;
    again.refine_missed = options.retry_missed;
    again.refine_at = std::move(refine_at);
    again.retry_missed = 0.0;
    // One time limit for the optimisation of both runs: the second gets what the first left.
    const double limit = options.optimizer.time_limit_seconds;
    if (limit > 0.0) {
        const double left = limit - (first->report.optimizer ? first->report.optimizer->total_seconds : 0.0);
        if (left <= 0.0) {
            first->report.notes.push_back(what + "; the optimiser's time limit was spent, so the grid was not refined around them");
            return first;
        }
        again.optimizer.time_limit_seconds = left;
    }
    auto second = detail::surface_to_hex_once(surface, again);
    if (!second) {
        first->report.notes.push_back(what + "; meshing again with the grid refined around them failed (" + second.error().message +
                                      "): the uniform grid's mesh is kept");
        first->report.stages.push_back(clock.finish("failed"));
        first->report.total_seconds += first->report.stages.back().seconds;
        first->report.peak_rss_bytes = std::max(first->report.peak_rss_bytes, first->report.stages.back().peak_rss_bytes);
        return first;
    }
    const bool keep_refined = missed_retry_is_better(first->report, second->report, acceptable_minimum);
    SurfaceToHexResult& kept = keep_refined ? *second : *first;
    const SurfaceToHexReport& other = keep_refined ? first->report : second->report;
    auto summary = [](const SurfaceToHexReport& r) {
        return std::to_string(r.quality.inverted) + " inverted, min scaled Jacobian " + std::to_string(r.quality.min_scaled_jacobian) +
               ", Hausdorff " + std::to_string(100.0 * r.fidelity.hausdorff_relative()) + " % of the diagonal";
    };
    kept.report.missed_triangles = missed;
    kept.report.notes.push_back(what + ": the grid refined around them gave " + summary(second->report) + "; the uniform grid " +
                                summary(first->report) + ": the " + (keep_refined ? "refined" : "uniform") + " grid's mesh is kept");
    // The other run's time, as a stage of its own, so the stages still add up to the total.
    StageReport stage = clock.finish(std::string("the ") + (keep_refined ? "uniform" : "refined") + " grid's run, not kept");
    stage.seconds = other.total_seconds;
    kept.report.stages.push_back(std::move(stage));
    kept.report.total_seconds += other.total_seconds;
    kept.report.peak_rss_bytes = std::max(kept.report.peak_rss_bytes, other.peak_rss_bytes);
    if (options.progress) options.progress(std::string("retry: the ") + (keep_refined ? "refined" : "uniform") + " grid's mesh is kept");
    return std::move(kept);
}

}  // namespace hexsheet
