// The vertex-by-vertex max-min pass: see max_min_pass.h.
#include "max_min_pass.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "hexsheet/hex/quality_hex.h"
#include "hexsheet/opt/hex_quality_measures.h"
#include "hexsheet/opt/optimize.h"

namespace hexsheet::opt_detail {
namespace {

/// Verdict's scaled Jacobian, with a degenerate hex (its 1e30 sentinel, or NaN) the worst.
double quality(const HexMesh& mesh, Cell c) {
    const double sj = hex_scaled_jacobian(mesh.cell_points(c));
    return sj <= 1.0 + 1e-9 ? sj : -std::numeric_limits<double>::infinity();
}

double worst_around(const HexMesh& mesh, Vertex v) {
    double worst = std::numeric_limits<double>::infinity();
    for (Cell c : mesh.vertex_cells(v)) worst = std::min(worst, quality(mesh, c));
    return worst;
}

/// The mean length of the edges at v: the scale of its first trial step.
double edge_scale(const HexMesh& mesh, Vertex v) {
    double sum = 0.0;
    int n = 0;
    for (Edge e : mesh.vertex_edges(v)) {
        const auto& [a, b] = mesh.edge_vertices(e);
        sum += length(mesh.position(a) - mesh.position(b));
        ++n;
    }
    return n > 0 ? sum / n : 0.0;
}

}  // namespace

MaxMinResult lift_worst_hexes(HexMesh& mesh, const VertexConstraints& constraints, std::span<const Vertex> movable, double threshold, int rounds) {
    MaxMinResult result;
    std::vector<char> may_move(mesh.vertex_slots(), 0);
    for (Vertex v : movable)
        if (mesh.is_live(v) && constraints.role(v) == VertexRole::free && !constraints.keeps_covering(v)) may_move[static_cast<std::size_t>(v.idx())] = 1;
    std::vector<char> moved_ever(mesh.vertex_slots(), 0);
    // The first sweep: every movable vertex of a hex below the threshold.
    std::vector<char> queued(mesh.vertex_slots(), 0);
    for (Cell c : mesh.cells())
        if (quality(mesh, c) < threshold)
            for (Vertex v : mesh.cell_vertices(c)) queued[static_cast<std::size_t>(v.idx())] = may_move[static_cast<std::size_t>(v.idx())];
    const std::array<Vec3, 6> directions = {Vec3{1, 0, 0}, Vec3{-1, 0, 0}, Vec3{0, 1, 0}, Vec3{0, -1, 0}, Vec3{0, 0, 1}, Vec3{0, 0, -1}};
    constexpr int halvings = 12;   // down to 0.1 / 4096 of the edges at the vertex
    constexpr int max_moves = 50;  // per vertex and sweep
    for (int round = 0; round < rounds; ++round) {
        std::vector<Vertex> sweep;
        for (std::size_t i = 0; i < queued.size(); ++i)
            if (queued[i]) sweep.emplace_back(static_cast<std::int32_t>(i));
        std::fill(queued.begin(), queued.end(), 0);
        if (sweep.empty()) break;
        for (Vertex v : sweep) {
            double best = worst_around(mesh, v);
            if (!(best < threshold)) continue;
            double step = 0.1 * edge_scale(mesh, v);
            int moves_here = 0;
            for (int h = 0; h < halvings && step > 0.0 && moves_here < max_moves;) {
                const Vec3 from = mesh.position(v);
                Vec3 best_point = from;
                bool found = false;
                for (const Vec3& d : directions) {
                    const Vec3 trial = from + step * d;
                    mesh.set_position(v, trial);
                    const double q = worst_around(mesh, v);
                    if (q > best + 1e-12) {
                        best = q;
                        best_point = trial;
                        found = true;
                    }
                }
                mesh.set_position(v, best_point);
                if (found) {
                    ++result.moves;
                    ++moves_here;
                } else {
                    step *= 0.5;
                    ++h;
                }
                if (best >= threshold) break;
            }
            if (moves_here == 0) continue;
            if (!moved_ever[static_cast<std::size_t>(v.idx())]) {
                moved_ever[static_cast<std::size_t>(v.idx())] = 1;
                ++result.vertices;
            }
            // Its hexes changed: their other vertices may now move further.
            for (Cell c : mesh.vertex_cells(v))
                if (quality(mesh, c) < threshold)
                    for (Vertex w : mesh.cell_vertices(c)) queued[static_cast<std::size_t>(w.idx())] |= may_move[static_cast<std::size_t>(w.idx())];
        }
    }
    return result;
}

}  // namespace hexsheet::opt_detail

namespace hexsheet {

LiftSummary lift_worst_hexes(HexMesh& mesh, const VertexConstraints& constraints, double threshold, int rounds) {
    if (constraints.roles().size() != mesh.vertex_slots())
        throw std::invalid_argument("lift_worst_hexes: the constraints were made for a mesh with " + std::to_string(constraints.roles().size()) +
                                    " vertex slots, this mesh has " + std::to_string(mesh.vertex_slots()));
    const auto t0 = std::chrono::steady_clock::now();
    LiftSummary summary;
    summary.min_before = measure_hex_quality(mesh).min_scaled_jacobian;
    std::vector<Vertex> all;
    all.reserve(mesh.vertex_count());
    for (Vertex v : mesh.vertices()) all.push_back(v);
    const opt_detail::MaxMinResult r = opt_detail::lift_worst_hexes(mesh, constraints, all, threshold, rounds);
    summary.moves = r.moves;
    summary.vertices = r.vertices;
    summary.min_after = r.moves > 0 ? measure_hex_quality(mesh).min_scaled_jacobian : summary.min_before;
    summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return summary;
}

}  // namespace hexsheet
