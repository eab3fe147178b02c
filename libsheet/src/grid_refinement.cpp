#include "hexsheet/sheet/grid_refinement.h"

#include <array>
#include <cassert>
#include <unordered_map>

namespace hexsheet {
namespace {

// Template geometry on the lattice of 1/36 of a cell (thirds are 12; the graded nodes sit at
// 18 and 27, a half and three quarters of the way across), in the cell's own frame.
constexpr int L = 36, T = 12;
using Point = std::array<int, 3>;
using Hex = std::array<Point, 8>;

constexpr std::array<Point, 8> corner_points{{{0, 0, 0}, {L, 0, 0}, {L, L, 0}, {0, L, 0}, {0, 0, L}, {L, 0, L}, {L, L, L}, {0, L, L}}};

Hex cube(int x, int y, int z, int e) {
    return {{{x, y, z}, {x + e, y, z}, {x + e, y + e, z}, {x, y + e, z}, {x, y, z + e}, {x + e, y, z + e}, {x + e, y + e, z + e}, {x, y + e, z + e}}};
}

// The 24 rotations of the cube: coordinate a of the image is coordinate perm[a] of the point,
// mirrored (L - c) where flip[a]; only those with determinant +1, so hexes keep their orientation.
struct Rotation {
    std::array<int, 3> perm;
    std::array<bool, 3> flip;
    Point operator()(const Point& p) const {
        Point q;
        for (int a = 0; a < 3; ++a) q[a] = flip[a] ? L - p[perm[a]] : p[perm[a]];
        return q;
    }
};

std::vector<Rotation> rotations() {
    std::vector<Rotation> out;
    const std::array<std::array<int, 3>, 6> perms{{{0, 1, 2}, {1, 2, 0}, {2, 0, 1}, {0, 2, 1}, {2, 1, 0}, {1, 0, 2}}};
    for (int p = 0; p < 6; ++p)
        for (int f = 0; f < 8; ++f) {
            const bool odd = p >= 3;
            const int flips = (f & 1) + ((f >> 1) & 1) + ((f >> 2) & 1);
            if (odd != (flips % 2 == 1)) continue;  // det = sign(perm) * (-1)^flips must be +1
            out.push_back({perms[p], {(f & 1) != 0, (f & 2) != 0, (f & 4) != 0}});
        }
    return out;
}

// 2D transition of a face strip from three segments to one (the cross-section of the edge
// template): points (s, t) with s on the lattice and t in 24ths of the way across.
struct StripPoint {
    int s, t;
};
constexpr std::array<std::array<StripPoint, 4>, 4> strip_quads{{
    {{{0, 0}, {T, 0}, {T, 15}, {0, 24}}},
    {{{T, 0}, {2 * T, 0}, {2 * T, 15}, {T, 15}}},
    {{{2 * T, 0}, {L, 0}, {L, 24}, {2 * T, 15}}},
    {{{T, 15}, {2 * T, 15}, {L, 24}, {0, 24}}},
}};

// The canonical templates: marked node 0; nodes 0, 1 (the edge along x at y = z = 0); nodes
// 0-3 (the bottom face).
std::vector<Hex> node_template() {
    std::vector<Hex> hexes{cube(0, 0, 0, T)};
    const Hex piece{{{T, 0, 0}, {L, 0, 0}, {L, L, 0}, {T, T, 0}, {T, 0, T}, {L, 0, L}, {L, L, L}, {T, T, T}}};
    const Rotation cycle{{2, 0, 1}, {false, false, false}};  // (x, y, z) -> (z, x, y): fixes node 0
    Hex h = piece;
    for (int i = 0; i < 3; ++i) {
        hexes.push_back(h);
        for (Point& p : h) p = cycle(p);
    }
    return hexes;
}

std::vector<Hex> edge_template() {
    std::vector<Hex> hexes;
    for (int i = 0; i < 3; ++i) hexes.push_back(cube(i * T, 0, 0, T));
    // Two pieces around the bar, each the strip transition swept from one of the bar's faces to the
    // diagonal plane between them: near(u) on the bar, far(u) on the cell's far faces, u = 0, 1.
    struct Sweep {
        std::array<std::array<int, 2>, 2> near, far;  // (y, z) at u = 0 and u = 1
    };
    const std::array<Sweep, 2> sweeps{{
        {{{{T, 0}, {T, T}}}, {{{L, 0}, {L, L}}}},  // from the bottom face (z = 0) up to the diagonal
        {{{{T, T}, {0, T}}}, {{{L, L}, {0, L}}}},  // from the diagonal to the front face (y = 0)
    }};
    for (const Sweep& sweep : sweeps)
        for (const auto& quad : strip_quads) {
            Hex h;
            for (int u = 0; u < 2; ++u)
                for (int c = 0; c < 4; ++c) {
                    const auto& n = sweep.near[u];
                    const auto& f = sweep.far[u];
                    const StripPoint q = quad[c];
                    h[4 * u + c] = {q.s, n[0] + q.t * (f[0] - n[0]) / 24, n[1] + q.t * (f[1] - n[1]) / 24};
                }
            hexes.push_back(h);
        }
    return hexes;
}

std::vector<Hex> face_template() {
    std::vector<Hex> hexes;
    for (int j = 0; j < 3; ++j)
        for (int i = 0; i < 3; ++i) hexes.push_back(cube(i * T, j * T, 0, T));
    // The layer above the cubes ends on a 3 x 3 grid G whose corners are the cell's top corners,
    // edge nodes at 27 and inner nodes at 18; four hexes fill the rest: A over the middle column,
    // C1 and C2 over the side columns, B under the top face.
    auto G = [](int i, int j) -> Point {
        const bool side_i = i == 0 || i == 3, side_j = j == 0 || j == 3;
        return {i * T, j * T, side_i && side_j ? L : (side_i || side_j ? 27 : 18)};
    };
    for (int j = 0; j < 3; ++j)
        for (int i = 0; i < 3; ++i)
            hexes.push_back({{{i * T, j * T, T}, {(i + 1) * T, j * T, T}, {(i + 1) * T, (j + 1) * T, T}, {i * T, (j + 1) * T, T}, G(i, j),
                              G(i + 1, j), G(i + 1, j + 1), G(i, j + 1)}});
    hexes.push_back({{G(1, 1), G(2, 1), G(2, 2), G(1, 2), G(1, 0), G(2, 0), G(2, 3), G(1, 3)}});  // A
    hexes.push_back({{G(1, 0), G(2, 0), G(2, 3), G(1, 3), G(0, 0), G(3, 0), G(3, 3), G(0, 3)}});  // B
    hexes.push_back({{G(0, 1), G(1, 1), G(1, 2), G(0, 2), G(0, 0), G(1, 0), G(1, 3), G(0, 3)}});  // C1
    hexes.push_back({{G(2, 1), G(3, 1), G(3, 2), G(2, 2), G(2, 0), G(3, 0), G(3, 3), G(2, 3)}});  // C2
    return hexes;
}

std::vector<Hex> full_template() {
    std::vector<Hex> hexes;
    for (int k = 0; k < 3; ++k)
        for (int j = 0; j < 3; ++j)
            for (int i = 0; i < 3; ++i) hexes.push_back(cube(i * T, j * T, k * T, T));
    return hexes;
}

int corner_of(const Point& p) {
    for (int c = 0; c < 8; ++c)
        if (corner_points[static_cast<std::size_t>(c)] == p) return c;
    return -1;
}

// For each set of marked corners: its template, rotated into place (empty when unsupported).
struct Table {
    std::array<RefinementTemplate, 256> kind{};
    std::array<std::vector<Hex>, 256> hexes;
    Table() {
        kind.fill(RefinementTemplate::unsupported);
        kind[0] = RefinementTemplate::none;
        hexes[0] = {cube(0, 0, 0, L)};
        kind[255] = RefinementTemplate::full;
        hexes[255] = full_template();
        const std::array<std::pair<RefinementTemplate, std::uint8_t>, 3> canonical{
            {{RefinementTemplate::node, 0x01}, {RefinementTemplate::edge, 0x03}, {RefinementTemplate::face, 0x0f}}};
        for (const auto& [k, mask] : canonical) {
            const std::vector<Hex> base = k == RefinementTemplate::node ? node_template() : k == RefinementTemplate::edge ? edge_template() : face_template();
            for (const Rotation& r : rotations()) {
                std::uint8_t image = 0;
                for (int c = 0; c < 8; ++c)
                    if (mask & (1 << c)) image |= static_cast<std::uint8_t>(1 << corner_of(r(corner_points[static_cast<std::size_t>(c)])));
                if (kind[image] != RefinementTemplate::unsupported) continue;
                kind[image] = k;
                for (Hex h : base) {
                    for (Point& p : h) p = r(p);
                    hexes[image].push_back(h);
                }
            }
        }
    }
};

const Table& table() {
    static const Table t;
    return t;
}

std::size_t node_index(int nx, int ny, int i, int j, int k) {
    return static_cast<std::size_t>(i) + static_cast<std::size_t>(nx + 1) * (static_cast<std::size_t>(j) + static_cast<std::size_t>(ny + 1) * static_cast<std::size_t>(k));
}

std::uint8_t cell_mask(int nx, int ny, const std::vector<std::uint8_t>& marks, int i, int j, int k) {
    std::uint8_t mask = 0;
    for (int c = 0; c < 8; ++c) {
        const Point& p = corner_points[static_cast<std::size_t>(c)];
        if (marks[node_index(nx, ny, i + p[0] / L, j + p[1] / L, k + p[2] / L)]) mask |= static_cast<std::uint8_t>(1 << c);
    }
    return mask;
}

}  // namespace

RefinementTemplate refinement_template(std::uint8_t marked_corners) { return table().kind[marked_corners]; }

std::size_t close_refinement_marks(int nx, int ny, int nz, std::vector<std::uint8_t>& marks) {
    assert(marks.size() == static_cast<std::size_t>(nx + 1) * static_cast<std::size_t>(ny + 1) * static_cast<std::size_t>(nz + 1));
    const Table& t = table();
    std::vector<std::array<int, 3>> work;
    for (int k = 0; k < nz; ++k)
        for (int j = 0; j < ny; ++j)
            for (int i = 0; i < nx; ++i)
                if (t.kind[cell_mask(nx, ny, marks, i, j, k)] == RefinementTemplate::unsupported) work.push_back({i, j, k});
    std::size_t added = 0;
    while (!work.empty()) {
        const auto [i, j, k] = work.back();
        work.pop_back();
        if (t.kind[cell_mask(nx, ny, marks, i, j, k)] != RefinementTemplate::unsupported) continue;
        for (int c = 0; c < 8; ++c) {
            const Point& p = corner_points[static_cast<std::size_t>(c)];
            const int a = i + p[0] / L, b = j + p[1] / L, d = k + p[2] / L;
            std::uint8_t& m = marks[node_index(nx, ny, a, b, d)];
            if (m) continue;
            m = 1;
            ++added;
            for (int dk = -1; dk <= 0; ++dk)
                for (int dj = -1; dj <= 0; ++dj)
                    for (int di = -1; di <= 0; ++di) {
                        const int ci = a + di, cj = b + dj, ck = d + dk;
                        if (ci < 0 || cj < 0 || ck < 0 || ci >= nx || cj >= ny || ck >= nz) continue;
                        if (t.kind[cell_mask(nx, ny, marks, ci, cj, ck)] == RefinementTemplate::unsupported) work.push_back({ci, cj, ck});
                    }
        }
    }
    return added;
}

namespace {

// Calls hex(cell, kind, lattice corners) for every hex of the refined grid, cell by cell in the
// grid's order, after closing the marks; cells the grid did not build are skipped. Returns the
// closure's count.
template <class HexFn>
std::size_t for_each_refined_hex(const BackgroundGrid& grid, std::vector<std::uint8_t>& marks, HexFn&& hex) {
    const Table& t = table();
    const int nx = grid.nx, ny = grid.ny, nz = grid.nz;
    const std::size_t closed = close_refinement_marks(nx, ny, nz, marks);
    for (int k = 0; k < nz; ++k)
        for (int j = 0; j < ny; ++j)
            for (int i = 0; i < nx; ++i) {
                const std::int32_t cell = static_cast<std::int32_t>(i + nx * (j + ny * k));
                if (!grid.built.empty() && !grid.built[static_cast<std::size_t>(cell)]) continue;
                const std::uint8_t mask = cell_mask(nx, ny, marks, i, j, k);
                const RefinementTemplate kind = t.kind[mask];
                for (const Hex& h : t.hexes[mask]) {
                    std::array<std::array<int, 3>, 8> corners;
                    for (std::size_t c = 0; c < 8; ++c) corners[c] = {L * i + h[c][0], L * j + h[c][1], L * k + h[c][2]};
                    hex(cell, kind, corners);
                }
            }
    return closed;
}

bool is_transition(RefinementTemplate kind) {
    return kind == RefinementTemplate::node || kind == RefinementTemplate::edge || kind == RefinementTemplate::face;
}

}  // namespace

RefinedGrid refine_grid(const BackgroundGrid& grid, std::vector<std::uint8_t> marks) {
    const int nx = grid.nx, ny = grid.ny, nz = grid.nz;
    RefinedGrid out;
    const std::uint64_t sx = static_cast<std::uint64_t>(L) * static_cast<std::uint64_t>(nx) + 1;
    const std::uint64_t sy = static_cast<std::uint64_t>(L) * static_cast<std::uint64_t>(ny) + 1;
    const double step = grid.size / L;
    std::unordered_map<std::uint64_t, Vertex> vertices;
    vertices.reserve(static_cast<std::size_t>(nx + 1) * static_cast<std::size_t>(ny + 1) * static_cast<std::size_t>(nz + 1));
    auto vertex = [&](int X, int Y, int Z) {
        const std::uint64_t key = static_cast<std::uint64_t>(X) + sx * (static_cast<std::uint64_t>(Y) + sy * static_cast<std::uint64_t>(Z));
        auto [it, fresh] = vertices.try_emplace(key);
        if (fresh) it->second = out.mesh.add_vertex({grid.lo.x + X * step, grid.lo.y + Y * step, grid.lo.z + Z * step});
        return it->second;
    };
    std::int32_t last_cell = -1;
    out.closure_marked = for_each_refined_hex(grid, marks, [&](std::int32_t cell, RefinementTemplate kind, const std::array<std::array<int, 3>, 8>& corners) {
        if (cell != last_cell) {
            last_cell = cell;
            if (kind == RefinementTemplate::full) ++out.refined_cells;
            if (is_transition(kind)) ++out.transition_cells;
        }
        out.transition_of.push_back(is_transition(kind) ? cell : -1);
        std::array<Vertex, 8> v;
        for (std::size_t c = 0; c < 8; ++c) v[c] = vertex(corners[c][0], corners[c][1], corners[c][2]);
        out.mesh.add_cell(v);
    });
    return out;
}

std::vector<Vec3> refined_hex_centres(const BackgroundGrid& grid, std::vector<std::uint8_t> marks) {
    std::vector<Vec3> centres;
    const double step = grid.size / L;
    for_each_refined_hex(grid, marks, [&](std::int32_t, RefinementTemplate, const std::array<std::array<int, 3>, 8>& corners) {
        Vec3 sum{0, 0, 0};
        for (const auto& c : corners) sum = sum + Vec3{double(c[0]), double(c[1]), double(c[2])};
        centres.push_back(grid.lo + sum * (step / 8.0));
    });
    return centres;
}

}  // namespace hexsheet
