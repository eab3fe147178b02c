// A Ceres iteration callback that prints a progress line on stderr at most once a second.
#pragma once

#include <ceres/iteration_callback.h>

#include <chrono>
#include <cstdio>
#include <string>

namespace hexsheet::opt_detail {

class ProgressCallback final : public ceres::IterationCallback {
public:
    explicit ProgressCallback(std::string phase) : phase_(std::move(phase)) {}
    ceres::CallbackReturnType operator()(const ceres::IterationSummary& s) override {
        const auto now = std::chrono::steady_clock::now();
        if (now - last_ >= std::chrono::seconds(1)) {
            last_ = now;
            std::fprintf(stderr, "  %s: iteration %d, objective %.9g\n", phase_.c_str(), s.iteration, s.cost);
        }
        return ceres::SOLVER_CONTINUE;
    }

private:
    std::string phase_;
    std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
};

/// Ceres' termination in our words (defined below).
inline std::string termination_words(bool converged, bool failed, const std::string& message);

/// Iterations, costs and termination of a Ceres summary (Solver::Summary or
/// GradientProblemSolver::Summary: the fields have the same names).
template <typename CeresSummary, typename Outcome>
void fill_outcome(const CeresSummary& summary, Outcome& out) {
    out.iterations = summary.iterations.empty() ? 0 : static_cast<int>(summary.iterations.size()) - 1;
    out.initial_cost = summary.initial_cost;
    out.final_cost = summary.final_cost;
    out.termination = termination_words(summary.termination_type == ceres::CONVERGENCE || summary.termination_type == ceres::USER_SUCCESS,
                                        summary.termination_type == ceres::FAILURE || summary.termination_type == ceres::USER_FAILURE,
                                        summary.message);
}

/// Ceres' termination in our words.
inline std::string termination_words(bool converged, bool failed, const std::string& message) {
    if (converged) return "converged";
    if (failed) return "failed: " + message;
    if (message.find("time") != std::string::npos) return "time limit";
    return "iteration limit";
}

}  // namespace hexsheet::opt_detail
