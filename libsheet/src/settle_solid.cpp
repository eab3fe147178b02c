#include "settle_solid.h"

#include <algorithm>
#include <tuple>
#include <unordered_map>

#include "hexsheet/sheet/hex_set_boundary.h"

namespace hexsheet::detail {

// Removes from `inside` every face-connected component of fewer than max(min_hexes, share x the
// largest component's) hexes: islands of a few hexes (where a thin part of the model holds a cell
// centre or two) cannot be given a valid sheet; every node of theirs would land on the surface.
// With `keep_open`, a component with a hex on the background's boundary stays: for the outside
// hexes it is open to the space beyond (a tunnel through a model that fills its grid), not a cavity.
// Returns the number of hexes removed and of islands.
std::pair<std::size_t, std::size_t> remove_islands(const HexMesh& mesh, std::vector<std::uint8_t>& inside, std::size_t min_hexes, double share,
                                                   bool keep_open) {
    std::vector<std::int32_t> component(mesh.cell_slots(), -1);
    std::vector<std::size_t> sizes;
    std::vector<std::uint8_t> open;
    std::vector<Cell> stack;
    for (Cell seed : mesh.cells()) {
        const std::size_t s = static_cast<std::size_t>(seed.idx());
        if (!inside[s] || component[s] >= 0) continue;
        const std::int32_t id = static_cast<std::int32_t>(sizes.size());
        sizes.push_back(0);
        open.push_back(0);
        component[s] = id;
        stack.push_back(seed);
        while (!stack.empty()) {
            const Cell c = stack.back();
            stack.pop_back();
            ++sizes.back();
            for (Cell n : mesh.cell_neighbors(c)) {
                if (!n.is_valid()) {
                    open.back() = keep_open;
                    continue;
                }
                const std::size_t ns = static_cast<std::size_t>(n.idx());
                if (inside[ns] && component[ns] < 0) {
                    component[ns] = id;
                    stack.push_back(n);
                }
            }
        }
    }
    if (sizes.empty()) return {0, 0};
    const std::size_t largest = *std::max_element(sizes.begin(), sizes.end());
    // The largest component always stays (a small model at a coarse size is one small component).
    const std::size_t keep_from = std::min(largest, std::max(min_hexes, static_cast<std::size_t>(share * static_cast<double>(largest))));
    std::size_t removed = 0, islands = 0;
    auto drop = [&](std::size_t id) { return sizes[id] < keep_from && !open[id]; };
    for (std::size_t id = 0; id < sizes.size(); ++id) islands += drop(id);
    for (std::size_t s = 0; s < component.size(); ++s)
        if (component[s] >= 0 && drop(static_cast<std::size_t>(component[s]))) {
            inside[s] = 0;
            ++removed;
        }
    return {removed, islands};
}

// Components and genus of the boundary of `solid` (a closed quad surface: chi = V - E + F with
// E = 2F, and chi = 2 - 2 genus per component).
std::pair<std::size_t, int> boundary_topology(const HexMesh& mesh, std::span<const Cell> solid) {
    const HexSetBoundary boundary = hex_set_boundary(mesh, solid);
    std::unordered_map<std::int32_t, std::int32_t> parent;
    std::function<std::int32_t(std::int32_t)> find = [&](std::int32_t x) {
        while (parent[x] != x) x = parent[x] = parent[parent[x]];
        return x;
    };
    for (HalfFace h : boundary.quads) {
        const auto q = mesh.halfface_vertices(h);
        for (Vertex v : q) parent.try_emplace(v.idx(), v.idx());
        for (int i = 1; i < 4; ++i) parent[find(q[i].idx())] = find(q[0].idx());
    }
    std::size_t components = 0;
    for (auto& [v, p] : parent) components += find(v) == v;
    const long chi = static_cast<long>(parent.size()) - static_cast<long>(boundary.quads.size());  // V - 2F + F
    return {components, static_cast<int>((2 * static_cast<long>(components) - chi) / 2)};
}

SettledSolid settle_solid(const HexMesh& mesh, std::vector<std::uint8_t>& inside, const std::function<bool(Cell)>& may_move,
                          const std::function<double(Cell)>& score) {
    SettledSolid out;
    if (may_move) out.staircase = smooth_staircase(mesh, inside, may_move);
    out.repair = repair_manifold(mesh, inside, score);
    if (!out.repair.manifold()) return out;
    std::tie(out.island_hexes, out.islands) = remove_islands(mesh, inside, 27, 0.002);
    // The same for pockets of outside hexes (a tunnel closed at both ends leaves one).
    std::vector<std::uint8_t> outside(inside.size(), 0);
    for (Cell c : mesh.cells()) outside[static_cast<std::size_t>(c.idx())] = !inside[static_cast<std::size_t>(c.idx())];
    std::tie(out.pocket_hexes, out.pockets) = remove_islands(mesh, outside, 27, 0.002, true);
    std::vector<Cell> solid;
    for (Cell c : mesh.cells()) {
        inside[static_cast<std::size_t>(c.idx())] = !outside[static_cast<std::size_t>(c.idx())];
        if (inside[static_cast<std::size_t>(c.idx())]) solid.push_back(c);
    }
    std::tie(out.components, out.genus) = boundary_topology(mesh, solid);
    return out;
}

}  // namespace hexsheet::detail
