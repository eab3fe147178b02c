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

}  // namespace hexsheet::detail
