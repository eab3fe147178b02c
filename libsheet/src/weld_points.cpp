#include "weld_points.h"

#include <algorithm>
#include <numeric>

namespace hexsheet::detail {
namespace {

bool less_position(const Vec3& a, const Vec3& b) {
    if (a.x != b.x) return a.x < b.x;
    if (a.y != b.y) return a.y < b.y;
    return a.z < b.z;
}

}  // namespace

std::vector<std::int32_t> weld_map(std::span<const Vec3> points, std::size_t& coincident) {
    std::vector<std::int32_t> order(points.size());
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](std::int32_t a, std::int32_t b) {
        const Vec3& pa = points[static_cast<std::size_t>(a)];
        const Vec3& pb = points[static_cast<std::size_t>(b)];
        if (less_position(pa, pb)) return true;
        if (less_position(pb, pa)) return false;
        return a < b;
    });
    std::vector<std::int32_t> representative(points.size());
    coincident = 0;
    for (std::size_t i = 0; i < order.size(); ++i) {
        const auto v = static_cast<std::size_t>(order[i]);
        if (i > 0 && points[static_cast<std::size_t>(order[i - 1])] == points[v]) {
            representative[v] = representative[static_cast<std::size_t>(order[i - 1])];
            ++coincident;
        } else {
            representative[v] = order[i];
        }
    }
    return representative;
}

std::uint64_t edge_key(std::int32_t a, std::int32_t b) {
    const auto lo = static_cast<std::uint32_t>(std::min(a, b)), hi = static_cast<std::uint32_t>(std::max(a, b));
    return (std::uint64_t{lo} << 32) | hi;
}

std::array<std::int32_t, 2> edge_vertices(std::uint64_t key) {
    return {static_cast<std::int32_t>(key >> 32), static_cast<std::int32_t>(key & 0xffffffffu)};
}

std::vector<EdgeSide> edge_sides(std::span<const std::array<std::int32_t, 3>> triangles) {
    std::vector<EdgeSide> sides;
    sides.reserve(3 * triangles.size());
    for (std::uint32_t t = 0; t < triangles.size(); ++t) {
        const auto& tri = triangles[t];
        if (tri[0] == tri[1] || tri[1] == tri[2] || tri[2] == tri[0]) continue;
        for (std::uint8_t i = 0; i < 3; ++i) {
            const std::int32_t from = tri[i], to = tri[(i + 1) % 3];
            sides.push_back({edge_key(from, to), t, i, from < to});
        }
    }
    std::sort(sides.begin(), sides.end(),
              [](const EdgeSide& a, const EdgeSide& b) { return a.key != b.key ? a.key < b.key : a.triangle < b.triangle; });
    return sides;
}

}  // namespace hexsheet::detail
