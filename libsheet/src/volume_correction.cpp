#include "volume_correction.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <unordered_map>

#include "hexsheet/hex/quality_hex.h"
#include "hexsheet/sheet/hex_set_boundary.h"
#include "hexsheet/sheet/surface_fidelity.h"

namespace hexsheet::detail {

VolumeCorrection correct_volume(HexMesh& mesh, std::span<const Cell> solid, const TriangleSurface& surface, double target_volume) {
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
    std::unordered_map<std::int32_t, NodeSum> nodes;
    for (std::size_t i = 0; i < nq; ++i)
        for (Vertex v : mesh.halfface_vertices(boundary.quads[i])) {
            NodeSum& s = nodes[v.idx()];
            s.normal += quad_normal[i] * quad_area[i];
            s.gap += quad_gap[i];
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

    auto apply = [&](double scale) {
        for (std::size_t i = 0; i < moved.size(); ++i) mesh.set_position(moved[i], start[i] + direction[i] * scale);
        return hex_mesh_volume(mesh, solid);
    };
    // Two secant steps on volume(scale), which is nearly linear; the scale stays in [0, 2] so no
    // node leaves the band of twice its gap.
    double scale = std::clamp(needed / predicted, 0.0, 2.0);
    double volume = apply(scale);
    const double slope = (volume - out.volume_before) / scale;
    if (std::abs(slope) > 0) {
        scale = std::clamp(scale + (target_volume - volume) / slope, 0.0, 2.0);
        volume = apply(scale);
    }
    // Refuse the whole move if any hex touching a moved node became inverted.
    bool valid = true;
    for (const Vertex& v : moved) {
        for (Cell c : mesh.vertex_cells(v))
            if (!(hex_jacobian(mesh.cell_points(c)) > 0)) valid = false;
        if (!valid) break;
    }
    if (!valid) {
        apply(0.0);
        return out;
    }
    out.applied = true;
    out.scale = scale;
    out.volume_after = volume;
    out.moved = moved.size();
    for (const Vec3& d : direction) out.max_offset = std::max(out.max_offset, length(d) * scale);
    return out;
}

}  // namespace hexsheet::detail
