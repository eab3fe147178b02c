// Internal to libsheet: probing across the thin parts and gaps of a surface (thin_gaps.cpp,
// thin_walls.cpp): the surface sampled densely enough for a probe per part of it a cell across,
// the middles between its two sides where they face each other, and the hexes holding a point.
#pragma once

#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <map>
#include <vector>

#include "hexsheet/hex/mesh.h"
#include "hexsheet/opt/triangle_surface.h"

namespace hexsheet::detail {

/// The hexes where `mask` equals `value`, bucketed by centre in cubes of the largest bounding-box
/// extent among them (size()).
class CellLocator {
public:
    CellLocator(const HexMesh& mesh, const std::vector<std::uint8_t>& mask, bool value) {
        for (Cell c : mesh.cells()) {
            if ((mask[static_cast<std::size_t>(c.idx())] != 0) != value) continue;
            const auto points = mesh.cell_points(c);
            Box b{points[0], points[0], c};
            for (const Vec3& p : points) {
                b.lo = {std::min(b.lo.x, p.x), std::min(b.lo.y, p.y), std::min(b.lo.z, p.z)};
                b.hi = {std::max(b.hi.x, p.x), std::max(b.hi.y, p.y), std::max(b.hi.z, p.z)};
            }
            const Vec3 e = b.hi - b.lo;
            h_ = std::max({h_, e.x, e.y, e.z});
            boxes_.push_back(b);
        }
        if (!(h_ > 0.0)) return;
        for (std::uint32_t b = 0; b < boxes_.size(); ++b) buckets_[key((boxes_[b].lo + boxes_[b].hi) * 0.5)].push_back(b);
    }
    /// The largest extent of a hex; 0 when there is none.
    double size() const { return h_; }
    bool empty() const { return boxes_.empty() || !(h_ > 0.0); }
    /// Calls f(cell) for each hex whose bounding box holds `p` (half-open: a point on a face
    /// belongs to one hex of a grid).
    template <class F>
    void for_each_holding(const Vec3& p, F&& f) const {
        if (empty()) return;
        const auto k = key(p);
        for (std::int64_t dz = -1; dz <= 1; ++dz)
            for (std::int64_t dy = -1; dy <= 1; ++dy)
                for (std::int64_t dx = -1; dx <= 1; ++dx) {
                    const auto it = buckets_.find({k[0] + dx, k[1] + dy, k[2] + dz});
                    if (it == buckets_.end()) continue;
                    for (std::uint32_t b : it->second) {
                        const Box& box = boxes_[b];
                        if (p.x >= box.lo.x && p.x < box.hi.x && p.y >= box.lo.y && p.y < box.hi.y && p.z >= box.lo.z && p.z < box.hi.z) f(box.cell);
                    }
                }
    }

private:
    struct Box {
        Vec3 lo, hi;
        Cell cell;
    };
    std::array<std::int64_t, 3> key(const Vec3& p) const {
        return {static_cast<std::int64_t>(std::floor(p.x / h_)), static_cast<std::int64_t>(std::floor(p.y / h_)),
                static_cast<std::int64_t>(std::floor(p.z / h_))};
    }
    std::vector<Box> boxes_;
    double h_ = 0.0;
    std::map<std::array<std::int64_t, 3>, std::vector<std::uint32_t>> buckets_;
};

/// Calls f(point) for samples of the triangle (a, b, c): its centre, or, where its longest edge
/// exceeds `spacing`, the centres of the k x k sub-triangles of a grid k = ceil(longest / spacing)
/// (at most 64) laid on it.
template <class F>
void for_each_triangle_sample(const Vec3& a, const Vec3& b, const Vec3& c, double spacing, F&& f) {
    const double longest = std::max({length(b - a), length(c - b), length(a - c)});
    const int k = std::clamp(static_cast<int>(std::ceil(longest / spacing)), 1, 64);
    for (int i = 0; i < k; ++i)
        for (int j = 0; i + j < k; ++j) {
            const double u = (i + 1.0 / 3.0) / k, v = (j + 1.0 / 3.0) / k;
            f(a + (b - a) * u + (c - a) * v);
        }
}

/// The middles across the thin parts (`side` -1: along the inward normal) or gaps (`side` +1:
/// outward) of `surface`, in triangle order. Each sample of each non-degenerate triangle
/// (for_each_triangle_sample at `spacing`) looks along side times its normal at an eighth, a
/// quarter, a half and the whole of `probe_max` for a part of the surface facing back (normals
/// more than about 145 degrees apart, so a crease or an edge is none) nearer than 0.9 of the
/// probe's distance; at the first one found, accept(sample, normal, other) says whether the
/// middle between the two counts. The farthest probe is made first: no part of the surface lies
/// within its distance r of it, and a nearer probe at d finds one only within 0.9 d of itself, a
/// ball inside that empty one when r >= probe_max - 0.1 d (what a flat stretch gives: r =
/// probe_max); such probes are not made, the result is the same. In parallel over the triangles
/// (the caller limits the threads).
template <class Accept>
std::vector<Vec3> middles_across(const TriangleSurface& surface, double spacing, double probe_max, double side, Accept&& accept) {
    const auto points = surface.points();
    const auto triangles = surface.triangles();
    std::vector<std::vector<Vec3>> middles(triangles.size());
    tbb::parallel_for(std::size_t{0}, triangles.size(), [&](std::size_t t) {
        const auto& tri = triangles[t];
        const Vec3 a = points[static_cast<std::size_t>(tri[0])], b = points[static_cast<std::size_t>(tri[1])], c = points[static_cast<std::size_t>(tri[2])];
        const Vec3 n = cross(b - a, c - a);
        const double area2 = length(n);
        if (!(area2 > 0.0)) return;
        const Vec3 normal = n / area2, look = normal * side;
        for_each_triangle_sample(a, b, c, spacing, [&](const Vec3& s) {
            const SurfacePoint farthest = surface.closest(s + look * probe_max);
            for (double d = 0.125 * probe_max; d <= probe_max * (1.0 + 1e-12); d *= 2.0) {
                const bool last = d >= probe_max * (1.0 - 1e-12);
                if (!last && farthest.distance >= probe_max - 0.1 * d) continue;
                const SurfacePoint other = last ? farthest : surface.closest(s + look * d);
                if (!(other.distance < 0.9 * d) || !(dot(other.normal, normal) < -0.8)) continue;
                if (accept(s, normal, other)) middles[t].push_back((s + other.point) * 0.5);
                break;
            }
        });
    });
    std::vector<Vec3> out;
    for (const auto& m : middles) out.insert(out.end(), m.begin(), m.end());
    return out;
}

/// Sets flags[hex] for every hex of `locator` holding one of `points` whose `keep(i)` holds, and
/// returns how many flags it set.
template <class Keep>
std::size_t flag_holding(const CellLocator& locator, const std::vector<Vec3>& points, Keep&& keep, std::vector<std::uint8_t>& flags) {
    std::size_t count = 0;
    for (std::size_t i = 0; i < points.size(); ++i) {
        if (!keep(i)) continue;
        locator.for_each_holding(points[i], [&](Cell cell) {
            std::uint8_t& flag = flags[static_cast<std::size_t>(cell.idx())];
            count += !flag;
            flag = 1;
        });
    }
    return count;
}

}  // namespace hexsheet::detail
