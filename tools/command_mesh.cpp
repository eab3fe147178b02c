// hexsheet mesh: the surface -> hex pipeline (libsheet's surface_to_hex) with its summary.
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>
#include <system_error>

#include <unistd.h>

#include "cli_common.h"
#include "hexsheet/sheet/surface_to_hex.h"
#include "svg_histogram.h"

namespace hexsheet::cli {
namespace {

std::string fixed(double value, int digits) {
    std::ostringstream s;
    s << std::fixed << std::setprecision(digits) << value;
    return s.str();
}

std::string general(double value) {
    std::ostringstream s;
    s << std::setprecision(5) << value;
    return s.str();
}

nlohmann::json report_json(const SurfaceToHexReport& r, const std::string& input, const std::string& output) {
    const SurfaceDiagnosis& d = r.diagnosis;
    nlohmann::json stages = nlohmann::json::array();
    for (const StageReport& s : r.stages)
        stages.push_back({{"name", s.name}, {"seconds", s.seconds}, {"peak_rss_bytes", s.peak_rss_bytes}, {"detail", s.detail}});
    nlohmann::json genus = d.genus ? nlohmann::json(*d.genus) : nlohmann::json(nullptr);
    nlohmann::json out = {
        {"input", input},
        {"output", output},
        {"surface",
         {{"triangles", d.triangles}, {"vertices", d.vertices}, {"closed", d.closed()}, {"manifold", d.manifold()},
          {"boundary_edges", d.boundary_edges}, {"holes", d.holes}, {"non_manifold_edges", d.non_manifold_edges},
          {"non_manifold_vertices", d.non_manifold_vertices}, {"inconsistent_edges", d.inconsistent_edges},
          {"degenerate_triangles", d.degenerate_triangles}, {"self_intersecting_pairs", d.self_intersecting_pairs},
          {"components", d.components}, {"genus", genus}, {"flipped", r.flipped}, {"findings", d.findings()}}},
        {"notes", r.notes},
        {"size", r.size},
        {"background_hexes", r.background_hexes},
        {"refinement", {{"refined_cells", r.refined_cells}, {"transition_cells", r.transition_cells}, {"missed_triangles", r.missed_triangles}, {"short_points", r.short_points}}},
        {"crossed_hexes", r.crossed_hexes},
        {"inside_hexes", r.inside_hexes},
        {"gap_hexes", r.gap_hexes},
        {"wall_hexes", r.wall_hexes},
        {"walls_against_topology", r.walls_against_topology},
        {"staircase", {{"bumps_removed", r.bumps_removed}, {"dents_filled", r.dents_filled}}},
        {"repair", {{"added", r.repair_added}, {"removed", r.repair_removed}}},
        {"hexes", r.hexes},
        {"boundary_components", r.boundary_components},
        {"boundary_genus", r.boundary_genus},
        {"released_nodes", r.released_nodes},
        {"loosened_nodes", r.loosened_nodes},
        {"volume_correction", {{"scale", r.volume_correction_scale}, {"max_offset", r.volume_correction_offset}}},
        {"placed_inverted", r.placed_inverted},
        {"pinned_nodes", r.pinned_nodes},
        {"hole_nodes", r.hole_nodes},
        {"reoriented_triangles", r.reoriented_triangles},
        {"solid_hexes", r.solid_hexes},
        {"inverted", r.quality.inverted},
        {"min_scaled_jacobian", json_number(r.quality.min_scaled_jacobian)},
        {"mean_scaled_jacobian", json_number(r.quality.mean_scaled_jacobian)},
        {"acceptable_share", json_number(r.acceptable_share)},
        {"surface_volume", json_number(r.fidelity.surface_volume)},
        {"mesh_volume", json_number(r.fidelity.mesh_volume)},
        {"volume_change", json_number(r.fidelity.volume_change)},
        {"hausdorff", json_number(r.fidelity.hausdorff)},
        {"hausdorff_relative", json_number(r.fidelity.hausdorff_relative())},
        {"mesh_to_surface", json_number(r.fidelity.mesh_to_surface)},
        {"surface_to_mesh", json_number(r.fidelity.surface_to_mesh)},
        {"mesh_to_surface_at", {r.fidelity.mesh_to_surface_at.x, r.fidelity.mesh_to_surface_at.y, r.fidelity.mesh_to_surface_at.z}},
        {"surface_to_mesh_at", {r.fidelity.surface_to_mesh_at.x, r.fidelity.surface_to_mesh_at.y, r.fidelity.surface_to_mesh_at.z}},
        {"diagonal", json_number(r.fidelity.diagonal)},
        {"stages", stages},
        {"total_seconds", r.total_seconds},
        {"peak_rss_bytes", r.peak_rss_bytes},
    };
    if (r.optimizer) out["optimizer"] = {{"termination", r.optimizer->termination}, {"iterations", r.optimizer->iterations},
                                         {"untangle_rounds", r.optimizer->untangle_rounds},
                                         {"inverted_before", r.optimizer->before.inverted},
                                         {"min_scaled_jacobian_before", json_number(r.optimizer->before.min_scaled_jacobian)}};
    return out;
}

void print_summary(const SurfaceToHexReport& r, const std::string& input, const std::string& output) {
    const SurfaceDiagnosis& d = r.diagnosis;
    std::ostream& o = std::cout;
    o << "hexsheet mesh: " << input << " -> " << output << "\n";
    o << "  surface    " << d.triangles << " triangles, " << (d.closed() ? "closed" : "open") << ", " << (d.manifold() ? "manifold" : "non-manifold");
    if (d.genus) o << ", genus " << *d.genus;
    o << ", " << d.components << " component(s)" << (r.flipped ? ", flipped (was inside out)" : "") << "\n";
    for (const std::string& n : r.notes) o << "  note       " << n << "\n";
    o << "  grid       " << r.background_hexes << " hexes of size " << general(r.size);
    if (r.refined_cells > 0) o << " (" << r.refined_cells << " cubes refined in 27 at thin parts, " << r.transition_cells << " graded)";
    o << "; " << r.inside_hexes << " inside, " << r.crossed_hexes << " crossed; " << r.gap_hexes << " moved out to open gaps; " << r.wall_hexes << " moved in to hold thin walls; " << r.bumps_removed
      << " bumps removed, " << r.dents_filled << " dents filled; repair moved " << r.repair_added << " in, " << r.repair_removed << " out\n";
    o << "  result     " << r.hexes << " hexes";
    if (r.solid_hexes != r.hexes) o << " (" << r.solid_hexes << " of material 1)";
    o << "; boundary: " << r.boundary_components << " component(s), genus " << r.boundary_genus << "\n";
    o << "  quality    scaled Jacobian min " << fixed(r.quality.min_scaled_jacobian, 3) << ", mean " << fixed(r.quality.mean_scaled_jacobian, 3)
      << "; " << r.quality.inverted << " inverted; " << fixed(100.0 * r.acceptable_share, 1) << " % in Verdict's acceptable [0.5, 1]\n";
    o << "  volume     surface " << general(r.fidelity.surface_volume) << ", mesh " << general(r.fidelity.mesh_volume) << ", change "
      << fixed(100.0 * r.fidelity.volume_change, 3) << " %\n";
    o << "  hausdorff  " << fixed(100.0 * r.fidelity.hausdorff_relative(), 3) << " % of the bounding-box diagonal (mesh->surface "
      << fixed(100.0 * r.fidelity.mesh_to_surface / r.fidelity.diagonal, 3) << " %, surface->mesh "
      << fixed(100.0 * r.fidelity.surface_to_mesh / r.fidelity.diagonal, 3) << " %)\n";
    o << "  stage        seconds   peak MB\n";
    for (const StageReport& s : r.stages)
        o << "  " << std::left << std::setw(11) << s.name << std::right << std::setw(9) << fixed(s.seconds, 2) << std::setw(10)
          << fixed(static_cast<double>(s.peak_rss_bytes) / 1048576.0, 1) << "   " << s.detail << "\n";
    o << "  " << std::left << std::setw(11) << "total" << std::right << std::setw(9) << fixed(r.total_seconds, 2) << std::setw(10)
      << fixed(static_cast<double>(r.peak_rss_bytes) / 1048576.0, 1) << "\n";
}

}  // namespace

void register_mesh(CLI::App& app) {
    // The numeric defaults are the library's own (SurfaceToHexOptions), written once.
    static const SurfaceToHexOptions defaults;
    struct Options {
        std::string input, output, background, histogram, group = "winding", keep = "inside", objective = "mean-ratio", untangler = "regularized";
        double size = defaults.size, feature_angle = defaults.feature_angle_degrees, time_limit = defaults.optimizer.time_limit_seconds,
               tether = defaults.tether, tether_radius = defaults.tether_free_radius, cover = defaults.cover,
               cover_tolerance = defaults.cover_tolerance, cover_reach = defaults.cover_reach, quality_floor = defaults.quality_floor, loosen_reach = defaults.loosen_reach, refine_thin = defaults.refine_thin, refine_missed = defaults.refine_missed,
               retry_missed = defaults.retry_missed,
               refine_budget = defaults.refine_budget,
               staircase = defaults.staircase_reach, open_gaps = defaults.open_gaps, gap_walls = defaults.gap_walls, fill_walls = defaults.fill_walls;
        bool pin = defaults.pin_uncovered, hold_surface = !defaults.slide, own_size = defaults.optimizer.own_size,
             no_own_size_retry = !defaults.retry_in_own_size, no_own_size_untangle = !defaults.untangle_in_own_size;
        std::size_t cells = defaults.target_hexes;
        int iterations = defaults.optimizer.max_iterations, threads = defaults.threads, untangle_rounds = defaults.max_untangle_rounds,
            polish = defaults.optimizer.polish_iterations, lift = defaults.optimizer.lift_rounds;
        bool json = false, no_optimize = !defaults.optimize, no_self_intersection = !defaults.check_self_intersections,
             no_volume_correction = !defaults.correct_volume;
        WriteOptions write;
    };
    auto options = std::make_shared<Options>();
    CLI::App* command = app.add_subcommand(
        "mesh", "Mesh the inside of a closed triangle surface with hexes: overlay grid, per-hex grouping, two sheets, optimisation");
    command->add_option("surface", options->input, "Triangle surface: .off, .obj, .stl or .ply")->required();
    command->add_option("-o,--output", options->output, "Output hex mesh (format by extension: .vtu, .vtk, .msh, .mesh, .ovm, .inp, .exo)")->required();
    auto* cells = command->add_option("--cells", options->cells, "About this many hexes in the result")->check(CLI::PositiveNumber)->capture_default_str();
    auto* size = command->add_option("--size", options->size, "Edge length of the background cubes (instead of --cells)")->check(CLI::PositiveNumber);
    auto* background = command->add_option("--background", options->background, "A hex mesh to use as the background instead of a grid");
    size->excludes(cells);
    background->excludes(size);
    background->excludes(cells);
    command->add_option("--group", options->group,
                        "Which side a crossed hex joins: winding (centre's winding number > 1/2), fraction (9-sample mean), or the paper's "
                        "all-inside / all-outside")
        ->check(CLI::IsMember({"winding", "fraction", "all-inside", "all-outside"}))
        ->capture_default_str();
    command->add_option("--keep", options->keep, "inside: a solid mesh; both: the whole background, inside material 1, outside material 2")
        ->check(CLI::IsMember({"inside", "both"}))
        ->capture_default_str();
    command->add_option("--feature-angle", options->feature_angle,
                        "Boundary edges sharper than this (degrees) are curves nodes slide along; 0: all nodes slide on the surface")
        ->check(CLI::Range(0.0, 180.0))
        ->capture_default_str();
    command->add_option("--objective", options->objective, "Shape objective: mean-ratio, condition or scaled-jacobian")
        ->check(CLI::IsMember({"mean-ratio", "condition", "scaled-jacobian"}))
        ->capture_default_str();
    command->add_option("--untangler", options->untangler,
                        "Untangling objective of every optimisation run: regularized (eps in the mesh's length scale) or own-size "
                        "(each corner's eps in its own size; the hexes the release leaves inverted get it anyway, see "
                        "--no-own-size-untangle)")
        ->check(CLI::IsMember({"regularized", "own-size"}))
        ->capture_default_str();
    command->add_option("--iterations", options->iterations, "Solver iterations of the shape phase")->check(CLI::PositiveNumber)->capture_default_str();
    command->add_option("--polish", options->polish, "Iterations of the scaled-Jacobian polish (0: none)")
        ->check(CLI::NonNegativeNumber)
        ->capture_default_str();
    command->add_option("--lift", options->lift,
                        "Sweeps of the lift, a stage after the volume correction: nodes off the surface moved one at a time to raise the minimum scaled Jacobian of the hexes below 0.5 around them; the boundary stays (0: none)")
        ->check(CLI::NonNegativeNumber)
        ->capture_default_str();
    command->add_option("--untangle-rounds", options->untangle_rounds,
                        "Rounds of the untangling schedule with the nodes on the surface, before releasing nodes around hexes still inverted")
        ->check(CLI::PositiveNumber)
        ->capture_default_str();
    command->add_option("--time-limit", options->time_limit, "Stop optimising after this many seconds (0: no limit)")->check(CLI::NonNegativeNumber);
    command->add_option("--tether", options->tether,
                        "Weight of springs holding the surface nodes near where they were placed (0: they slide freely)")
        ->check(CLI::NonNegativeNumber);
    command->add_option("--tether-radius", options->tether_radius, "How far (in cells) a surface node slides before its tether pulls")
        ->check(CLI::NonNegativeNumber)
        ->capture_default_str();
    command->add_option("--cover", options->cover,
                        "Weight of the terms that keep the mesh covering every part of the surface while its nodes slide (0: none)")
        ->check(CLI::NonNegativeNumber)
        ->capture_default_str();
    command->add_option("--cover-tolerance", options->cover_tolerance,
                        "How far (in cells) the mesh may leave the surface's tangent plane at a point before the coverage terms pull")
        ->check(CLI::NonNegativeNumber)
        ->capture_default_str();
    command->add_option("--cover-reach", options->cover_reach,
                        "How far (in cells) the mesh may recede from a point of the surface before the coverage terms pull it back point "
                        "to point (0: never)")
        ->check(CLI::NonNegativeNumber)
        ->capture_default_str();
    command->add_option("--refine-thin", options->refine_thin,
                        "Refine the grid in 27 (conformal, graded) around the cells where the solid or a gap is thinner than this many "
                        "cells, so thin parts get cells of a third (experimental; 0: a uniform grid; not with --background or --keep "
                        "both)")
        ->check(CLI::NonNegativeNumber)
        ->capture_default_str();
    command->add_option("--refine-missed", options->refine_missed,
                        "Refine the grid in 27, as --refine-thin does, around the parts of the surface a uniform grid would miss by more "
                        "than this many cells (no cell inside the surface that near: a tail, a finger, an antler's tip; "
                        "experimental; 0: not; not with --background or --keep both)")
        ->check(CLI::NonNegativeNumber)
        ->capture_default_str();
    command->add_option("--retry-missed", options->retry_missed,
                        "On a uniform grid: when its solid (repaired, its islands dropped) misses parts of the surface by more than this "
                        "many cells, its optimised mesh falls that far short of points of the surface (a tip that receded) or keeps hexes "
                        "inverted, mesh again with the grid refined there and keep that mesh if it leaves fewer hexes "
                        "inverted, or as many and is closer to the surface without its minimum scaled Jacobian falling below both the "
                        "first's and 0.3, or at most 5 % farther with its minimum at 0.3 or above where the first's is below; where the first mesh is valid with a minimum of 0.3 or more and the refined one has hexes at "
                        "or below 0.3, mesh a third time with the grid refined around them too, and keep it by the same rule (0: never)")
        ->check(CLI::NonNegativeNumber)
        ->capture_default_str();
    command->add_option("--refine-budget", options->refine_budget,
                        "With --refine-thin: the hexes the refinement may add, as a share of --cells; the thin parts worth most area "
                        "per hex are refined first, so the rest of the model keeps cells near a uniform grid's size (experimental; 0: no limit)")
        ->check(CLI::NonNegativeNumber)
        ->capture_default_str();
    command->add_option("--quality-floor", options->quality_floor,
                        "Hexes still below this scaled Jacobian after optimising get their surface nodes let off the surface (still "
                        "tied to it) and are optimised again (0: never)")
        ->check(CLI::NonNegativeNumber)
        ->capture_default_str();
    command->add_option("--loosen-reach", options->loosen_reach,
                        "The same for the hexes where the mesh fell short of the surface by more than this many cells; undone, and not "
                        "tried again, if the mesh ends farther short anywhere (0: never)")
        ->check(CLI::NonNegativeNumber)
        ->capture_default_str();
    command->add_option("--staircase-reach", options->staircase,
                        "Remove one-cell bumps and fill one-cell dents of the staircase where the surface passes within this many cells of "
                        "the hex's centre (0: none)")
        ->check(CLI::NonNegativeNumber)
        ->capture_default_str();
    command->add_option("--open-gaps", options->open_gaps,
                        "Move outside the hexes that the middle of a gap or tunnel at most this many cells wide passes through, so the "
                        "mesh does not close over it (0: none; not with the paper's --group modes)")
        ->check(CLI::NonNegativeNumber)
        ->capture_default_str();
    command->add_option("--gap-walls", options->gap_walls, "Open a gap (--open-gaps) only where the solid on both sides of it is at least this many cells thick: opening "
                        "it between thinner parts would take their hexes away")
        ->check(CLI::NonNegativeNumber)
        ->capture_default_str();
    command->add_option("--fill-walls", options->fill_walls,
                        "Move inside the hexes that the middle of a wall or rod of the solid at most this many cells thick passes through, "
                        "so a wall thinner than the cells gets no holes; groups of them that would add a handle stay out, and the rest are kept only if "
                        "the repaired solid's boundary is no farther from the surface's genus and parts than without them, or if the solid "
                        "without them misses more of the surface by more than --retry-missed cells (1.25 where that is 0); then the model is "
                        "meshed again with them left out, and the mesh with them kept only if it leaves fewer hexes inverted, or as many and "
                        "is a fifth or more closer without a lower minimum (0: none; not with the paper's --group modes)")
        ->check(CLI::NonNegativeNumber)
        ->capture_default_str();
    command->add_flag("--own-size", options->own_size,
                      "Judge each hex in its own size (its mean edge length) while untangling and optimising, so hexes much smaller "
                      "than the mean are not collapsed by the untangling's regularisation (always on where --refine-thin refines the "
                      "grid)");
    command->add_flag("--no-own-size-retry", options->no_own_size_retry,
                      "When the optimisation leaves hexes inverted, do not optimise again from the placed nodes with each hex judged "
                      "in its own size (by default that second run is made, and kept if it leaves fewer inverted)");
    command->add_flag("--no-own-size-untangle", options->no_own_size_untangle,
                      "Leave the hexes still inverted after the surface nodes around them are released as they are (by default they "
                      "are untangled once more with each corner's determinant regularised in its own size, as untangle --untangler "
                      "own-size does)");
    command->add_flag("--pin-uncovered", options->pin,
                      "Before optimising, pin a node onto every part of the surface farther than half a cell from the mesh (experimental)");
    command->add_flag("--hold-surface-nodes", options->hold_surface,
                      "Keep the surface nodes where the placement put them while optimising (no sliding: no drift off thin parts)");
    command->add_flag("--no-optimize", options->no_optimize, "Stop after placing the nodes on the surface");
    command->add_flag("--no-volume-correction", options->no_volume_correction,
                      "Leave the boundary nodes on the surface (the faces, chords of a curved surface, then lose or gain volume)");
    command->add_flag("--no-self-intersection-test", options->no_self_intersection, "Skip the surface's self-intersection test");
    command->add_option("--threads", options->threads, "Threads (0: all)")->check(CLI::NonNegativeNumber)->capture_default_str();
    command->add_option("--histogram", options->histogram, "Also draw the scaled-Jacobian distribution to this SVG file");
    command->add_flag("--json", options->json, "Print the summary as JSON");
    add_write_options(*command, options->write);
    command->callback([options]() {
        auto surface = TriangleSurface::read(options->input);
        if (!surface) throw Failure{exit_bad_input, surface.error().message};
        SurfaceToHexOptions so;
        so.size = options->size;
        so.target_hexes = options->cells;
        so.group = options->group == "fraction"      ? GroupRule::fraction
                   : options->group == "all-inside"  ? GroupRule::all_inside
                   : options->group == "all-outside" ? GroupRule::all_outside
                                                     : GroupRule::winding;
        so.keep = options->keep == "both" ? KeepSides::both : KeepSides::inside;
        so.feature_angle_degrees = options->feature_angle;
        so.optimize = !options->no_optimize;
        so.optimizer.objective = options->objective == "condition"         ? ShapeObjective::condition
                                 : options->objective == "scaled-jacobian" ? ShapeObjective::scaled_jacobian
                                                                           : ShapeObjective::mean_ratio;
        so.optimizer.untangle_objective = options->untangler == "own-size" ? UntangleObjective::own_size : UntangleObjective::regularized;
        so.optimizer.max_iterations = options->iterations;
        so.max_untangle_rounds = options->untangle_rounds;
        so.optimizer.polish_iterations = options->polish;
        so.optimizer.lift_rounds = options->lift;
        so.optimizer.time_limit_seconds = options->time_limit;
        so.optimizer.progress = !global_options().quiet;
        so.optimizer.own_size = options->own_size;
        so.retry_in_own_size = !options->no_own_size_retry;
        so.untangle_in_own_size = !options->no_own_size_untangle;
        so.check_self_intersections = !options->no_self_intersection;
        so.correct_volume = !options->no_volume_correction;
        so.tether = options->tether;
        so.tether_free_radius = options->tether_radius;
        so.cover = options->cover;
        so.cover_tolerance = options->cover_tolerance;
        so.cover_reach = options->cover_reach;
        so.quality_floor = options->quality_floor;
        so.refine_thin = options->refine_thin;
        so.refine_missed = options->refine_missed;
        so.retry_missed = options->retry_missed;
        so.refine_budget = options->refine_budget;
        so.loosen_reach = options->loosen_reach;
        so.pin_uncovered = options->pin;
        so.staircase_reach = options->staircase;
        so.open_gaps = options->open_gaps;
        so.gap_walls = options->gap_walls;
        so.fill_walls = options->fill_walls;
        so.slide = !options->hold_surface;
        so.threads = options->threads;
        if (!global_options().quiet) so.progress = [](std::string_view line) { progress(std::string(line)); };
        std::optional<ImportedMesh> background;
        if (!options->background.empty()) {
            background = load_mesh(options->background);
            so.background = &background->mesh;
        }
        if (const auto declared = declared_face_count(options->input); declared && *declared > surface->triangles().size())
            progress("note: " + options->input + " declares " + std::to_string(*declared) + " faces; " +
                     std::to_string(*declared - surface->triangles().size()) +
                     " were dropped on reading (non-manifold or inconsistently oriented), leaving holes the winding number bridges");
        auto result = surface_to_hex(*surface, so);
        if (!result) throw Failure{exit_failed, options->input + ": " + result.error().message};
        save_volume(options->output, from_mesh(result->mesh), options->write);
        const SurfaceToHexReport& r = result->report;
        if (!options->histogram.empty()) {
            std::vector<double> sj;
            const auto values = *result->mesh.find_property<Cell, double>("scaled_jacobian");
            for (Cell c : result->mesh.cells()) sj.push_back(values[c]);
            HistogramOptions ho;
            ho.title = "Scaled Jacobian: " + std::filesystem::path(options->input).filename().string() + ", " + std::to_string(r.hexes) + " hexes";
            const std::string svg = scaled_jacobian_histogram_svg(sj, ho);
            // Through a temporary file in the same folder, renamed: never a half-written SVG.
            const std::filesystem::path target(options->histogram);
            const std::filesystem::path temporary = target.string() + ".tmp-" + std::to_string(::getpid());
            std::ofstream file(temporary, std::ios::binary);
            file << svg;
            file.close();
            std::error_code ec;
            if (!file) {
                std::filesystem::remove(temporary, ec);
                throw Failure{exit_failed, "--histogram: cannot write " + options->histogram};
            }
            std::filesystem::rename(temporary, target, ec);
            if (ec) {
                std::filesystem::remove(temporary, ec);
                throw Failure{exit_failed, "--histogram: cannot write " + options->histogram + ": " + ec.message()};
            }
        }
        if (options->json) print_json(report_json(r, options->input, options->output));
        else print_summary(r, options->input, options->output);
        if (r.quality.inverted > 0) {
            // Where the surface is not sound (open, self-intersecting, ...), say which way it is not.
            std::string surface_state;
            for (const std::string& f : r.diagnosis.findings())
                if (f.rfind("not ready to mesh: ", 0) == 0)
                    surface_state = "; " + options->input + " is not ready to mesh (" + f.substr(19) + "): repaired first, it may give a valid mesh";
            throw Failure{exit_failed, std::to_string(r.quality.inverted) + " hex(es) are inverted in " + options->output +
                                           " (written: the least tangled state found)" + surface_state};
        }
    });
}

}  // namespace hexsheet::cli
