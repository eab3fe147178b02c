// The optimiser benchmark of docs/benchmarks.md: the cases (seeded, tests/opt/opt_cases.h),
// each run with a fixed boundary through our untangler, both Ceres configurations of the shape
// optimiser, and the Laplacian and smart Laplacian smoothers, plus the pillowed ball with its
// boundary sliding on a triangulated sphere. Prints a Markdown table; times are medians of
// --repeat runs, each on a fresh copy of the case.
//
//   opt_bench [--repeat K] [--only CASE] [--config KEYS] [--threads T] [--quick]
// --config none times nothing (the peak memory of building the cases, for /usr/bin/time -v).
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdlib>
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
    double peak_extra_bytes = 0.0;  ///< peak RSS during the run minus RSS at its start (largest of the repeats)
};

/// VmRSS or VmHWM of this process, bytes (Linux /proc/self/status); 0 if unavailable.
double status_bytes(const char* field) {
    std::FILE* f = std::fopen("/proc/self/status", "r");
    if (!f) return 0.0;
    char line[256];
    double kb = 0.0;
    const std::size_t n = std::strlen(field);
    while (std::fgets(line, sizeof line, f))
        if (!std::strncmp(line, field, n)) kb = std::atof(line + n + 1);
    std::fclose(f);
    return kb * 1024.0;
}

/// Resets the peak RSS (VmHWM) to the current RSS (Linux >= 4.0: write 5 to clear_refs).
void reset_peak() {
    if (std::FILE* f = std::fopen("/proc/self/clear_refs", "w")) {
        std::fputs("5", f);
        std::fclose(f);
    }
}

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
        reset_peak();
        const double start_rss = status_bytes("VmRSS:");
        const auto t0 = std::chrono::steady_clock::now();
        out.note = run(mesh);
        times.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
        out.peak_extra_bytes = std::max(out.peak_extra_bytes, status_bytes("VmHWM:") - start_rss);
        out.after = measure_hex_quality(mesh);
    }
    out.seconds = median(times);
    return out;
}

std::string cell(const Outcome& o) {
    char time[32];
    std::snprintf(time, sizeof time, o.seconds < 0.1 ? "%.3f s" : "%.2f s", o.seconds);
    char buf[160];
    if (o.after.inverted > 0)
        std::snprintf(buf, sizeof buf, "%s (%zu left inverted; %.3f / %.3f)", time, o.after.inverted, o.after.min_scaled_jacobian,
                      o.after.mean_scaled_jacobian);
    else
        std::snprintf(buf, sizeof buf, "%s (%.3f / %.3f)", time, o.after.min_scaled_jacobian, o.after.mean_scaled_jacobian);
    return buf;
}

}  // namespace

int main(int argc, char** argv) {
    int repeat = 3;
    int threads = 0;
    std::string only, only_config;
    bool quick = false;
    for (int i = 1; i < argc; ++i) {
        if (!std::strcmp(argv[i], "--repeat") && i + 1 < argc) repeat = std::max(1, std::atoi(argv[++i]));
        else if (!std::strcmp(argv[i], "--threads") && i + 1 < argc) threads = std::atoi(argv[++i]);
        else if (!std::strcmp(argv[i], "--only") && i + 1 < argc) only = argv[++i];
        else if (!std::strcmp(argv[i], "--config") && i + 1 < argc) only_config = argv[++i];
        else if (!std::strcmp(argv[i], "--quick")) quick = true;
        else {
            std::fprintf(stderr, "usage: opt_bench [--repeat K] [--threads T] [--only CASE] [--config untangle,ceres-untangle,lbfgs,smoothed-lbfgs,cholesky,cgnr,laplace,smart,sliding] [--quick]\n");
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

    // Configurations (columns). The trust-region solvers build one residual block per term and
    // run out of time or memory on the big cases: they are run up to a size.
    struct Config {
        std::string key, title;
        std::size_t max_hexes;
        std::function<std::string(HexMesh&)> run;
    };
    OptimizeOptions lbfgs;
    lbfgs.threads = threads;
    OptimizeOptions ceres_only = lbfgs;
    ceres_only.smoothing_start = false;
    OptimizeOptions smoothed = lbfgs;
    smoothed.smoothing_start = true;
    OptimizeOptions cholesky = lbfgs;
    cholesky.solver = SolverKind::trust_region;
    OptimizeOptions cgnr = cholesky;
    cgnr.linear_solver = TrustRegionLinearSolver::conjugate_gradients;
    auto fixed = [](auto body) {
        return [body](HexMesh& mesh) -> std::string {
            auto constraints = make_constraints(mesh, {});
            if (!constraints) return constraints.error().message;
            return body(mesh, *constraints);
        };
    };
    auto optimizer = [&](const OptimizeOptions& o, bool shape) {
        return fixed([o, shape](HexMesh& m, const VertexConstraints& k) {
            auto r = shape ? optimize(m, k, o) : untangle(m, k, o);
            return r ? r->termination : r.error().message;
        });
    };
    auto smoother = [&](SmoothMethod method) {
        return fixed([method](HexMesh& m, const VertexConstraints& k) {
            SmoothOptions so;
            so.method = method;
            auto r = smooth(m, k, so);
            return r ? r->termination : r.error().message;
        });
    };
    const TriangleSurface* sphere_surface = &*sphere;
    std::vector<Config> configs = {
        {"untangle", "untangle (Laplacian start, then L-BFGS if needed)", SIZE_MAX, optimizer(lbfgs, false)},
        {"ceres-untangle", "untangle, no smoothing start (the regularised schedule alone)", SIZE_MAX, optimizer(ceres_only, false)},
        {"lbfgs", "optimize, L-BFGS", SIZE_MAX, optimizer(lbfgs, true)},
        {"smoothed-lbfgs", "optimize, L-BFGS, from a Laplacian start", SIZE_MAX, optimizer(smoothed, true)},
        {"cholesky", "optimize, trust region + sparse Cholesky", 3000, optimizer(cholesky, true)},
        {"cgnr", "optimize, trust region + CGNR", 30000, optimizer(cgnr, true)},
        {"laplace", "Laplace", SIZE_MAX, smoother(SmoothMethod::laplacian)},
        {"smart", "smart Laplace", SIZE_MAX, smoother(SmoothMethod::smart_laplacian)},
        {"sliding", "optimize, L-BFGS, boundary sliding on the sphere", SIZE_MAX,
         [&, sphere_surface](HexMesh& m) -> std::string {
             ConstraintOptions co;
             co.boundary = BoundaryMode::surface;
             co.surface = sphere_surface;
             co.feature_angle_degrees = 0.0;
             auto k = make_constraints(m, co);
             if (!k) return k.error().message;
             auto r = optimize(m, *k, lbfgs);
             return r ? r->termination : r.error().message;
         }},
    };
    if (!only_config.empty())
        configs.erase(std::remove_if(configs.begin(), configs.end(),
                                     [&](const Config& c) { return ("," + only_config + ",").find("," + c.key + ",") == std::string::npos; }),
                      configs.end());

    std::printf("| mesh | hexes | inverted |");
    for (const Config& k : configs) std::printf(" %s |", k.title.c_str());
    std::printf("\n|---|---|---|");
    for (std::size_t i = 0; i < configs.size(); ++i) std::printf("---|");
    std::printf("\n");
    for (const Case& c : cases) {
        if (!only.empty() && c.name.find(only) == std::string::npos) continue;
        const HexQualityMeasures input = measure_hex_quality(c.make());
        std::printf("| %s | %zu | %zu |", c.name.c_str(), input.cells, input.inverted);
        for (const Config& k : configs) {
            std::string text = "—";
            if ((k.key != "sliding" || c.sphere) && input.cells <= k.max_hexes) {
                // The trust-region runs take minutes: once each.
            const bool slow = input.cells > 30000 || k.key == "cholesky" || k.key == "cgnr";
            const Outcome o = timed(c, slow ? 1 : repeat, k.run);
                text = cell(o);
                std::fprintf(stderr, "%s / %s: %s, %s; memory during the run %.0f bytes per hex\n", c.name.c_str(), k.key.c_str(), text.c_str(),
                             o.note.c_str(), o.peak_extra_bytes / static_cast<double>(input.cells));
            }
            std::printf(" %s |", text.c_str());
            std::fflush(stdout);
        }
        std::printf("\n");
        std::fflush(stdout);
    }
    return 0;
}
