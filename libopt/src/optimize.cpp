// The optimiser's driver: choose the hexes and vertices, untangle with a shrinking
// regularisation, minimise the shape objective, keep the best state seen.
#include "hexsheet/opt/optimize.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "hex_objective.h"
#include "hexsheet/hex/quality_hex.h"
#include "hexsheet/opt/smooth.h"
#include "max_min_pass.h"
#include "solvers.h"

namespace hexsheet {
namespace {

using opt_detail::HexObjective;
using opt_detail::SolveOutcome;
using opt_detail::SolveSettings;
using opt_detail::TermKind;
using opt_detail::TermSettings;

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

struct Selection {
    std::vector<Cell> term_cells;
    std::vector<Vertex> movable;
};

/// The hexes to improve (all, or the bad ones and `rings` layers around them), the vertices of
/// those hexes that may move, and every hex touching a moving vertex (their terms change too).
Selection select(const HexMesh& mesh, const VertexConstraints& constraints, const OptimizeOptions& options) {
    std::vector<char> in_region(mesh.cell_slots(), 0);
    if (options.local_threshold > 0.0 || !options.local_cells.empty()) {
        std::vector<Cell> frontier;
        for (Cell c : options.local_cells)
            if (mesh.is_live(c) && !in_region[static_cast<std::size_t>(c.idx())]) {
                in_region[static_cast<std::size_t>(c.idx())] = 1;
                frontier.push_back(c);
            }
        if (options.local_threshold > 0.0)
            for (Cell c : mesh.cells()) {
                if (in_region[static_cast<std::size_t>(c.idx())]) continue;
                const auto p = mesh.cell_points(c);
                const double sj = hex_scaled_jacobian(p);
                // Inverted, degenerate (Verdict's 1e30 sentinel) or below the threshold.
                if (hex_jacobian(p) <= 0.0 || !(sj <= 1.0 + 1e-9) || sj < options.local_threshold) {
                    in_region[static_cast<std::size_t>(c.idx())] = 1;
                    frontier.push_back(c);
                }
            }
        for (int ring = 0; ring < options.rings && !frontier.empty(); ++ring) {
            std::vector<Cell> next;
            for (Cell c : frontier)
                for (Vertex v : mesh.cell_vertices(c))
                    for (Cell n : mesh.vertex_cells(v))
                        if (!in_region[static_cast<std::size_t>(n.idx())]) {
                            in_region[static_cast<std::size_t>(n.idx())] = 1;
                            next.push_back(n);
                        }
            frontier = std::move(next);
        }
    } else {
        for (Cell c : mesh.cells()) in_region[static_cast<std::size_t>(c.idx())] = 1;
    }
    Selection s;
    std::vector<char> is_movable(mesh.vertex_slots(), 0);
    for (Cell c : mesh.cells()) {
        if (!in_region[static_cast<std::size_t>(c.idx())]) continue;
        for (Vertex v : mesh.cell_vertices(c)) {
            auto& m = is_movable[static_cast<std::size_t>(v.idx())];
            if (!m && constraints.role(v) != VertexRole::fixed) {
                m = 1;
                s.movable.push_back(v);
            }
        }
    }
    std::sort(s.movable.begin(), s.movable.end());
    std::vector<char> is_term(mesh.cell_slots(), 0);
    for (Vertex v : s.movable)
        for (Cell c : mesh.vertex_cells(v)) is_term[static_cast<std::size_t>(c.idx())] = 1;
    for (Cell c : mesh.cells())
        if (is_term[static_cast<std::size_t>(c.idx())]) s.term_cells.push_back(c);
    return s;
}

/// A candidate result: fewer inverted hexes first, then a higher minimum scaled Jacobian.
struct State {
    /// The positions (variables), shared between best_ and latest_ when they are the same state;
    /// null for a measurement only.
    std::shared_ptr<const std::vector<double>> x;
    std::size_t inverted = 0;
    double min_scaled_jacobian = -std::numeric_limits<double>::infinity();
    double mean_scaled_jacobian = -std::numeric_limits<double>::infinity();
};

bool better(const State& a, const State& b) {
    if (a.inverted != b.inverted) return a.inverted < b.inverted;
    return a.min_scaled_jacobian > b.min_scaled_jacobian;
}

bool all_finite(const std::vector<double>& x) {
    return std::all_of(x.begin(), x.end(), [](double v) { return std::isfinite(v); });
}

class Run {
public:
    Run(HexMesh& mesh, const VertexConstraints& constraints, const OptimizeOptions& options)
        : mesh_(mesh), constraints_(constraints), options_(options), start_(Clock::now()) {}

    Result<OptimizeSummary> execute(bool shape_phase) {
        if (constraints_.roles().size() != mesh_.vertex_slots())
            return Error{ErrorCode::invalid, "optimize: the constraints were made for a mesh with " + std::to_string(constraints_.roles().size()) +
                                                 " vertex slots, this mesh has " + std::to_string(mesh_.vertex_slots())};
        if (mesh_.cell_count() == 0) return Error{ErrorCode::invalid, "optimize: the mesh has no cells"};
        if (!options_.targets.empty() && options_.targets.size() != mesh_.cell_slots())
            throw std::invalid_argument("optimize: targets must hold one matrix per cell slot (" + std::to_string(mesh_.cell_slots()) + "), got " +
                                        std::to_string(options_.targets.size()));
        for (Vertex v : mesh_.vertices()) {
            const Vec3& p = mesh_.position(v);
            if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
                return Error{ErrorCode::invalid, "optimize: vertex " + std::to_string(v.idx()) + " has a non-finite coordinate"};
        }
        summary_.before = measure_hex_quality(mesh_);
        for (Vertex v : mesh_.vertices()) {
            switch (constraints_.role(v)) {
            case VertexRole::free: ++summary_.free_vertices; break;
            case VertexRole::surface: ++summary_.surface_vertices; break;
            case VertexRole::curve: ++summary_.curve_vertices; break;
            case VertexRole::fixed: ++summary_.fixed_vertices; break;
            }
        }
        Selection sel = select(mesh_, constraints_, options_);
        if (sel.movable.empty() || sel.term_cells.empty()) {
            summary_.after = summary_.before;
            summary_.termination = "nothing to do";
            summary_.still_inverted = inverted_cells(mesh_);
            summary_.total_seconds = seconds_since(start_);
            return summary_;
        }
        summary_.optimized_cells = sel.term_cells.size();
        HexObjective objective(mesh_, std::move(sel.term_cells), std::move(sel.movable), options_.targets, options_.threads, options_.own_size);
        objective_ = &objective;
        // The tether's springs hold in every phase (untangling included: that is where whole regions
        // drift along the surface).
        if (constraints_.tether_weight() > 0.0) objective.set_anchors(tether_anchors(objective), constraints_.tether_weight(), constraints_.tether_free_radius());
        // So do the coverage ties (made afresh before each solve: see tie_coverage).
        tie_coverage(objective, objective.variables());

        State input = snapshot(objective.variables());
        input_ = input;
        best_ = input;
        latest_ = input;
        std::vector<double> x = *input.x;
        const TermSettings shape_terms = shape_settings(options_.objective);
        const TermKind shape_kind = shape_terms.kind;
        opt_detail::EvaluationStats stats;
        const double shape_before = objective.evaluate(x.data(), nullptr, shape_terms, &stats);
        summary_.objective_before = stats.nonpositive == 0 ? shape_before : std::numeric_limits<double>::quiet_NaN();
        // Untangling alone leaves an untangled input as it is; optimising may start anywhere.
        bool smoothed = false;
        if (options_.smoothing_start.value_or(!shape_phase) && (shape_phase || input.inverted > 0)) {
            const auto t0 = Clock::now();
            smoothed = smoothing_start(objective, x);
            if (smoothed && options_.progress)
                std::fprintf(stderr, "  start: Laplacian smoothing (%zu inverted, min scaled Jacobian %.4g)\n", best_.inverted, best_.min_scaled_jacobian);
            summary_.untangle_seconds += seconds_since(t0);
        }
        objective.evaluate(x.data(), nullptr, shape_terms, &stats);  // the start's state

        std::string termination;
        double eps = shape_eps;
        if (stats.nonpositive > 0) {
            const auto t0 = Clock::now();
            termination = untangle_phase(objective, x, shape_kind, eps);
            summary_.untangle_seconds += seconds_since(t0);
        }
        if (shape_phase && !out_of_time()) {
            const auto t0 = Clock::now();
            // A tangled result keeps the regularisation it reached; a valid one uses the barrier.
            objective.evaluate(x.data(), nullptr, shape_terms, &stats);
            TermSettings terms = shape_terms;
            if (stats.nonpositive > 0) {
                terms.eps = eps;
                // The own-size schedule's eps is relative to each corner's size: so must the terms
                // be that it regularises (in the length scale's units, collapsing is downhill again).
                if (options_.untangle_objective == UntangleObjective::own_size) terms.kind = TermKind::own_size_mean_ratio;
            }
            SolveOutcome o = solve_with_restarts(objective, x, "shape", terms, options_.max_iterations);
            consider(x);
            termination = o.termination;
            // The polish needs an untangled x: judged on where the shape phase ended, which may
            // have untangled what its start left (it runs with the untangling's regularisation).
            objective.evaluate(x.data(), nullptr, shape_terms, &stats);
            // Polish: the inverse scaled Jacobian to the power 1.5 over the whole mesh (kept if the
            // minimum does not drop), then a spot pass on the worst 1 % of the hexes with its
            // square (weighing the worst corners more; kept if it lifts the minimum at a cost of
            // at most 0.1 % of the mean), again on the new worst 1 % while it lifts the minimum by
            // 0.005 or more, four passes at most: where a near-degenerate hex stalls the whole-mesh
            // line search at its first step, the spot passes are what lift the minimum.
            if (options_.polish_iterations > 0 && options_.objective != ShapeObjective::scaled_jacobian && stats.nonpositive == 0) {
                if (!out_of_time()) polish(objective, x);
                for (int pass = 0; pass < 4 && !out_of_time(); ++pass)
                    if (spot_polish(objective, x) < 0.005) break;
            }
            summary_.shape_seconds = seconds_since(t0);
        } else if (termination.empty()) {
            termination = smoothed && best_.inverted == 0 ? "converged" : "nothing to do";
        }
        if (out_of_time() && termination != "converged") termination = "time limit";
        const State& final_state = result();
        if (*final_state.x == *input.x && x != *input.x) termination = "kept input";
        objective.write_back(*final_state.x, mesh_);
        if (shape_phase && options_.lift_rounds > 0 && final_state.inverted == 0 && !out_of_time()) {
            const auto t0 = Clock::now();
            const opt_detail::MaxMinResult lifted =
                opt_detail::lift_worst_hexes(mesh_, constraints_, objective.movable(), options_.lift_threshold, options_.lift_rounds);
            summary_.shape_seconds += seconds_since(t0);
            if (options_.progress && lifted.moves > 0)
                std::fprintf(stderr, "  lift: %zu moves of %zu vertices of the hexes below %.3g\n", lifted.moves, lifted.vertices, options_.lift_threshold);
        }
        const std::vector<double> final_x = objective.variables_of(mesh_);
        const double shape_after = objective.evaluate(final_x.data(), nullptr, shape_terms, &stats);
        summary_.objective_after = stats.nonpositive == 0 ? shape_after : std::numeric_limits<double>::quiet_NaN();
        summary_.after = measure_hex_quality(mesh_);
        summary_.still_inverted = inverted_cells(mesh_);
        summary_.termination = termination;
        summary_.total_seconds = seconds_since(start_);
        return summary_;
    }

private:
    static constexpr double shape_eps = 1e-9;

    static TermSettings shape_settings(ShapeObjective objective) {
        switch (objective) {
        case ShapeObjective::condition: return {TermKind::condition, shape_eps, 0.0};
        case ShapeObjective::scaled_jacobian: return {TermKind::inverse_scaled_jacobian, shape_eps, 0.0, 1.0, 0.1};
        case ShapeObjective::mean_ratio: break;
        }
        return {TermKind::mean_ratio, shape_eps, 0.0};
    }

    bool out_of_time() const { return options_.time_limit_seconds > 0.0 && seconds_since(start_) >= options_.time_limit_seconds; }
    double remaining() const {
        if (options_.time_limit_seconds <= 0.0) return 0.0;
        return std::max(1e-3, options_.time_limit_seconds - seconds_since(start_));
    }

    SolveSettings settings(const std::string& phase, TermSettings terms, int iterations) const {
        SolveSettings s;
        s.terms = terms;
        s.max_iterations = iterations;
        s.time_limit_seconds = remaining();
        s.threads = options_.threads;
        s.progress = options_.progress;
        s.phase = phase;
        s.conjugate_gradients = options_.linear_solver == TrustRegionLinearSolver::conjugate_gradients;
        return s;
    }

    SolveOutcome solve(const HexObjective& objective, std::vector<double>& x, const SolveSettings& s) const {
        return options_.solver == SolverKind::trust_region ? opt_detail::solve_trust_region(objective, constraints_, x, s)
                                                            : opt_detail::solve_lbfgs(objective, constraints_, x, s);
    }

    State snapshot(const std::vector<double>& x, bool keep_positions = true) const {
        State s;
        if (keep_positions) s.x = std::make_shared<const std::vector<double>>(x);
        if (!all_finite(x)) {
            s.inverted = std::numeric_limits<std::size_t>::max();
            return s;
        }
        HexMesh& m = mesh_;
        objective_->write_back(x, m);
        const HexQualityMeasures q = measure_hex_quality(m, objective_->cells());
        s.inverted = q.inverted;
        s.min_scaled_jacobian = q.min_scaled_jacobian;
        s.mean_scaled_jacobian = q.mean_scaled_jacobian;
        return s;
    }

    /// A solve that restarts L-BFGS (fresh curvature memory) when it stops on a stalled step (the
    /// function or parameter tolerance) while the objective still falls, until the iterations run
    /// out or a whole restart gains less than 1000 x the function tolerance. A line-search failure
    /// ends the phase ("no progress").
    SolveOutcome solve_with_restarts(HexObjective& objective, std::vector<double>& x, const std::string& phase, const TermSettings& terms,
                                     int max_iterations) {
        SolveOutcome total;
        int left = max_iterations;
        for (int restart = 0; left > 0 && restart < 4; ++restart) {
            tie_coverage(objective, x);
            SolveSettings s = settings(phase, terms, left);
            s.function_tolerance = options_.function_tolerance;
            const SolveOutcome o = solve(objective, x, s);
            summary_.iterations += o.iterations;
            left -= std::max(1, o.iterations);
            if (restart == 0) total.initial_cost = o.initial_cost;
            total.final_cost = o.final_cost;
            total.iterations += o.iterations;
            total.termination = o.termination;
            const double gain = (o.initial_cost - o.final_cost) / std::max(std::abs(o.initial_cost), 1e-300);
            if (options_.solver != SolverKind::lbfgs || o.termination != "converged" || gain < 1e3 * options_.function_tolerance || out_of_time()) break;
        }
        if (left <= 0 && total.termination == "converged") total.termination = "iteration limit";
        if (total.termination.rfind("failed", 0) == 0) total.termination = "no progress";
        return total;
    }

    void report_phase(const char* phase, const State& from, const State& to, bool kept) const {
        if (!options_.progress) return;
        std::fprintf(stderr, "  %s: min scaled Jacobian %.4f -> %.4f, mean %.4f -> %.4f, %s\n", phase, from.min_scaled_jacobian, to.min_scaled_jacobian,
                     from.mean_scaled_jacobian, to.mean_scaled_jacobian, kept ? "kept" : "discarded");
    }

    /// Ties every sample of the surface to the closest point of the coverage quads at x (reaching
    /// six edge lengths: a tip the placement left short by three cells is still reached), so that
    /// each solve pulls back what the sliding let go of since the last: a tip receding from its
    /// sample keeps the tie (its tangent plane there faces the receding quad), a quad sliding along
    /// a flat or gently curved part is tied to new samples near it (and, beyond the reach of
    /// VertexConstraints::cover_surface, pulled back to its sample when it lay behind it).
    void tie_coverage(HexObjective& objective, const std::vector<double>& x) {
        if (constraints_.coverage_weight() <= 0.0 || constraints_.coverage_quads().empty() || !constraints_.surface() || !all_finite(x)) return;
        objective.write_back(x, mesh_);
        // Once per run, the sharp edges sampled about a mean edge length apart.
        if (!samples_) samples_ = opt_detail::surface_samples(*constraints_.surface(), objective.length_scale());
        // Not searched from hints (each sample's last quad, as the projections are): where a
        // sample's closest point is a corner or edge of the quads, the hint keeps the triangle
        // found first, whose normal decides the facing test, and the ties let go of tips (bull at
        // 30k: Hausdorff 1.18 -> 3.81 %; docs/benchmarks.md).
        objective.set_plane_ties(opt_detail::coverage_ties(mesh_, constraints_, *samples_, 6.0 * objective.length_scale(), options_.threads),
                                 constraints_.coverage_weight(), constraints_.coverage_tolerance(), constraints_.coverage_reach());
    }

    /// The tether anchors of the objective's movable vertices (NaN for those not on the surface).
    std::vector<Vec3> tether_anchors(const HexObjective& objective) const {
        std::vector<Vec3> anchors(objective.movable().size(), Vec3{std::nan(""), 0.0, 0.0});
        for (std::size_t i = 0; i < anchors.size(); ++i)
            if (constraints_.role(objective.movable()[i]) == VertexRole::surface) anchors[i] = constraints_.anchor(objective.movable()[i]);
        return anchors;
    }

    void polish(const HexObjective& objective, std::vector<double>& x) {
        const State shaped = snapshot(x, false);
        std::vector<double> polished = x;
        TermSettings terms = shape_settings(ShapeObjective::scaled_jacobian);
        terms.power = 1.5;
        SolveSettings s = settings("polish", terms, options_.polish_iterations);
        s.function_tolerance = options_.function_tolerance;
        summary_.iterations += solve(objective, polished, s).iterations;
        const State p = snapshot(polished, false);
        // "Does not drop" up to round-off: a minimum held by fixed vertices moves in the last digits.
        const bool keep = p.inverted <= shaped.inverted && p.min_scaled_jacobian >= shaped.min_scaled_jacobian - 1e-9;
        report_phase("polish", shaped, p, keep);
        if (keep) {
            x = std::move(polished);
            consider(x);
        }
    }

    /// Returns how much it lifted the minimum scaled Jacobian (0 when not kept).
    double spot_polish(const HexObjective& objective, std::vector<double>& x) {
        const State before = snapshot(x, false);  // also leaves x in the mesh
        // The worst 1 % of the hexes (and one ring around them).
        std::vector<double> sj;
        sj.reserve(objective.cells().size());
        for (Cell c : objective.cells()) {
            const double v = hex_scaled_jacobian(mesh_.cell_points(c));
            sj.push_back(v <= 1.0 + 1e-9 ? v : 0.0);  // a degenerate hex (1e30) is among the worst
        }
        const std::size_t k = sj.size() / 100;
        std::nth_element(sj.begin(), sj.begin() + static_cast<std::ptrdiff_t>(k), sj.end());
        OptimizeOptions local = options_;
        local.local_threshold = std::max(sj[k], before.min_scaled_jacobian + 1e-3);
        local.local_cells.clear();
        local.rings = 1;
        const VertexConstraints held = held_constraints(objective);
        Selection sel = select(mesh_, held, local);
        if (sel.movable.empty()) return 0.0;
        HexObjective spot(mesh_, std::move(sel.term_cells), std::move(sel.movable), options_.targets, options_.threads);
        // The same tether and coverage ties as the whole mesh's: the spot's surface nodes slide
        // too, and without them a tip near the worst hexes recedes.
        if (constraints_.tether_weight() > 0.0) spot.set_anchors(tether_anchors(spot), constraints_.tether_weight(), constraints_.tether_free_radius());
        std::vector<double> y = spot.variables();
        tie_coverage(spot, y);
        TermSettings terms = shape_settings(ShapeObjective::scaled_jacobian);
        terms.power = 2.0;
        SolveSettings s = settings("spot polish", terms, options_.polish_iterations);
        s.function_tolerance = options_.function_tolerance;
        summary_.iterations += solve(spot, y, s).iterations;
        if (!all_finite(y)) {
            objective.write_back(x, mesh_);
            return 0.0;
        }
        spot.write_back(y, mesh_);
        std::vector<double> candidate = objective.variables_of(mesh_);
        const State p = snapshot(candidate, false);
        // Kept when it lifts the minimum at a cost of at most 0.1 % of the mean.
        const bool keep = p.inverted <= before.inverted && p.min_scaled_jacobian > before.min_scaled_jacobian &&
                          p.mean_scaled_jacobian >= before.mean_scaled_jacobian * (1.0 - 1e-3);
        report_phase("spot polish", before, p, keep);
        if (keep) {
            x = std::move(candidate);
            consider(x);
            return p.min_scaled_jacobian - before.min_scaled_jacobian;
        }
        objective.write_back(x, mesh_);
        return 0.0;
    }

    /// The constraints with every vertex the objective does not move held fixed.
    VertexConstraints held_constraints(const HexObjective& objective) const {
        VertexConstraints held = constraints_;
        std::vector<char> movable(mesh_.vertex_slots(), 0);
        for (Vertex v : objective.movable()) movable[static_cast<std::size_t>(v.idx())] = 1;
        for (Vertex v : mesh_.vertices())
            if (!movable[static_cast<std::size_t>(v.idx())] && held.role(v) != VertexRole::fixed) held.set_role(v, VertexRole::fixed);
        return held;
    }

    /// Smooths the movable vertices (all others held) and makes the result the start when it
    /// beats the input. Returns whether it did.
    bool smoothing_start(const HexObjective& objective, std::vector<double>& x) {
        const VertexConstraints held = held_constraints(objective);
        SmoothOptions so;
        so.method = SmoothMethod::laplacian;
        so.max_iterations = 50;
        so.tolerance = 1e-3;
        so.relaxation = 0.8;
        auto r = smooth(mesh_, held, so);
        std::vector<double> smoothed = objective.variables_of(mesh_);
        objective.write_back(x, mesh_);
        if (!r) return false;
        State s = snapshot(smoothed);
        if (!better(s, best_)) return false;
        best_ = s;
        latest_ = s;
        x = std::move(smoothed);
        return true;
    }

    /// Records a phase's result. The run ends on the last result that has the fewest inverted
    /// hexes seen and is no worse than the input (the objective decides among those, not the
    /// minimum alone); if there is none, on the best state seen.
    void consider(const std::vector<double>& x) {
        State s = snapshot(x);
        const bool fewest = s.inverted <= best_.inverted;
        const bool not_worse = !better(input_, s);
        if (fewest && not_worse) latest_ = s;
        if (better(s, best_)) best_ = std::move(s);
    }

    const State& result() const { return latest_.inverted <= best_.inverted && latest_.x ? latest_ : best_; }

    /// Garanzha et al.'s schedule: solve with eps, then shrink eps by how much the energy fell,
    /// until every term determinant is positive. Returns the termination words.
    std::string untangle_phase(HexObjective& objective, std::vector<double>& x, TermKind shape_kind, double& eps) {
        // The scaled-Jacobian term ignores edge lengths, so it cannot stop edges collapsing while
        // eps is large: untangle with the mean ratio then.
        if (shape_kind == TermKind::inverse_scaled_jacobian) shape_kind = TermKind::mean_ratio;
        opt_detail::EvaluationStats stats;
        const bool knupp = options_.untangle_objective == UntangleObjective::knupp;
        const TermKind kind = knupp                                                                  ? TermKind::knupp
                              : options_.untangle_objective == UntangleObjective::own_size ? TermKind::own_size_mean_ratio
                                                                                           : shape_kind;
        const double beta = 0.05;  // a twentieth of a cube corner's determinant at the mean edge length
        objective.evaluate(x.data(), nullptr, {kind, 0.0, beta}, &stats);
        eps = std::sqrt(1e-12 + 0.04 * std::pow(std::min(stats.min_det, 0.0), 2));
        std::string termination = "iteration limit";
        for (int round = 0; round < options_.max_untangle_rounds; ++round) {
            if (out_of_time()) return "time limit";
            tie_coverage(objective, x);
            const TermSettings terms{kind, eps, beta};
            const double before = objective.evaluate(x.data(), nullptr, terms);
            SolveSettings s = settings("untangle", terms, knupp ? 200 : 50);
            s.function_tolerance = 1e-6;
            SolveOutcome o = solve(objective, x, s);
            summary_.iterations += o.iterations;
            ++summary_.untangle_rounds;
            if (!all_finite(x)) {
                x = *best_.x;
                return "failed: non-finite positions";
            }
            const double after = objective.evaluate(x.data(), nullptr, terms, &stats);
            consider(x);
            if (options_.progress)
                std::fprintf(stderr, "  untangle round %d: eps %.3g, min det %.3g%s, %zu terms not positive\n", round + 1, eps, stats.min_det,
                             kind == TermKind::own_size_mean_ratio ? " (relative)" : "", stats.nonpositive);
            if (stats.nonpositive == 0 && stats.min_det > 0.0) return "converged";
            if (knupp) continue;
            const double sigma = std::max(1.0 - after / before, 0.1);
            const double mu = (1.0 - sigma) * opt_detail::regularized_det(stats.min_det, eps);
            eps = stats.min_det < mu ? 2.0 * std::sqrt(mu * (mu - stats.min_det)) : 1e-10;
        }
        return termination;
    }

    HexMesh& mesh_;
    const VertexConstraints& constraints_;
    const OptimizeOptions& options_;
    Clock::time_point start_;
    OptimizeSummary summary_;
    const HexObjective* objective_ = nullptr;
    std::optional<opt_detail::SurfaceSamples> samples_;  // the coverage ties' samples, made once
    State input_;
    State best_;    // by fewest inverted, then highest minimum
    State latest_;  // the last acceptable phase result
};

}  // namespace

Result<OptimizeSummary> untangle(HexMesh& mesh, const VertexConstraints& constraints, const OptimizeOptions& options) {
    return Run(mesh, constraints, options).execute(false);
}

Result<OptimizeSummary> optimize(HexMesh& mesh, const VertexConstraints& constraints, const OptimizeOptions& options) {
    return Run(mesh, constraints, options).execute(true);
}

std::string OptimizeSummary::brief_report() const {
    std::ostringstream out;
    out.precision(4);
    out << "hexes " << after.cells << " (" << optimized_cells << " optimised), vertices moved: " << free_vertices << " free, "
        << surface_vertices << " on the surface, " << curve_vertices << " on curves; " << fixed_vertices << " fixed\n";
    out << "inverted " << before.inverted << " -> " << after.inverted << ", min scaled Jacobian " << before.min_scaled_jacobian << " -> "
        << after.min_scaled_jacobian << ", mean " << before.mean_scaled_jacobian << " -> " << after.mean_scaled_jacobian << "\n";
    out << "max condition " << before.max_condition << " -> " << after.max_condition << ", mean " << before.mean_condition << " -> "
        << after.mean_condition << "\n";
    out << "untangle rounds " << untangle_rounds << ", iterations " << iterations << ", time " << untangle_seconds << " s untangle + "
        << shape_seconds << " s shape = " << total_seconds << " s total; " << termination;
    return out.str();
}

}  // namespace hexsheet
