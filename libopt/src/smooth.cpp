// The solver-free smoothers: Laplacian (Jacobi), smart Laplacian (Gauss-Seidel with a per-hex
// scaled-Jacobian guard) and centroidal-area smoothing of the boundary quads.
//
// All three work on a copy of the positions indexed by vertex slot and write the moved vertices
// back at the end. Adjacency is flattened once into CSR arrays (vertex -> smoothing neighbours,
// vertex -> (cell, corner), vertex -> boundary quads), so the sweeps allocate nothing.
#include "hexsheet/opt/smooth.h"

#include "hexsheet/hex/quality_summary.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <vector>

#include "hexsheet/hex/quality_hex.h"

namespace hexsheet {
namespace {

using Clock = std::chrono::steady_clock;

std::size_t slot(Vertex v) { return static_cast<std::size_t>(v.idx()); }

bool is_finite(const Vec3& p) { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z); }

/// Rows of int32 entries, one row per vertex slot.
struct Csr {
    std::vector<std::int32_t> start;  // slots + 1
    std::vector<std::int32_t> items;

    std::size_t row_begin(std::size_t row) const { return static_cast<std::size_t>(start[row]); }
    std::size_t row_end(std::size_t row) const { return static_cast<std::size_t>(start[row + 1]); }
    bool row_empty(std::size_t row) const { return start[row] == start[row + 1]; }
};

Vertex other_end(const HexMesh& mesh, Edge e, Vertex v) {
    const auto& ends = mesh.edge_vertices(e);
    return ends[0] == v ? ends[1] : ends[0];
}

bool on_feature_or_corner(VertexRole r) { return r == VertexRole::curve || r == VertexRole::fixed; }

/// The Laplacian neighbours of every live vertex: all edge neighbours (free), neighbours along
/// boundary edges (surface), neighbours along boundary edges that are curve or fixed vertices
/// themselves, i.e. the vertex's neighbours on its feature curve (curve; if there is none, all
/// boundary-edge neighbours, the projection keeps it on its curve anyway), none (fixed).
Csr laplacian_neighbours(const HexMesh& mesh, const VertexConstraints& constraints) {
    const std::size_t slots = mesh.vertex_slots();
    Csr csr;
    csr.start.assign(slots + 1, 0);
    csr.items.reserve(mesh.edge_count() * 2);
    for (std::size_t i = 0; i < slots; ++i) {
        const Vertex v(static_cast<std::int32_t>(i));
        csr.start[i] = static_cast<std::int32_t>(csr.items.size());
        if (mesh.is_deleted(v)) continue;
        const VertexRole role = constraints.role(v);
        if (role == VertexRole::fixed) continue;
        const std::size_t row_start = csr.items.size();
        for (Edge e : mesh.vertex_edges(v)) {
            if (role != VertexRole::free && !mesh.is_boundary(e)) continue;
            const Vertex w = other_end(mesh, e, v);
            if (role == VertexRole::curve && !on_feature_or_corner(constraints.role(w))) continue;
            csr.items.push_back(w.idx());
        }
        if (role == VertexRole::curve && csr.items.size() == row_start) {
            for (Edge e : mesh.vertex_edges(v))
                if (mesh.is_boundary(e)) csr.items.push_back(other_end(mesh, e, v).idx());
        }
    }
    csr.start[slots] = static_cast<std::int32_t>(csr.items.size());
    return csr;
}

/// vertex -> cell * 8 + corner, for every live vertex.
Csr vertex_cell_corners(const HexMesh& mesh) {
    const std::size_t slots = mesh.vertex_slots();
    Csr csr;
    csr.start.assign(slots + 1, 0);
    csr.items.reserve(mesh.cell_count() * 8);
    for (std::size_t i = 0; i < slots; ++i) {
        const Vertex v(static_cast<std::int32_t>(i));
        csr.start[i] = static_cast<std::int32_t>(csr.items.size());
        if (mesh.is_deleted(v)) continue;
        const auto cells = mesh.vertex_cells(v);
        for (auto it = cells.begin(); it != cells.end(); ++it) csr.items.push_back((*it).idx() * 8 + it.local_index());
    }
    csr.start[slots] = static_cast<std::int32_t>(csr.items.size());
    return csr;
}

/// The boundary quads (vertex slots, outward orientation) and vertex -> quad index.
struct BoundaryQuads {
    std::vector<std::array<std::int32_t, 4>> quads;
    Csr of_vertex;
};

BoundaryQuads boundary_quads(const HexMesh& mesh) {
    BoundaryQuads b;
    std::vector<std::int32_t> count(mesh.vertex_slots() + 1, 0);
    for (Face f : mesh.faces()) {
        if (!mesh.is_boundary(f)) continue;
        const auto q = mesh.halfface_vertices(mesh.boundary_halfface(f));
        b.quads.push_back({q[0].idx(), q[1].idx(), q[2].idx(), q[3].idx()});
        for (Vertex v : q) ++count[slot(v) + 1];
    }
    for (std::size_t i = 1; i < count.size(); ++i) count[i] += count[i - 1];
    b.of_vertex.start = count;
    b.of_vertex.items.resize(static_cast<std::size_t>(count.back()));
    for (std::size_t k = 0; k < b.quads.size(); ++k)
        for (std::int32_t v : b.quads[k]) b.of_vertex.items[static_cast<std::size_t>(count[static_cast<std::size_t>(v)]++)] = static_cast<std::int32_t>(k);
    return b;
}

Vec3 mean_of_row(const Csr& neighbours, std::size_t row, const std::vector<Vec3>& pos) {
    Vec3 sum;
    for (std::size_t k = neighbours.row_begin(row); k < neighbours.row_end(row); ++k) sum += pos[static_cast<std::size_t>(neighbours.items[k])];
    return sum / static_cast<double>(neighbours.row_end(row) - neighbours.row_begin(row));
}

/// Area-weighted mean of the centroids (vertex means) of the vertex's boundary quads. A quad's
/// area is half the norm of its diagonals' cross product: exact for a planar quad, the usual
/// estimate for a warped one. Zero total area gives NaN, which leaves the vertex alone.
Vec3 area_weighted_centroid(const BoundaryQuads& b, std::size_t row, const std::vector<Vec3>& pos) {
    Vec3 weighted;
    double total_area = 0.0;
    for (std::size_t k = b.of_vertex.row_begin(row); k < b.of_vertex.row_end(row); ++k) {
        const auto& q = b.quads[static_cast<std::size_t>(b.of_vertex.items[k])];
        const Vec3& p0 = pos[static_cast<std::size_t>(q[0])];
        const Vec3& p1 = pos[static_cast<std::size_t>(q[1])];
        const Vec3& p2 = pos[static_cast<std::size_t>(q[2])];
        const Vec3& p3 = pos[static_cast<std::size_t>(q[3])];
        const double area = 0.5 * length(cross(p2 - p0, p3 - p1));
        weighted += (area * 0.25) * (p0 + p1 + p2 + p3);
        total_area += area;
    }
    return weighted / total_area;
}

/// Where a move of v from p towards target ends: p + factor (target - p), projected. Returns p
/// itself when the target or the result is not finite, so that no NaN ever enters the mesh.
Vec3 relaxed_projected(const VertexConstraints& constraints, Vertex v, const Vec3& p, const Vec3& target, double factor) {
    const Vec3 unprojected = p + factor * (target - p);
    // Checked before projecting: a closest-point query on a non-finite point is meaningless.
    if (!is_finite(unprojected)) return p;
    const Vec3 moved = constraints.project(v, unprojected);
    return is_finite(moved) ? moved : p;
}

/// The scaled Jacobian as the smart Laplacian compares it. Verdict returns +1e30 for a hex with a
/// (nearly) zero-length sample vector, which would rank a collapsed hex above a perfect cube:
/// here anything above 1 (beyond the round-off 1.0000000000000002) or NaN ranks lowest, so a
/// move never collapses a hex and any move out of a collapsed hex is allowed.
double comparable_scaled_jacobian(const HexPoints& p) {
    const double sj = hex_scaled_jacobian(p);
    return sj <= 1.0 + 1e-9 ? sj : -std::numeric_limits<double>::infinity();
}

struct SweepState {
    std::vector<Vec3> pos;           // by vertex slot
    std::vector<std::int32_t> movable;  // vertex slots that may move, in index order
    double threshold = 0.0;          // tolerance * mean edge length
};

struct Outcome {
    int iterations = 0;
    bool converged = false;
};

bool converged_by(double largest_move, double threshold) { return largest_move < threshold || largest_move == 0.0; }

/// Jacobi sweeps towards target(row, pos): every target of a sweep is computed from the previous
/// sweep's positions.
template <typename Target>
Outcome jacobi(SweepState& s, const VertexConstraints& constraints, const SmoothOptions& options, Target target) {
    Outcome out;
    std::vector<Vec3> next = s.pos;
    while (out.iterations < options.max_iterations) {
        double largest = 0.0;
        for (std::int32_t i : s.movable) {
            const auto row = static_cast<std::size_t>(i);
            const Vec3& p = s.pos[row];
            next[row] = relaxed_projected(constraints, Vertex(i), p, target(row, s.pos), options.relaxation);
            largest = std::max(largest, length(next[row] - p));
        }
        for (std::int32_t i : s.movable) s.pos[static_cast<std::size_t>(i)] = next[static_cast<std::size_t>(i)];
        ++out.iterations;
        if (converged_by(largest, s.threshold)) {
            out.converged = true;
            break;
        }
    }
    return out;
}

/// Gauss-Seidel sweeps in vertex index order; each move (then its half, then its quarter) is kept
/// only if none of the vertex's hexes ends with a lower scaled Jacobian than it had.
///
/// Two savings that do not change the result: each hex's current scaled Jacobian is cached (it
/// changes only when one of its corners moves, and then the accepted trial has just computed
/// it), and a vertex is tried again only once a vertex of one of its hexes has moved since its
/// last try (its target, its projection and the hexes it is judged by are otherwise the same, so
/// it would be refused again). Late sweeps, where most moves are refused, cost little.
Outcome smart_gauss_seidel(SweepState& s, const HexMesh& mesh, const VertexConstraints& constraints, const Csr& neighbours,
                           const SmoothOptions& options) {
    constexpr double allowed_decrease = 1e-12;
    const Csr corners = vertex_cell_corners(mesh);
    std::size_t max_valence = 0;
    for (std::int32_t i : s.movable) {
        const auto row = static_cast<std::size_t>(i);
        max_valence = std::max(max_valence, corners.row_end(row) - corners.row_begin(row));
    }
    std::vector<double> after(max_valence);

    auto cell_points_with = [&](std::int32_t cell_corner, const Vec3& p) {
        const auto& vertices = mesh.cell_vertices(Cell(cell_corner / 8));
        HexPoints points;
        for (std::size_t k = 0; k < 8; ++k) points[k] = s.pos[slot(vertices[k])];
        points[static_cast<std::size_t>(cell_corner % 8)] = p;
        return points;
    };

    std::vector<double> cell_quality(mesh.cell_slots(), 0.0);
    for (Cell c : mesh.cells()) {
        const auto& vertices = mesh.cell_vertices(c);
        HexPoints points;
        for (std::size_t k = 0; k < 8; ++k) points[k] = s.pos[slot(vertices[k])];
        cell_quality[static_cast<std::size_t>(c.idx())] = comparable_scaled_jacobian(points);
    }
    std::vector<std::uint8_t> stale(s.pos.size(), 1);

    Outcome out;
    while (out.iterations < options.max_iterations) {
        double largest = 0.0;
        for (std::int32_t i : s.movable) {
            const auto row = static_cast<std::size_t>(i);
            if (!stale[row]) continue;
            stale[row] = 0;
            const Vec3 p = s.pos[row];
            const Vec3 target = mean_of_row(neighbours, row, s.pos);
            const std::size_t first = corners.row_begin(row), last = corners.row_end(row);
            for (double fraction : {1.0, 0.5, 0.25}) {
                const Vec3 candidate = relaxed_projected(constraints, Vertex(i), p, target, fraction * options.relaxation);
                if (candidate == p) break;
                bool acceptable = true;
                for (std::size_t k = first; k < last && acceptable; ++k) {
                    after[k - first] = comparable_scaled_jacobian(cell_points_with(corners.items[k], candidate));
                    acceptable = after[k - first] >= cell_quality[static_cast<std::size_t>(corners.items[k] / 8)] - allowed_decrease;
                }
                if (!acceptable) continue;
                s.pos[row] = candidate;
                largest = std::max(largest, length(candidate - p));
                for (std::size_t k = first; k < last; ++k) {
                    const Cell c(corners.items[k] / 8);
                    cell_quality[static_cast<std::size_t>(c.idx())] = after[k - first];
                    for (Vertex w : mesh.cell_vertices(c)) stale[slot(w)] = 1;
                }
                break;
            }
        }
        ++out.iterations;
        if (converged_by(largest, s.threshold)) {
            out.converged = true;
            break;
        }
    }
    return out;
}

const char* method_name(SmoothMethod m) {
    switch (m) {
        case SmoothMethod::laplacian: return "laplacian";
        case SmoothMethod::smart_laplacian: return "smart_laplacian";
        case SmoothMethod::centroidal_area: return "centroidal_area";
    }
    return "unknown";
}

}  // namespace

std::string SmoothSummary::brief_report() const {
    char line[512];
    std::snprintf(line, sizeof line,
                  "smooth: %d iterations, %zu vertices moved, min scaled Jacobian %.4f -> %.4f, mean %.4f -> %.4f, inverted %zu -> %zu, "
                  "%.3g s, %s",
                  iterations, moved_vertices, before.min_scaled_jacobian, after.min_scaled_jacobian, before.mean_scaled_jacobian,
                  after.mean_scaled_jacobian, before.inverted, after.inverted, seconds, termination.c_str());
    return line;
}

Result<SmoothSummary> smooth(HexMesh& mesh, const VertexConstraints& constraints, const SmoothOptions& options) {
    const auto start = Clock::now();
    if (constraints.roles().size() != mesh.vertex_slots())
        return make_error(ErrorCode::invalid, std::string("smooth (") + method_name(options.method) + "): the constraints have " +
                                                  std::to_string(constraints.roles().size()) + " vertex slots but the mesh has " +
                                                  std::to_string(mesh.vertex_slots()) + "; they were made for another mesh");

    SmoothSummary summary;
    summary.before = measure_hex_quality(mesh);

    SweepState s;
    s.pos = mesh.positions().raw();
    s.threshold = options.tolerance * mean_edge_length(mesh);

    Csr neighbours;
    BoundaryQuads quads;
    if (options.method == SmoothMethod::centroidal_area) {
        quads = boundary_quads(mesh);
        for (Vertex v : mesh.vertices()) {
            const VertexRole r = constraints.role(v);
            if ((r == VertexRole::surface || r == VertexRole::curve) && !quads.of_vertex.row_empty(slot(v))) s.movable.push_back(v.idx());
        }
    } else {
        neighbours = laplacian_neighbours(mesh, constraints);
        for (Vertex v : mesh.vertices())
            if (!neighbours.row_empty(slot(v))) s.movable.push_back(v.idx());
    }

    if (s.movable.empty()) {
        summary.after = summary.before;
        summary.termination = "nothing to do";
        summary.seconds = std::chrono::duration<double>(Clock::now() - start).count();
        return summary;
    }

    Outcome outcome;
    switch (options.method) {
        case SmoothMethod::laplacian:
            outcome = jacobi(s, constraints, options, [&](std::size_t row, const std::vector<Vec3>& pos) { return mean_of_row(neighbours, row, pos); });
            break;
        case SmoothMethod::smart_laplacian:
            outcome = smart_gauss_seidel(s, mesh, constraints, neighbours, options);
            break;
        case SmoothMethod::centroidal_area:
            outcome = jacobi(s, constraints, options, [&](std::size_t row, const std::vector<Vec3>& pos) { return area_weighted_centroid(quads, row, pos); });
            break;
    }

    for (std::int32_t i : s.movable) {
        const Vertex v(i);
        const Vec3& p = s.pos[static_cast<std::size_t>(i)];
        if (!(p == mesh.position(v))) {
            mesh.set_position(v, p);
            ++summary.moved_vertices;
        }
    }
    summary.iterations = outcome.iterations;
    summary.termination = outcome.converged ? "converged" : "iteration limit";
    summary.after = measure_hex_quality(mesh);
    summary.seconds = std::chrono::duration<double>(Clock::now() - start).count();
    return summary;
}

}  // namespace hexsheet
