// Internal to libsheet: finding the hexes whose bounding box holds a point, and sampling a
// triangle densely enough for a probe per part of it a cell across (thin_gaps.cpp, thin_walls.cpp).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <map>
#include <vector>

#include "hexsheet/hex/mesh.h"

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

}  // namespace hexsheet::detail
