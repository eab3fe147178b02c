#include "volume_correction.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <unordered_map>

#include "hexsheet/hex/quality_hex.h"
#include "hexsheet/sheet/hex_set_boundary.h"
#include "hexsheet/sheet/surface_fidelity.h"

namespace hexsheet::detail {

VolumeCorrection correct_volume(HexMesh& mesh, std::span<const Cell> solid, const TriangleSurface& surface, double target_volume,
                                double quality_floor) {
    VolumeCorrection out;
    out.volume_before = out.volume_after = hex_mesh_volume(mesh, solid);
    const HexSetBoundary boundary = hex_set_boundary(mesh, solid);
    if (boundary.quads.empty() || !(target_volume > 0)) return out;

    // Per quad: outward normal (area-weighted, from the diagonals), area and the signed gap from
    // its bilinear centre to the surface along that normal (positive: the surface lies outside).
    const std::size_t nq = boundary.quads.size();
    std::vector<Vec3> quad_normal(nq);
    std::vector<double> quad_gap(nq), quad_area(nq);
    tbb::parallel_for(std::size_t{0}, nq, [&](std::size_t i) {
        const auto q = mesh.halfface_vertices(boundary.quads[i]);
        const Vec3 p0 = mesh.position(q[0]), p1 = mesh.position(q[1]), p2 = mesh.position(q[2]), p3 = mesh.position(q[3]);
        const Vec3 n = cross(p2 - p0, p3 - p1) * 0.5;
        const double area = length(n);
        const Vec3 centre = (p0 + p1 + p2 + p3) * 0.25;
        quad_area[i] = area;
        quad_normal[i] = area > 0 ? n / area : Vec3{};
        quad_gap[i] = area > 0 ? dot(surface.closest(centre).point - centre, quad_normal[i]) : 0.0;
    });
    // Per node: mean gap and normal of its quads, and a quarter of their areas.
    struct NodeSum { Vec3 normal; double gap = 0, area = 0; int quads = 0; };
    // A node moves at most a tenth of the side of its quads: where the gaps are larger the faces
    // cut across a sharp edge or a thin part, and moving nodes there would bend the hexes.
    std::vector<double> quad_side(nq);
    for (std::size_t i = 0; i < nq; ++i) quad_side[i] = std::sqrt(quad_area[i]);
    std::unordered_map<std::int32_t, NodeSum> nodes;
    for (std::size_t i = 0; i < nq; ++i)
        for (Vertex v : mesh.halfface_vertices(boundary.quads[i])) {
            NodeSum& s = nodes[v.idx()];
            s.normal += quad_normal[i] * quad_area[i];
            s.gap += std::clamp(quad_gap[i], -0.1 * quad_side[i], 0.1 * quad_side[i]);
            s.area += 0.25 * quad_area[i];
            ++s.quads;
        }
    std::vector<Vertex> moved;
    std::vector<Vec3> start, direction;  // direction = gap * unit normal
    double predicted = 0.0;               // volume change per unit scale
    for (auto& [v, s] : nodes) {
        const double len = length(s.normal);
        if (!(len > 0)) continue;
        const Vec3 n = s.normal / len;
        const double gap = s.gap / s.quads;
        moved.push_back(Vertex(v));
        start.push_back(mesh.position(Vertex(v)));
        direction.push_back(n * gap);
        predicted += gap * s.area;
    }
    const double needed = target_volume - out.volume_before;
    if (moved.empty() || !(std::abs(predicted) > 0) || needed * predicted <= 0) return out;

    std::vector<std::uint8_t> active(moved.size(), 1);
    auto apply = [&](double scale) {
        for (std::size_t i = 0; i < moved.size(); ++i) mesh.set_position(moved[i], start[i] + direction[i] * (active[i] ? scale : 0.0));
        return hex_mesh_volume(mesh, solid);
    };
    // Each hex's scaled Jacobian before any move, for the per-node guard below.
    std::unordered_map<std::int32_t, double> sj_before;
    auto sj_of = [&](Cell c) {
        const auto p = mesh.cell_points(c);
        const double sj = hex_jacobian(p) > 0 ? hex_scaled_jacobian(p) : -1.0;
        return sj > 1.0 + 1e-9 ? -1.0 : sj;  // Verdict's 1e30 sentinel: degenerate
    };
    std::unordered_map<std::int32_t, std::size_t> index_of;  // vertex slot -> row in moved
    for (std::size_t i = 0; i < moved.size(); ++i) index_of.emplace(moved[i].idx(), i);
    for (const Vertex& v : moved)
        for (Cell c : mesh.vertex_cells(v)) sj_before.try_emplace(c.idx(), sj_of(c));
    // Hexes already inverted or degenerate are left alone: their nodes do not move, and they are
    // not judged below.
    for (auto& [c, before] : sj_before)
        if (before <= 0)
            for (Vertex v : mesh.cell_vertices(Cell(c)))
                if (const auto it = index_of.find(v.idx()); it != index_of.end()) active[it->second] = 0;
    // A hex may lose at most 0.05 of scaled Jacobian, never fall below zero, and never below the
    // quality floor (nor at all if it was below it already).
    auto worse = [quality_floor](double now, double before) { return now <= 0 || now < before - 0.05 || now < std::min(before, quality_floor); };
    // Secant steps on volume(scale), nearly linear; then nodes of hexes that got worse so stay
    // where they were and the others make up for them.
    // The scale stays in [0, 3]: no node leaves the band of three times its (clamped) gap.
    double scale = 0.0, volume = out.volume_before;
    for (int round = 0; round < 6; ++round) {
        const double share = static_cast<double>(std::count(active.begin(), active.end(), 1)) / static_cast<double>(moved.size());
        if (share <= 0) break;
        scale = std::clamp(needed / (predicted * share), 0.0, 3.0);
        volume = apply(scale);
        const double measured_slope = (volume - out.volume_before) / std::max(scale, 1e-300);
        if (std::abs(measured_slope) > 0) {
            scale = std::clamp(scale + (target_volume - volume) / measured_slope, 0.0, 3.0);
            volume = apply(scale);
        }
        std::size_t dropped = 0;
        for (std::size_t i = 0; i < moved.size(); ++i) {
            if (!active[i]) continue;
            for (Cell c : mesh.vertex_cells(moved[i])) {
                const double now = sj_of(c), before = sj_before[c.idx()];
                if (before > 0 && worse(now, before)) {
                    active[i] = 0;
                    ++dropped;
                    break;
                }
            }
        }
        if (dropped == 0) break;
        volume = apply(scale);
    }
    // Whatever the rounds left, no hex may end worse so: drop the nodes of any such hex (at this
    // scale) until none is.
    bool valid = false;
    for (int pass = 0; pass < 20 && !valid; ++pass) {
        valid = true;
        for (auto& [c, before] : sj_before) {
            if (before <= 0) continue;
            const double now = sj_of(Cell(c));
            if (!worse(now, before)) continue;
            valid = false;
            for (Vertex v : mesh.cell_vertices(Cell(c)))
                if (const auto it = index_of.find(v.idx()); it != index_of.end()) active[it->second] = 0;
        }
        if (!valid) volume = apply(scale);
    }
    if (!valid || scale <= 0) {
        std::fill(active.begin(), active.end(), 0);
        apply(0.0);
        return out;
    }
    out.applied = true;
    out.scale = scale;
    out.volume_after = volume;
    for (std::size_t i = 0; i < moved.size(); ++i)
        if (active[i]) {
            ++out.moved;
            out.max_offset = std::max(out.max_offset, length(direction[i]) * scale);
        }
    return out;
}

}  // namespace hexsheet::detail
