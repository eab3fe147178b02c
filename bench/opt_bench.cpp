// The optimiser benchmark of docs/benchmarks.md: the cases (seeded, tests/opt/opt_cases.h),
// each run with a fixed boundary through our untangler, both Ceres configurations of the shape
// optimiser, and the Laplacian and smart Laplacian smoothers, plus the pillowed ball with its
// boundary sliding on a triangulated sphere. Prints a Markdown table; times are medians of
// --repeat runs, each on a fresh copy of the case.
//
//   opt_bench [--repeat K] [--only NAME] [--threads T] [--quick]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <functional>
#include <string>
#include <vector>

#include "hexsheet/opt/optimize.h"
#include "hexsheet/opt/smooth.h"
#include "hexsheet/opt/triangle_surface.h"
#include "opt/opt_cases.h"

using namespace hexsheet;

namespace {

struct Case {
    std::string name;
    std::function<HexMesh()> make;
    bool sphere = false;  // boundary on the sphere of radius 0.9 (pillowed balls) for sliding runs
};

struct Outcome {
    double seconds = 0.0;
    HexQualityMeasures after;
    std::string note;
};

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v.empty() ? 0.0 : v[v.size() / 2];
}

template <typename F>
Outcome timed(const Case& c, int repeat, F&& run) {
    std::vector<double> times;
    Outcome out;
    for (int r = 0; r < repeat; ++r) {
        HexMesh mesh = c.make();
        const auto t0 = std::chrono::steady_clock::now();
        out.note = run(mesh);
        times.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
        out.after = measure_hex_quality(mesh);
    }
    out.seconds = median(times);
    return out;
}

std::string cell(const Outcome& o) {
    char buf[160];
    if (o.after.inverted > 0)
        std::snprintf(buf, sizeof buf, "%.2f s (%zu left inverted; %.3f / %.3f)", o.seconds, o.after.inverted, o.after.min_scaled_jacobian,
                      o.after.mean_scaled_jacobian);
    else
        std::snprintf(buf, sizeof buf, "%.2f s (%.3f / %.3f)", o.seconds, o.after.min_scaled_jacobian, o.after.mean_scaled_jacobian);
    return buf;
}

}  // namespace

int main(int argc, char** argv) {
    int repeat = 3;
    int threads = 0;
    std::string only;
    bool quick = false;
    for (int i = 1; i < argc; ++i) {
        if (!std::strcmp(argv[i], "--repeat") && i + 1 < argc) repeat = std::max(1, std::atoi(argv[++i]));
        else if (!std::strcmp(argv[i], "--threads") && i + 1 < argc) threads = std::atoi(argv[++i]);
        else if (!std::strcmp(argv[i], "--only") && i + 1 < argc) only = argv[++i];
        else if (!std::strcmp(argv[i], "--quick")) quick = true;
        else {
            std::fprintf(stderr, "usage: opt_bench [--repeat K] [--threads T] [--only NAME] [--quick]\n");
            return 2;
        }
    }
    std::vector<Case> cases = {
        {"pillowed ball, unperturbed", [] { return cases::pillowed_ball(16, 0.0, 1); }, true},
        {"pillowed ball, perturbed 0.3 h", [] { return cases::pillowed_ball(16, 0.3, 1); }, true},
        {"pillowed ball n=30, perturbed 0.35 h", [] { return cases::pillowed_ball(30, 0.35, 1); }, true},
        {"30^3 grid mapped to a ball, perturbed 0.2 h", [] { return cases::ball_mapped_grid(30, 0.2, 1); }, false},
        {"40^3 grid perturbed 0.35 h", [] { return cases::perturbed_grid(40, 0.35, 1); }, false},
        {"60^3 grid perturbed 0.25 h", [] { return cases::perturbed_grid(60, 0.25, 1); }, false},
    };
    if (quick) cases.resize(2);
    const auto sphere_arrays = cases::icosphere(5, cases::pillowed_ball_radius);
    auto sphere = TriangleSurface::from_triangles(sphere_arrays.points, sphere_arrays.triangles);
    if (!sphere) {
        std::fprintf(stderr, "opt_bench: %s\n", sphere.error().message.c_str());
        return 1;
    }

    std::printf("| mesh | hexes | inverted | untangle | optimize L-BFGS | optimize trust region | Laplace | smart Laplace | L-BFGS, sliding on the sphere |\n");
    std::printf("|---|---|---|---|---|---|---|---|---|\n");
    for (const Case& c : cases) {
        if (!only.empty() && c.name.find(only) == std::string::npos) continue;
        HexMesh probe = c.make();
        const HexQualityMeasures input = measure_hex_quality(probe);
        auto fixed_run = [&](auto&& body) {
            return [&, body](HexMesh& mesh) -> std::string {
                auto constraints = make_constraints(mesh, {});
                if (!constraints) return constraints.error().message;
                return body(mesh, *constraints);
            };
        };
        OptimizeOptions lbfgs;
        lbfgs.threads = threads;
        OptimizeOptions trust = lbfgs;
        trust.solver = SolverKind::trust_region;
        const Outcome u = timed(c, repeat, fixed_run([&](HexMesh& m, const VertexConstraints& k) {
            auto r = untangle(m, k, lbfgs);
            return r ? r->termination : r.error().message;
        }));
        const Outcome l = timed(c, repeat, fixed_run([&](HexMesh& m, const VertexConstraints& k) {
            auto r = optimize(m, k, lbfgs);
            return r ? r->termination : r.error().message;
        }));
        const Outcome t = timed(c, c.make().cell_count() > 30000 ? 1 : repeat, fixed_run([&](HexMesh& m, const VertexConstraints& k) {
            auto r = optimize(m, k, trust);
            return r ? r->termination : r.error().message;
        }));
        SmoothOptions laplace;
        laplace.method = SmoothMethod::laplacian;
        const Outcome p = timed(c, repeat, fixed_run([&](HexMesh& m, const VertexConstraints& k) {
            auto r = smooth(m, k, laplace);
            return r ? r->termination : r.error().message;
        }));
        SmoothOptions smart;
        smart.method = SmoothMethod::smart_laplacian;
        const Outcome s = timed(c, repeat, fixed_run([&](HexMesh& m, const VertexConstraints& k) {
            auto r = smooth(m, k, smart);
            return r ? r->termination : r.error().message;
        }));
        std::string sliding = "—";
        if (c.sphere) {
            const Outcome g = timed(c, repeat, [&](HexMesh& m) -> std::string {
                ConstraintOptions co;
                co.boundary = BoundaryMode::surface;
                co.surface = &*sphere;
                co.feature_angle_degrees = 0.0;
                auto k = make_constraints(m, co);
                if (!k) return k.error().message;
                auto r = optimize(m, *k, lbfgs);
                return r ? r->termination : r.error().message;
            });
            sliding = cell(g);
        }
        std::printf("| %s | %zu | %zu | %s | %s | %s | %s | %s | %s |\n", c.name.c_str(), input.cells, input.inverted, cell(u).c_str(),
                    cell(l).c_str(), cell(t).c_str(), cell(p).c_str(), cell(s).c_str(), sliding.c_str());
        std::fflush(stdout);
        std::fprintf(stderr, "%s: untangle %s; L-BFGS %s; trust region %s\n", c.name.c_str(), u.note.c_str(), l.note.c_str(), t.note.c_str());
    }
    return 0;
}
