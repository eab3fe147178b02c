// The two Ceres configurations that minimise a HexObjective: line-search L-BFGS over one gradient
// problem, and trust-region Levenberg-Marquardt with sparse Cholesky over AutoDiff residuals.
#pragma once

#include <string>
#include <vector>

#include "hex_objective.h"
#include "hexsheet/opt/vertex_constraints.h"

namespace hexsheet::opt_detail {

struct SolveSettings {
    TermSettings terms;
    int max_iterations = 100;
    double function_tolerance = 1e-9;
    double time_limit_seconds = 0.0;  ///< 0: none
    int threads = 0;
    bool progress = false;
    bool conjugate_gradients = false;  ///< trust region: CGNR instead of sparse Cholesky
    std::string phase;                ///< for progress lines
};

struct SolveOutcome {
    int iterations = 0;
    double initial_cost = 0.0;
    double final_cost = 0.0;
    /// "converged", "iteration limit", "time limit", "failed: <Ceres message>"
    std::string termination;
};

/// Minimises objective(x) from x (the movable vertices' coordinates), in place.
SolveOutcome solve_lbfgs(const HexObjective& objective, const VertexConstraints& constraints, std::vector<double>& x,
                         const SolveSettings& settings);
SolveOutcome solve_trust_region(const HexObjective& objective, const VertexConstraints& constraints, std::vector<double>& x,
                                const SolveSettings& settings);

}  // namespace hexsheet::opt_detail
