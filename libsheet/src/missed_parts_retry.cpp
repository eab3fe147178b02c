// surface_to_hex: the pipeline, run a second time on a grid refined where the first run's
// uniform grid missed parts of the surface (a tail thinner than a cell), its optimised mesh fell
// short of the surface (a horn's tip that receded) or left hexes inverted (a wall about a cell
// thick), and a third time where that refined mesh is poor, keeping the best mesh;
// and once more without the wall hexes where they were kept against the topology rule.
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

/// The centres of the hexes of `mesh` whose scaled Jacobian is at most `at_most`.
std::vector<Vec3> centres_of_hexes_below(const HexMesh& mesh, double at_most) {
    std::vector<Vec3> centres;
    for (Cell c : mesh.cells())
        if (const auto p = mesh.cell_points(c); hex_scaled_jacobian(p) <= at_most) {
            Vec3 centre{0.0, 0.0, 0.0};
            for (const Vec3& x : p) centre += x / 8.0;
            centres.push_back(centre);
        }
    return centres;
}

std::string summary(const SurfaceToHexReport& r) {
    return std::to_string(r.quality.inverted) + " inverted, min scaled Jacobian " + std::to_string(r.quality.min_scaled_jacobian) + ", Hausdorff " +
           std::to_string(100.0 * r.fidelity.hausdorff_relative()) + " % of the diagonal";
}
}  // namespace

bool missed_retry_is_better(const SurfaceToHexReport& uniform, const SurfaceToHexReport& refined, double acceptable) {
    if (refined.quality.inverted != uniform.quality.inverted) return refined.quality.inverted < uniform.quality.inverted;
    const double floor = std::min(uniform.quality.min_scaled_jacobian, acceptable);
    if (refined.fidelity.hausdorff < uniform.fidelity.hausdorff && refined.quality.min_scaled_jacobian >= floor) return true;
    // Nearly as close, and acceptable where the uniform mesh is not.
    return uniform.quality.min_scaled_jacobian < acceptable && refined.quality.min_scaled_jacobian >= acceptable &&
           refined.fidelity.hausdorff <= 1.05 * uniform.fidelity.hausdorff;
}

namespace {
// surface_to_hex without the second try of the wall fill; the refined runs fill walls as
// `refined_fill_walls` says. `optimizer_seconds` gets the optimiser's time in all the runs.
Result<SurfaceToHexResult> mesh_with_retry(const TriangleSurface& surface, const SurfaceToHexOptions& options, double refined_fill_walls,
                                           double& optimizer_seconds) {
    const bool uniform = !options.background && options.keep == KeepSides::inside && options.refine_thin <= 0.0 && options.refine_missed <= 0.0 &&
                         options.refine_at.empty();
    SurfaceToHexOptions first_options = options;
    if (!uniform) first_options.retry_missed = 0.0;
    std::vector<Vec3> refine_at;  // the cells to refine around for the parts the first solid misses
    auto first = detail::surface_to_hex_once(surface, first_options, &refine_at);
    optimizer_seconds = first && first->report.optimizer ? first->report.optimizer->total_seconds : 0.0;
    if (!first || !uniform || options.retry_missed <= 0.0) return first;
    // Where else the uniform grid failed: the hexes its optimised mesh left inverted, by their
    // centres (a mesh not optimised is tangled by design).
    const std::vector<Vec3> inverted_at = options.optimize ? centres_of_hexes_below(first->mesh, 0.0) : std::vector<Vec3>{};
    const std::size_t inverted = inverted_at.size();
    refine_at.insert(refine_at.end(), inverted_at.begin(), inverted_at.end());
    const std::size_t missed = first->report.missed_triangles;
    const std::size_t short_points = first->report.short_points;
    if (missed == 0 && short_points == 0 && inverted == 0) return first;

    const std::string cells = std::to_string(options.retry_missed);
    std::vector<std::string> parts;
    if (missed > 0) parts.push_back(std::to_string(missed) + " triangles lay more than " + cells + " cells from every cell of the uniform grid's solid");
    if (short_points > 0)
        parts.push_back(std::to_string(short_points) + " points of the surface lay more than " + cells + " cells outside the uniform grid's optimised mesh");
    if (inverted > 0) parts.push_back((parts.empty() ? "the uniform grid's mesh had " : "its mesh had ") + std::to_string(inverted) + " hexes inverted");
    std::string what;
    for (std::size_t i = 0; i < parts.size(); ++i) what += (i == 0 ? "" : i + 1 == parts.size() ? " and " : ", ") + parts[i];
    if (options.progress) options.progress("retry: " + what + ": meshing again with the grid refined around them");
    SurfaceToHexOptions again = options;
    again.refine_missed = options.retry_missed;
    again.refine_at = std::move(refine_at);
    again.retry_missed = 0.0;
    again.fill_walls = refined_fill_walls;
    // One time limit for the optimisation of all the runs: each gets what the ones before left.
    const double limit = options.optimizer.time_limit_seconds;
    double spent = first->report.optimizer ? first->report.optimizer->total_seconds : 0.0;
    SurfaceToHexResult kept = std::move(*first);
    const std::string uniform_summary = summary(kept.report);
    const bool uniform_acceptable = kept.report.quality.inverted == 0 && kept.report.quality.min_scaled_jacobian >= acceptable_minimum;
    std::string kept_name = "uniform";
    std::string tried;          // what each refined run gave, for the note
    std::vector<StageReport> not_kept;  // the time of each run not kept, as a stage of its own
    std::size_t poor = 0;  // the hexes at or below the acceptable minimum the third run refines around
    // Two refined runs at most. The refined grid is coarser, to keep the hex count, so a part the
    // uniform grid held well can be held too thinly on it (camel's snout at 30k, min 0.210): where
    // the uniform mesh was acceptable and the refined one is not, a third run refines around the
    // refined mesh's hexes at or below the acceptable minimum too.
    for (int round = 1; round <= 2; ++round) {
        const std::string how = round == 1 ? "around them"
                                           : "again around the " + std::to_string(poor) + " hexes of that mesh at or below " +
                                                 std::to_string(acceptable_minimum);
        if (limit > 0.0 && limit - spent <= 0.0) {
            tried += (tried.empty() ? "" : "; ") + std::string("the optimiser's time limit was spent, so the grid was not refined ") + how;
            break;
        }
        if (limit > 0.0) again.optimizer.time_limit_seconds = limit - spent;
        if (round == 2 && options.progress)
            options.progress("retry: the refined grid's mesh has " + std::to_string(poor) + " hexes at or below " + std::to_string(acceptable_minimum) +
                             ": meshing again with the grid refined around them too");
#if defined(__GLIBC__)
        // The freed memory of the run before goes back to the system before this run's peak: else
        // the process's peak counts it twice.
        malloc_trim(0);
#endif
        const detail::StageClock run_clock("refined retry");
        auto next = detail::surface_to_hex_once(surface, again);
        if (!next) {
            tried += (tried.empty() ? "" : "; ") + std::string("meshing with the grid refined ") + how + " failed (" + next.error().message + ")";
            not_kept.push_back(run_clock.finish("failed"));
            break;
        }
        spent += next->report.optimizer ? next->report.optimizer->total_seconds : 0.0;
        tried += (tried.empty() ? "" : "; ") + std::string(round == 1 ? "the grid refined " : "refined ") + how + " gave " + summary(next->report);
        const bool better = missed_retry_is_better(kept.report, next->report, acceptable_minimum);
        const std::string next_name = round == 1 ? "refined" : "twice refined";
        SurfaceToHexResult& loser = better ? kept : *next;
        StageReport stage = run_clock.finish("the " + (better ? kept_name : next_name) + " grid's run, not kept");
        stage.seconds = loser.report.total_seconds;
        stage.peak_rss_bytes = std::max(stage.peak_rss_bytes, loser.report.peak_rss_bytes);
        not_kept.push_back(std::move(stage));
        // Only where the uniform mesh was acceptable: below 0.3 already (at a sharp edge of a CAD
        // model), refining around the poor hexes did not lift them (rotor_small, boeing at 30k).
        std::vector<Vec3> poor_at;
        if (round == 1 && uniform_acceptable && !better && options.optimize) poor_at = centres_of_hexes_below(next->mesh, acceptable_minimum);
        if (better) {
            kept = std::move(*next);
            kept_name = next_name;
        }
        if (poor_at.empty()) break;
        poor = poor_at.size();
        again.refine_at.insert(again.refine_at.end(), poor_at.begin(), poor_at.end());
    }
    kept.report.missed_triangles = missed;
    kept.report.short_points = short_points;
    kept.report.notes.push_back(what + ": " + tried + "; the uniform grid " + uniform_summary + ": the " + kept_name + " grid's mesh is kept");
    for (StageReport& stage : not_kept) {
        kept.report.total_seconds += stage.seconds;
        kept.report.peak_rss_bytes = std::max(kept.report.peak_rss_bytes, stage.peak_rss_bytes);
        kept.report.stages.push_back(std::move(stage));
    }
    if (options.progress) options.progress("retry: the " + kept_name + " grid's mesh is kept");
    optimizer_seconds = spent;
    return kept;
}
}  // namespace

bool walls_mesh_is_better(const SurfaceToHexReport& with, const SurfaceToHexReport& without, double acceptable) {
    if (with.quality.inverted != without.quality.inverted) return with.quality.inverted < without.quality.inverted;
    return with.fidelity.hausdorff <= 0.8 * without.fidelity.hausdorff && missed_retry_is_better(without, with, acceptable);
}

Result<SurfaceToHexResult> surface_to_hex(const TriangleSurface& surface, const SurfaceToHexOptions& options) {
    double spent = 0.0;  // the optimiser's seconds, for its one time limit
    auto walled = mesh_with_retry(surface, options, options.fill_walls, spent);
    if (!walled || !walled->report.walls_against_topology) return walled;
    // The wall hexes were kept for the parts they hold, though the solid's topology is farther
    // from the surface's with them: which error weighs more shows only after the optimisation
    // (boeing's ribs at 30k: 2.81 % with them, 4.61 % without; man: 1.74 % with, 1.64 % without).
    if (options.progress) options.progress("walls: kept against the topology: meshing again with them left out, to keep the better mesh");
    SurfaceToHexOptions plain = options;
    plain.fill_walls = 0.0;
    const double limit = options.optimizer.time_limit_seconds;
    if (limit > 0.0 && limit - spent <= 0.0) {
        walled->report.notes.push_back("the optimiser's time limit was spent, so the model was not meshed without the wall hexes");
        return walled;
    }
    if (limit > 0.0) plain.optimizer.time_limit_seconds = limit - spent;
#if defined(__GLIBC__)
    malloc_trim(0);
#endif
    const detail::StageClock run_clock("run without walls");
    // As the run would have gone with the walls left out: the refined runs, on grids of their
    // own, fill walls by their own rule.
    double other_spent = 0.0;
    auto other = mesh_with_retry(surface, plain, options.fill_walls, other_spent);
    if (!other) {
        walled->report.notes.push_back("meshing with the wall hexes left out failed (" + other.error().message + "): the mesh with them is kept");
        StageReport stage = run_clock.finish("failed");
        walled->report.total_seconds += stage.seconds;
        walled->report.peak_rss_bytes = std::max(walled->report.peak_rss_bytes, stage.peak_rss_bytes);
        walled->report.stages.push_back(std::move(stage));
        return walled;
    }
    const bool without = !walls_mesh_is_better(walled->report, other->report, acceptable_minimum);
    const std::string note = "with the wall hexes kept against the topology, " + summary(walled->report) +
                             "; with them left out on the uniform grid (a refined retry fills walls by its own rule), " + summary(other->report) +
                             (without ? ": the mesh with them left out is kept" : ": the mesh with them is kept");
    SurfaceToHexResult kept = without ? std::move(*other) : std::move(*walled);
    const SurfaceToHexResult& loser = without ? *walled : *other;
    StageReport stage = run_clock.finish(std::string("the mesh ") + (without ? "with the wall hexes" : "with them left out") + ", not kept");
    stage.seconds = loser.report.total_seconds;
    stage.peak_rss_bytes = std::max(stage.peak_rss_bytes, loser.report.peak_rss_bytes);
    kept.report.total_seconds += stage.seconds;
    kept.report.peak_rss_bytes = std::max(kept.report.peak_rss_bytes, stage.peak_rss_bytes);
    kept.report.stages.push_back(std::move(stage));
    kept.report.notes.push_back(note);
    if (options.progress) options.progress("walls: " + note);
    return kept;
}

}  // namespace hexsheet
