// Trust-region Levenberg-Marquardt with sparse Cholesky: one AutoDiff residual block per Jacobian
// term, r = sqrt(2 / terms) (f - 1): Ceres minimises the mean squared excess of the terms over
// their ideal value 1, which weighs bad corners more than the L-BFGS solver's mean term value. Fixed and constant vertices are constant blocks; surface and curve vertices
// get a VertexManifold.
#include <ceres/autodiff_cost_function.h>
#include <ceres/problem.h>
#include <ceres/solver.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <thread>

#include "progress_callback.h"
#include "solvers.h"
#include "tangent_spaces.h"

namespace hexsheet::opt_detail {
namespace {

struct TermResidual {
    int term = 0;          // 0..7 corner, 8 centre
    TermKind kind = TermKind::mean_ratio;
    double eps = 0.0;
    double beta = 0.0;
    double inv_scale = 1.0;
    double weight = 1.0;   // sqrt(2 / terms)
    double guard = 0.0;    // TermSettings::mean_ratio_guard
    bool has_target = false;
    std::array<double, 9> w_inverse{};  // the term's inverse target (term_target_inverse)

    template <typename T>
    bool residual(const std::array<const T*, 8>& p, T* r) const {
        std::array<std::array<T, 3>, 8> q;
        for (std::size_t k = 0; k < 8; ++k)
            for (std::size_t c = 0; c < 3; ++c) q[k][c] = p[k] ? p[k][c] * T(inv_scale) : T(0.0);
        T a[3][3];
        term_columns(q, term, a);
        T b[3][3];
        if (has_target) apply_target(a, w_inverse.data(), b);
        else
            for (int j = 0; j < 3; ++j)
                for (int i = 0; i < 3; ++i) b[j][i] = a[j][i];
        T f = term_value(kind, b, eps, beta);
        if (guard > 0.0 && kind == TermKind::inverse_scaled_jacobian) f += T(guard) * term_value(TermKind::mean_ratio, b, eps, 0.0);
        using std::sqrt;
        // Shape terms are 1 at the ideal corner: r = f - 1 is a zero-residual least-squares
        // problem (Gauss-Newton's model is good near the optimum; r = sqrt(f) was not: it stalls).
        // Knupp's term is 0 once valid: r = sqrt(f).
        if (kind == TermKind::knupp) r[0] = f > T(0.0) ? T(weight) * sqrt(f) : T(0.0);
        else r[0] = T(weight) * (f - T(guard > 0.0 && kind == TermKind::inverse_scaled_jacobian ? 1.0 + guard : 1.0));
        return true;
    }
};

// A corner term reads its corner and three neighbours; the local hex is filled with those only.
struct CornerFunctor {
    TermResidual r;
    template <typename T>
    bool operator()(const T* a, const T* b, const T* c, const T* d, T* out) const {
        std::array<const T*, 8> p{};
        const auto& nb = hex_tables::corner_neighbors[static_cast<std::size_t>(r.term)];
        p[static_cast<std::size_t>(r.term)] = a;
        p[static_cast<std::size_t>(nb[0])] = b;
        p[static_cast<std::size_t>(nb[1])] = c;
        p[static_cast<std::size_t>(nb[2])] = d;
        return r.residual(p, out);
    }
};

struct CentreFunctor {
    TermResidual r;
    template <typename T>
    bool operator()(const T* p0, const T* p1, const T* p2, const T* p3, const T* p4, const T* p5, const T* p6, const T* p7, T* out) const {
        return r.residual(std::array<const T*, 8>{p0, p1, p2, p3, p4, p5, p6, p7}, out);
    }
};

}  // namespace

SolveOutcome solve_trust_region(const HexObjective& objective, const VertexConstraints& constraints, std::vector<double>& x,
                                const SolveSettings& settings) {
    SolveOutcome out;
    if (x.empty()) {
        out.termination = "converged";
        return out;
    }
    // One 3-vector per vertex slot the terms read: movable ones from x, the others constant.
    // In units of the length scale, like the L-BFGS variables.
    const auto& base = objective.positions();
    const double inv_scale = 1.0 / objective.length_scale();
    std::vector<double> coords(3 * base.size());
    for (std::size_t s = 0; s < base.size(); ++s) {
        coords[3 * s] = base[s].x * inv_scale;
        coords[3 * s + 1] = base[s].y * inv_scale;
        coords[3 * s + 2] = base[s].z * inv_scale;
    }
    const auto& movable = objective.movable();
    for (std::size_t i = 0; i < movable.size(); ++i)
        for (std::size_t c = 0; c < 3; ++c) coords[3 * static_cast<std::size_t>(movable[i].idx()) + c] = x[3 * i + c];

    ceres::Problem::Options problem_options;
    problem_options.manifold_ownership = ceres::TAKE_OWNERSHIP;
    ceres::Problem problem(problem_options);
    std::vector<char> added(base.size(), 0);
    auto block = [&](std::int32_t slot) {
        double* p = coords.data() + 3 * static_cast<std::size_t>(slot);
        if (!added[static_cast<std::size_t>(slot)]) {
            added[static_cast<std::size_t>(slot)] = 1;
            problem.AddParameterBlock(p, 3);
            const std::int32_t var = objective.variable_of(slot);
            if (var < 0) {
                problem.SetParameterBlockConstant(p);
            } else {
                const Vertex v = movable[static_cast<std::size_t>(var)];
                if (constraints.role(v) != VertexRole::free) problem.SetManifold(p, new VertexManifold(constraints, v, objective.length_scale()));
            }
        }
        return p;
    };
    const double weight = std::sqrt(2.0 / static_cast<double>(objective.term_count()));
    for (std::size_t ci = 0; ci < objective.cells().size(); ++ci) {
        const auto slots = objective.cell_slots(ci);
        std::array<double*, 8> p;
        for (std::size_t k = 0; k < 8; ++k) p[k] = block(slots[k]);
        for (int t = 0; t < terms_per_hex; ++t) {
            TermResidual r{t, settings.terms.kind, settings.terms.eps, settings.terms.beta, 1.0, weight, settings.terms.mean_ratio_guard};
            if (const double* w = objective.target_inverse(ci)) {
                r.has_target = true;
                double m[9];
                term_target_inverse(t, w, m);
                std::copy(m, m + 9, r.w_inverse.begin());
            }
            if (t < 8) {
                const auto& nb = hex_tables::corner_neighbors[static_cast<std::size_t>(t)];
                problem.AddResidualBlock(new ceres::AutoDiffCostFunction<CornerFunctor, 1, 3, 3, 3, 3>(new CornerFunctor{r}), nullptr,
                                         p[static_cast<std::size_t>(t)], p[static_cast<std::size_t>(nb[0])], p[static_cast<std::size_t>(nb[1])],
                                         p[static_cast<std::size_t>(nb[2])]);
            } else {
                problem.AddResidualBlock(new ceres::AutoDiffCostFunction<CentreFunctor, 1, 3, 3, 3, 3, 3, 3, 3, 3>(new CentreFunctor{r}), nullptr,
                                         p[0], p[1], p[2], p[3], p[4], p[5], p[6], p[7]);
            }
        }
    }

    ceres::Solver::Options options;
    options.minimizer_type = ceres::TRUST_REGION;
    options.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
    options.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
    options.sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
    if (settings.conjugate_gradients) options.linear_solver_type = ceres::CGNR;
    options.max_num_iterations = settings.max_iterations;
    options.function_tolerance = settings.function_tolerance;
    options.gradient_tolerance = 1e-4 * settings.function_tolerance;
    options.parameter_tolerance = 1e-12;
    options.num_threads = settings.threads > 0 ? settings.threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    if (settings.time_limit_seconds > 0.0) options.max_solver_time_in_seconds = settings.time_limit_seconds;
    options.logging_type = ceres::SILENT;
    ProgressCallback progress(settings.phase);
    if (settings.progress) options.callbacks.push_back(&progress);
    ceres::Solver::Summary summary;
    ceres::Solve(options, &problem, &summary);

    if (settings.progress) std::fprintf(stderr, "  %s: %s\n", settings.phase.c_str(), summary.message.c_str());
    for (std::size_t i = 0; i < movable.size(); ++i)
        for (std::size_t c = 0; c < 3; ++c) x[3 * i + c] = coords[3 * static_cast<std::size_t>(movable[i].idx()) + c];
    fill_outcome(summary, out);
    return out;
}

}  // namespace hexsheet::opt_detail
