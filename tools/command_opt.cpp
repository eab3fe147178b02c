// libopt as subcommands: untangle, optimize, smooth. Each reads a hex mesh, moves vertices,
// writes the mesh with a `scaled_jacobian` cell array and prints a summary.
#include <iostream>
#include <memory>
#include <optional>

#include "cli_common.h"
#include "hexsheet/hex/quality_hex.h"
#include "hexsheet/opt/optimize.h"
#include "hexsheet/opt/smooth.h"
#include "hexsheet/opt/triangle_surface.h"

namespace hexsheet::cli {

namespace {

/// How the boundary is held, shared by the three commands.
struct BoundaryOptions {
    bool fix_boundary = false;
    bool slide_boundary = false;
    std::string surface;
    std::string fixed_file;
    double feature_angle = 35.0;
};

void add_boundary_options(CLI::App& command, BoundaryOptions& o) {
    auto* fix = command.add_flag("--fix-boundary", o.fix_boundary, "Hold every boundary vertex (the default)");
    auto* surface = command.add_option("--surface", o.surface, "Boundary vertices slide on this triangle surface (OFF, OBJ, STL, PLY)");
    auto* slide = command.add_flag("--slide-boundary", o.slide_boundary, "Boundary vertices slide on the mesh's own boundary surface");
    fix->excludes(surface)->excludes(slide);
    surface->excludes(slide);
    command.add_option("--feature-angle", o.feature_angle,
                       "With a sliding boundary: boundary edges sharper than this (degrees) are feature curves their vertices slide along; 0: none")
        ->check(CLI::Range(0.0, 180.0))
        ->capture_default_str();
    command.add_option("--fixed", o.fixed_file, "File of vertex indices to hold, one per line (a point-data array 'fixed' is honoured too)");
}

struct Constraints {
    std::unique_ptr<TriangleSurface> surface;  // kept alive for the constraints
    VertexConstraints constraints;
};

Constraints make_cli_constraints(const HexMesh& mesh, const BoundaryOptions& o) {
    ConstraintOptions co;
    Constraints out;
    if (!o.surface.empty()) {
        auto surface = TriangleSurface::read(o.surface);
        if (!surface) throw Failure{exit_bad_input, surface.error().message};
        out.surface = std::make_unique<TriangleSurface>(std::move(surface).value());
        co.boundary = BoundaryMode::surface;
        co.surface = out.surface.get();
    } else if (o.slide_boundary) {
        co.boundary = BoundaryMode::surface;
    }
    co.feature_angle_degrees = o.feature_angle;
    if (!o.fixed_file.empty())
        for (std::int32_t i : read_index_list(o.fixed_file, mesh.vertex_slots(), "vertex")) co.fixed.push_back(Vertex(i));
    auto constraints = make_constraints(mesh, co);
    if (!constraints) throw Failure{exit_bad_input, constraints.error().message};
    out.constraints = std::move(constraints).value();
    return out;
}

nlohmann::json measures_json(const HexQualityMeasures& q) {
    return {{"hexes", q.cells},
            {"inverted", q.inverted},
            {"min_scaled_jacobian", json_number(q.min_scaled_jacobian)},
            {"mean_scaled_jacobian", json_number(q.mean_scaled_jacobian)},
            {"max_condition", json_number(q.max_condition)},
            {"mean_condition", json_number(q.mean_condition)}};
}

/// Writes the mesh with its scaled Jacobian per hex as cell data.
void write_result(HexMesh& mesh, const std::string& output, const WriteOptions& write) {
    auto sj = mesh.find_property<Cell, double>("scaled_jacobian");
    Property<Cell, double> values = sj ? *sj : mesh.add_property<Cell, double>("scaled_jacobian", 0.0);
    for (Cell c : mesh.cells()) values[c] = hex_scaled_jacobian(mesh.cell_points(c));
    save_volume(output, from_mesh(mesh), write);
}

nlohmann::json optimize_json(const std::string& operation, const OptimizeSummary& s, const std::string& output) {
    nlohmann::json still = nlohmann::json::array();
    for (Cell c : s.still_inverted) still.push_back(c.idx());
    return {{"operation", operation},
            {"before", measures_json(s.before)},
            {"after", measures_json(s.after)},
            {"vertices", {{"free", s.free_vertices}, {"surface", s.surface_vertices}, {"curve", s.curve_vertices}, {"fixed", s.fixed_vertices}}},
            {"optimized_hexes", s.optimized_cells},
            {"untangle_rounds", s.untangle_rounds},
            {"iterations", s.iterations},
            {"objective_before", json_number(s.objective_before)},
            {"objective_after", json_number(s.objective_after)},
            {"seconds", {{"untangle", s.untangle_seconds}, {"shape", s.shape_seconds}, {"total", s.total_seconds}}},
            {"termination", s.termination},
            {"still_inverted", still},
            {"output", output}};
}

/// Prints the summary; a mesh left with inverted hexes is written (it is the best state found)
/// but the command fails, naming the first of them.
void report_optimize(const std::string& operation, const OptimizeSummary& s, const std::string& output, bool json) {
    if (json) print_json(optimize_json(operation, s, output));
    else std::cout << operation << ": " << s.brief_report() << "\nwrote " << output << "\n";
    if (!s.still_inverted.empty()) {
        std::string first;
        for (std::size_t i = 0; i < s.still_inverted.size() && i < 10; ++i) first += (i ? ", " : "") + std::to_string(s.still_inverted[i].idx());
        throw Failure{exit_failed, operation + ": " + std::to_string(s.still_inverted.size()) + " hex(es) still inverted (cells " + first +
                                       (s.still_inverted.size() > 10 ? ", ..." : "") + "); the mesh written is the least tangled state found"};
    }
}

struct SolverOptions {
    std::string solver = "lbfgs";
    std::string linear_solver = "cholesky";
    std::string untangler = "regularized";
    double time_limit = 0.0;
    int threads = 0;
    bool own_size = false;
};

void add_solver_options(CLI::App& command, SolverOptions& o) {
    command.add_option("--solver", o.solver, "Ceres minimiser: lbfgs (line search, low memory) or trust-region (Levenberg-Marquardt)")
        ->check(CLI::IsMember({"lbfgs", "trust-region"}))
        ->capture_default_str();
    command.add_option("--linear-solver", o.linear_solver, "Linear solver of the trust region: cholesky (sparse, SuiteSparse) or cg (CGNR)")
        ->check(CLI::IsMember({"cholesky", "cg"}))
        ->capture_default_str();
    command.add_option("--untangler", o.untangler,
                       "Untangling objective: regularized (shrinking eps, in the mesh's length scale), own-size (the same with each corner's "
                       "eps in its own size: crushed inverted hexes are pushed apart, not left collapsed) or knupp (Knupp's untangle metric)")
        ->check(CLI::IsMember({"regularized", "own-size", "knupp"}))
        ->capture_default_str();
    command.add_option("--time-limit", o.time_limit, "Stop after this many seconds (0: no limit)")->check(CLI::NonNegativeNumber)->capture_default_str();
    command.add_option("--threads", o.threads, "Threads (0: all)")->check(CLI::NonNegativeNumber)->capture_default_str();
    command.add_flag("--own-size", o.own_size,
                     "Judge each hex in its own size (its mean edge length), for graded meshes: small hexes are then not collapsed by "
                     "the untangling's regularisation");
}

/// What untangle and optimize share: read the mesh, make the constraints, run, write, report.
void run_optimizer(const std::string& operation, const std::string& doing, const std::string& detail, const std::string& input, const std::string& output,
                   const BoundaryOptions& boundary, const OptimizeOptions& options, const WriteOptions& write, bool json) {
    ImportedMesh imported = load_mesh(input);
    HexMesh& mesh = imported.mesh;
    Constraints c = make_cli_constraints(mesh, boundary);
    progress(doing + " " + std::to_string(mesh.cell_count()) + " hexes" + detail);
    auto summary = operation == "untangle" ? untangle(mesh, c.constraints, options) : optimize(mesh, c.constraints, options);
    if (!summary) throw Failure{exit_failed, summary.error().message};
    write_result(mesh, output, write);
    report_optimize(operation, *summary, output, json);
}

void apply_solver_options(const SolverOptions& in, OptimizeOptions& out) {
    out.solver = in.solver == "trust-region" ? SolverKind::trust_region : SolverKind::lbfgs;
    out.linear_solver = in.linear_solver == "cg" ? TrustRegionLinearSolver::conjugate_gradients : TrustRegionLinearSolver::sparse_cholesky;
    out.untangle_objective = in.untangler == "knupp"      ? UntangleObjective::knupp
                             : in.untangler == "own-size" ? UntangleObjective::own_size
                                                          : UntangleObjective::regularized;
    out.time_limit_seconds = in.time_limit;
    out.threads = in.threads;
    out.own_size = in.own_size;
    out.progress = !global_options().quiet;
}

}  // namespace

void register_untangle(CLI::App& app) {
    struct Options { std::string input, output; BoundaryOptions boundary; SolverOptions solver; int rounds = 60; bool json = false; WriteOptions write; };
    auto options = std::make_shared<Options>();
    CLI::App* command = app.add_subcommand("untangle", "Move vertices until no hex is inverted (Ceres; the boundary held or sliding)");
    command->add_option("mesh", options->input, "Input hex mesh")->required();
    command->add_option("-o,--output", options->output, "Output mesh")->required();
    add_boundary_options(*command, options->boundary);
    add_solver_options(*command, options->solver);
    command->add_option("--rounds", options->rounds, "Rounds of the untangling schedule")->check(CLI::PositiveNumber)->capture_default_str();
    command->add_flag("--json", options->json, "Print a JSON summary");
    add_write_options(*command, options->write);
    command->callback([options]() {
        OptimizeOptions oo;
        apply_solver_options(options->solver, oo);
        oo.max_untangle_rounds = options->rounds;
        run_optimizer("untangle", "untangling", "", options->input, options->output, options->boundary, oo, options->write, options->json);
    });
}

void register_optimize(CLI::App& app) {
    struct Options {
        std::string input, output, objective = "mean-ratio";
        BoundaryOptions boundary;
        SolverOptions solver;
        double threshold = 0.0;
        int rings = 2, iterations = 400, polish = 50, lift = OptimizeOptions{}.lift_rounds;
        bool json = false;
        WriteOptions write;
    };
    auto options = std::make_shared<Options>();
    CLI::App* command = app.add_subcommand("optimize", "Untangle when needed, then improve hex shapes (condition number or mean ratio, Ceres)");
    command->add_option("mesh", options->input, "Input hex mesh")->required();
    command->add_option("-o,--output", options->output, "Output mesh")->required();
    command->add_option("--objective", options->objective, "Shape objective per hex corner: mean-ratio, condition or scaled-jacobian")
        ->check(CLI::IsMember({"mean-ratio", "condition", "scaled-jacobian"}))
        ->capture_default_str();
    add_boundary_options(*command, options->boundary);
    add_solver_options(*command, options->solver);
    command->add_option("--threshold", options->threshold, "Local mode: optimise only hexes with scaled Jacobian below this, plus --rings layers")
        ->check(CLI::Range(0.0, 1.0));
    command->add_option("--rings", options->rings, "Layers of hexes around the bad ones in local mode")->check(CLI::NonNegativeNumber)->capture_default_str();
    command->add_option("--iterations", options->iterations, "Solver iterations of the shape phase")->check(CLI::PositiveNumber)->capture_default_str();
    command->add_option("--polish", options->polish, "Iterations of the scaled-Jacobian polish (0: none)")->check(CLI::NonNegativeNumber)->capture_default_str();
    command->add_option("--lift", options->lift,
                        "Sweeps of the last phase: interior vertices moved one at a time to raise the minimum scaled Jacobian of the hexes below 0.5 around them (0: none)")
        ->check(CLI::NonNegativeNumber)
        ->capture_default_str();
    command->add_flag("--json", options->json, "Print a JSON summary");
    add_write_options(*command, options->write);
    command->callback([options]() {
        OptimizeOptions oo;
        apply_solver_options(options->solver, oo);
        oo.objective = options->objective == "condition"         ? ShapeObjective::condition
                       : options->objective == "scaled-jacobian" ? ShapeObjective::scaled_jacobian
                                                                 : ShapeObjective::mean_ratio;
        oo.local_threshold = options->threshold;
        oo.rings = options->rings;
        oo.max_iterations = options->iterations;
        oo.polish_iterations = options->polish;
        oo.lift_rounds = options->lift;
        run_optimizer("optimize", "optimising", " (" + options->objective + ")", options->input, options->output, options->boundary, oo,
                      options->write, options->json);
    });
}

void register_smooth(CLI::App& app) {
    struct Options {
        std::string input, output, method = "smart-laplacian";
        BoundaryOptions boundary;
        int iterations = 100;
        double relaxation = 1.0, tolerance = 1e-4;
        bool json = false;
        WriteOptions write;
    };
    auto options = std::make_shared<Options>();
    CLI::App* command = app.add_subcommand("smooth", "Smooth vertex positions without a solver (Laplacian, smart Laplacian, centroidal area)");
    command->add_option("mesh", options->input, "Input hex mesh")->required();
    command->add_option("-o,--output", options->output, "Output mesh")->required();
    command->add_option("--method", options->method,
                        "laplacian, smart-laplacian (a move only if no incident hex gets worse) or centroidal-area (boundary quads within the surface)")
        ->check(CLI::IsMember({"laplacian", "smart-laplacian", "centroidal-area"}))
        ->capture_default_str();
    add_boundary_options(*command, options->boundary);
    command->add_option("--iterations", options->iterations, "Sweeps at most")->check(CLI::PositiveNumber)->capture_default_str();
    command->add_option("--relaxation", options->relaxation, "Fraction of each move taken (below 1 damps oscillation on closed surfaces)")
        ->check(CLI::Range(0.01, 1.0))
        ->capture_default_str();
    command->add_option("--tolerance", options->tolerance, "Stop when no vertex moves more than this fraction of the mean edge length")
        ->check(CLI::PositiveNumber)
        ->capture_default_str();
    command->add_flag("--json", options->json, "Print a JSON summary");
    add_write_options(*command, options->write);
    command->callback([options]() {
        ImportedMesh imported = load_mesh(options->input);
        HexMesh& mesh = imported.mesh;
        if (options->method == "centroidal-area" && !options->boundary.slide_boundary && options->boundary.surface.empty())
            throw Failure{exit_bad_input, "smooth --method centroidal-area moves boundary vertices: give --surface SURF or --slide-boundary"};
        Constraints c = make_cli_constraints(mesh, options->boundary);
        SmoothOptions so;
        so.method = options->method == "laplacian"         ? SmoothMethod::laplacian
                    : options->method == "centroidal-area" ? SmoothMethod::centroidal_area
                                                           : SmoothMethod::smart_laplacian;
        so.max_iterations = options->iterations;
        so.relaxation = options->relaxation;
        so.tolerance = options->tolerance;
        progress("smoothing " + std::to_string(mesh.cell_count()) + " hexes (" + options->method + ")");
        auto summary = smooth(mesh, c.constraints, so);
        if (!summary) throw Failure{exit_failed, summary.error().message};
        write_result(mesh, options->output, options->write);
        if (options->json)
            print_json({{"operation", "smooth"},
                        {"method", options->method},
                        {"before", measures_json(summary->before)},
                        {"after", measures_json(summary->after)},
                        {"iterations", summary->iterations},
                        {"moved_vertices", summary->moved_vertices},
                        {"seconds", summary->seconds},
                        {"termination", summary->termination},
                        {"output", options->output}});
        else std::cout << summary->brief_report() << "\nwrote " << options->output << "\n";
    });
}

}  // namespace hexsheet::cli
