// L-BFGS over one Ceres gradient problem: memory O(vertices), the objective evaluated in parallel
// by HexObjective, constrained vertices through MovableVerticesManifold.
#include <ceres/first_order_function.h>
#include <ceres/gradient_problem.h>
#include <ceres/gradient_problem_solver.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>

#include "progress_callback.h"
#include "solvers.h"
#include "tangent_spaces.h"

namespace hexsheet::opt_detail {
namespace {

class ObjectiveFunction final : public ceres::FirstOrderFunction {
public:
    ObjectiveFunction(const HexObjective& objective, const TermSettings& settings) : objective_(objective), settings_(settings) {}
    bool Evaluate(const double* x, double* cost, double* gradient) const override {
        *cost = objective_.evaluate(x, gradient, settings_);
        return std::isfinite(*cost);
    }
    int NumParameters() const override { return static_cast<int>(objective_.variable_count()); }

private:
    const HexObjective& objective_;
    TermSettings settings_;
};

}  // namespace

SolveOutcome solve_lbfgs(const HexObjective& objective, const VertexConstraints& constraints, std::vector<double>& x,
                         const SolveSettings& settings) {
    SolveOutcome out;
    if (x.empty()) {
        out.termination = "converged";
        return out;
    }
    auto function = new ObjectiveFunction(objective, settings.terms);
    // Ceres takes ownership of both. All-free problems need no manifold (and its per-vertex basis
    // caches): Ceres' Euclidean path.
    const bool constrained = std::any_of(objective.movable().begin(), objective.movable().end(),
                                         [&](Vertex v) { return constraints.role(v) != VertexRole::free; });
    std::unique_ptr<ceres::GradientProblem> problem;
    if (!constrained) problem = std::make_unique<ceres::GradientProblem>(function);
    else
        problem = std::make_unique<ceres::GradientProblem>(
            function, new MovableVerticesManifold(constraints, objective.movable(), objective.length_scale(), settings.threads));

    ceres::GradientProblemSolver::Options options;
    options.line_search_direction_type = ceres::LBFGS;
    // Rank 7 instead of Ceres' 20: 2 x rank vectors of 3 doubles per vertex are the largest part
    // of the memory (docs/benchmarks.md); lower ranks cost quality on the pillowed balls.
    options.max_lbfgs_rank = 7;
    // The objective is a mean over terms, so its curvature is far from 1: scale the initial
    // inverse Hessian by the last step (Nocedal & Wright 6.20) instead of taking the identity.
    options.use_approximate_eigenvalue_bfgs_scaling = true;
    // The Wolfe search's zoom by bisection, not Ceres' default cubic interpolation: near a
    // barrier the trial steps meet values like 1e17 (a hex all but inverted), from which the
    // cubic (and the quadratic) fit makes no usable step, and the solve stopped with a zero step
    // ("parameter tolerance"): 23 such stops in 15 of 44 pipeline runs at 30k and 120k hexes, in
    // every phase (polish 10, shape 6, untangle 5). Bisection halves into the bracket instead;
    // with it no polish stopped so in the same 18-model sweep, a few untangle rounds still do.
    options.line_search_interpolation_type = ceres::BISECTION;
    options.max_num_iterations = settings.max_iterations;
    options.function_tolerance = settings.function_tolerance;
    options.gradient_tolerance = 1e-4 * settings.function_tolerance;
    options.parameter_tolerance = 1e-12;
    if (settings.time_limit_seconds > 0.0) options.max_solver_time_in_seconds = settings.time_limit_seconds;
    ProgressCallback progress(settings.phase);
    if (settings.progress) options.callbacks.push_back(&progress);
    ceres::GradientProblemSolver::Summary summary;
    ceres::Solve(options, *problem, x.data(), &summary);
    if (settings.progress) std::fprintf(stderr, "  %s: %s\n", settings.phase.c_str(), summary.message.c_str());
    fill_outcome(summary, out);
    return out;
}

}  // namespace hexsheet::opt_detail
