// Tests of the conformal 3-refinement of a background grid (libsheet/src/grid_refinement.cpp).
#include "hexsheet/sheet/grid_refinement.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>

#include "hexsheet/hex/check.h"
#include "hexsheet/hex/grid.h"
#include "hexsheet/hex/hex_tables.h"
#include "hexsheet/hex/quality_hex.h"

namespace hexsheet {
namespace {

BackgroundGrid unit_grid(int nx, int ny, int nz) {
    BackgroundGrid g;
    g.nx = nx;
    g.ny = ny;
    g.nz = nz;
    g.size = 1.0;
    g.lo = {0, 0, 0};
    g.hi = {double(nx), double(ny), double(nz)};
    g.mesh = make_grid(nx, ny, nz, g.lo, g.hi);
    return g;
}

struct Measures {
    double volume = 0, min_scaled_jacobian = 2, boundary_area = 0;
    std::size_t boundary_quads_off_the_box = 0;
};

double quad_area(const std::array<Vec3, 4>& q) { return 0.5 * length(cross(q[2] - q[0], q[3] - q[1])); }

Measures measure(const HexMesh& mesh, const BackgroundGrid& g) {
    Measures m;
    for (Cell c : mesh.cells()) {
        const auto p = mesh.cell_points(c);
        m.volume += hex_volume(p);
        m.min_scaled_jacobian = std::min(m.min_scaled_jacobian, hex_scaled_jacobian(p));
    }
    auto on_box = [&](const Vec3& p) {
        const double e = 1e-12;
        return std::abs(p.x - g.lo.x) < e || std::abs(p.x - g.hi.x) < e || std::abs(p.y - g.lo.y) < e || std::abs(p.y - g.hi.y) < e ||
               std::abs(p.z - g.lo.z) < e || std::abs(p.z - g.hi.z) < e;
    };
    for (Face f : mesh.faces()) {
        if (!mesh.is_boundary(f)) continue;
        std::array<Vec3, 4> q;
        const auto v = mesh.face_vertices(f);
        for (int i = 0; i < 4; ++i) q[static_cast<std::size_t>(i)] = mesh.position(v[static_cast<std::size_t>(i)]);
        m.boundary_area += quad_area(q);
        if (!on_box((q[0] + q[1] + q[2] + q[3]) * 0.25)) ++m.boundary_quads_off_the_box;
    }
    return m;
}

// Boundary quads of the refined single cell that lie on its local face f (0..5, hex_tables order).
std::size_t quads_on_face(const HexMesh& mesh, int f) {
    const int axis = f / 2 == 0 ? 2 : (f / 2 == 1 ? 1 : 0);
    const double value = f % 2 == 0 ? 0.0 : 1.0;
    std::size_t n = 0;
    for (Face face : mesh.faces()) {
        if (!mesh.is_boundary(face)) continue;
        Vec3 c{0, 0, 0};
        for (Vertex v : mesh.face_vertices(face)) c = c + mesh.position(v) * 0.25;
        const double x = axis == 0 ? c.x : axis == 1 ? c.y : c.z;
        n += std::abs(x - value) < 1e-12;
    }
    return n;
}

TEST(GridRefinement, EverySetOfMarksHasATemplateOrIsClosedToAll) {
    std::array<std::size_t, 6> count{};
    for (int mask = 0; mask < 256; ++mask) ++count[static_cast<std::size_t>(refinement_template(static_cast<std::uint8_t>(mask)))];
    EXPECT_EQ(count[static_cast<std::size_t>(RefinementTemplate::none)], 1u);
    EXPECT_EQ(count[static_cast<std::size_t>(RefinementTemplate::node)], 8u);
    EXPECT_EQ(count[static_cast<std::size_t>(RefinementTemplate::edge)], 12u);
    EXPECT_EQ(count[static_cast<std::size_t>(RefinementTemplate::face)], 6u);
    EXPECT_EQ(count[static_cast<std::size_t>(RefinementTemplate::full)], 1u);
    EXPECT_EQ(refinement_template(0x05), RefinementTemplate::unsupported);  // two diagonal nodes of the bottom
    EXPECT_EQ(refinement_template(0x41), RefinementTemplate::unsupported);  // two opposite corners
    EXPECT_EQ(refinement_template(0x07), RefinementTemplate::unsupported);  // three of a face
    EXPECT_EQ(refinement_template(0x33), RefinementTemplate::face);         // the front face: 0, 1, 4, 5
}

// Each of the 28 templates on its own: valid, filling the cell exactly, and each face split by its
// own marks alone (1, 3, 7 or 9 quads for 0, 1, 2 or 4 marked nodes), which is what makes
// neighbouring templates conformal.
TEST(GridRefinement, EachTemplateFillsItsCellAndSplitsEachFaceByItsMarks) {
    const BackgroundGrid g = unit_grid(1, 1, 1);
    const std::array<std::size_t, 5> hexes{1, 4, 11, 22, 27};
    const std::array<std::size_t, 5> quads_for_marks{1, 3, 7, 0, 9};
    for (int mask = 0; mask < 256; ++mask) {
        const RefinementTemplate kind = refinement_template(static_cast<std::uint8_t>(mask));
        if (kind == RefinementTemplate::unsupported) continue;
        std::vector<std::uint8_t> marks(8);
        for (int c = 0; c < 8; ++c) marks[static_cast<std::size_t>(c)] = (mask >> c) & 1;
        // make_grid's node order is (i, j, k); VTK corner c of the one cell is node (x, y, z) of it.
        const std::array<int, 8> node_of_corner{0, 1, 3, 2, 4, 5, 7, 6};
        std::vector<std::uint8_t> grid_marks(8);
        for (int c = 0; c < 8; ++c) grid_marks[static_cast<std::size_t>(node_of_corner[static_cast<std::size_t>(c)])] = marks[static_cast<std::size_t>(c)];
        const RefinedGrid r = refine_grid(g, grid_marks);
        SCOPED_TRACE("mask " + std::to_string(mask));
        EXPECT_EQ(r.closure_marked, 0u);
        EXPECT_EQ(r.mesh.cell_count(), hexes[static_cast<std::size_t>(kind)]);
        const bool transition = kind == RefinementTemplate::node || kind == RefinementTemplate::edge || kind == RefinementTemplate::face;
        ASSERT_EQ(r.transition_of.size(), r.mesh.cell_count());
        for (std::int32_t t : r.transition_of) EXPECT_EQ(t, transition ? 0 : -1);
        EXPECT_TRUE(check(r.mesh).ok());
        const Measures m = measure(r.mesh, g);
        EXPECT_NEAR(m.volume, 1.0, 1e-12);
        EXPECT_NEAR(m.boundary_area, 6.0, 1e-12);
        EXPECT_EQ(m.boundary_quads_off_the_box, 0u);
        EXPECT_GT(m.min_scaled_jacobian, 0.2);
        for (int f = 0; f < 6; ++f) {
            int marked = 0;
            for (int i = 0; i < 4; ++i) marked += marks[static_cast<std::size_t>(hex_tables::face_vertices[static_cast<std::size_t>(f)][static_cast<std::size_t>(i)])];
            EXPECT_EQ(quads_on_face(r.mesh, f), quads_for_marks[static_cast<std::size_t>(marked)]) << "face " << f;
        }
    }
}

TEST(GridRefinement, ClosureMarksEveryNodeOfACellWithoutATemplate) {
    std::vector<std::uint8_t> marks(27, 0);  // 2 x 2 x 2 cells
    marks[0] = 1;                            // node (0, 0, 0)
    marks[4] = 1;                            // node (1, 1, 0): diagonal to it in cell (0, 0, 0)
    const std::size_t added = close_refinement_marks(2, 2, 2, marks);
    // Cell (0,0,0) gets all eight; then every cell around node (1,1,1) holds at least 4 marked
    // nodes that are not one face, and so on until the closure settles.
    EXPECT_GE(added, 6u);
    for (int k = 0; k < 2; ++k)
        for (int j = 0; j < 2; ++j)
            for (int i = 0; i < 2; ++i) {
                std::uint8_t mask = 0;
                const std::array<std::array<int, 3>, 8> corner{{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}}};
                for (int c = 0; c < 8; ++c) {
                    const auto& d = corner[static_cast<std::size_t>(c)];
                    if (marks[static_cast<std::size_t>((i + d[0]) + 3 * ((j + d[1]) + 3 * (k + d[2])))]) mask |= static_cast<std::uint8_t>(1 << c);
                }
                EXPECT_NE(refinement_template(mask), RefinementTemplate::unsupported) << i << j << k;
            }
    for (int c = 0; c < 2; ++c) EXPECT_TRUE(marks[static_cast<std::size_t>(c == 0 ? 1 : 3)]);  // the rest of cell (0,0,0)
}

// Random marks on a grid: the closed result is one conformal mesh of the whole box (no hanging
// node would leave a boundary quad inside it), all hexes positive.
TEST(GridRefinement, RandomMarksGiveAConformalMeshOfTheBox) {
    std::mt19937 rng(7);
    for (int trial = 0; trial < 20; ++trial) {
        const int nx = 2 + trial % 4, ny = 2 + (trial / 4) % 3, nz = 2 + trial % 3;
        const BackgroundGrid g = unit_grid(nx, ny, nz);
        std::vector<std::uint8_t> marks(static_cast<std::size_t>((nx + 1) * (ny + 1) * (nz + 1)), 0);
        std::bernoulli_distribution mark(trial < 10 ? 0.08 : 0.3);
        for (auto& m : marks) m = mark(rng);
        const RefinedGrid r = refine_grid(g, marks);
        SCOPED_TRACE("trial " + std::to_string(trial));
        const CheckReport report = check(r.mesh);
        EXPECT_TRUE(report.ok()) << (report.issues.empty() ? "" : report.issues.front().message);
        const Measures m = measure(r.mesh, g);
        EXPECT_NEAR(m.volume, double(nx * ny * nz), 1e-9);
        EXPECT_NEAR(m.boundary_area, 2.0 * (nx * ny + ny * nz + nx * nz), 1e-9);
        EXPECT_EQ(m.boundary_quads_off_the_box, 0u);
        EXPECT_GT(m.min_scaled_jacobian, 0.2);
        EXPECT_EQ(r.refined_cells + r.transition_cells <= std::size_t(nx * ny * nz), true);
    }
}

TEST(GridRefinement, AFullyMarkedCellBecomes27CubesOfAThird) {
    const BackgroundGrid g = unit_grid(3, 3, 3);
    std::vector<std::uint8_t> marks(64, 0);
    for (int k = 1; k <= 2; ++k)
        for (int j = 1; j <= 2; ++j)
            for (int i = 1; i <= 2; ++i) marks[static_cast<std::size_t>(i + 4 * (j + 4 * k))] = 1;
    const RefinedGrid r = refine_grid(g, marks);
    EXPECT_EQ(r.refined_cells, 1u);
    EXPECT_EQ(r.transition_cells, 26u);  // 6 face, 12 edge and 8 node templates around it
    EXPECT_EQ(r.closure_marked, 0u);
    EXPECT_EQ(r.mesh.cell_count(), 27u + 6u * 22u + 12u * 11u + 8u * 4u);
    std::size_t small_cubes = 0;
    for (Cell c : r.mesh.cells()) small_cubes += std::abs(hex_volume(r.mesh.cell_points(c)) - 1.0 / 27.0) < 1e-12 &&
                                                 hex_scaled_jacobian(r.mesh.cell_points(c)) > 1 - 1e-12;
    EXPECT_GE(small_cubes, 27u + 6u * 9u + 12u * 3u + 8u);
    EXPECT_TRUE(check(r.mesh).ok());
}

// A grid with only some cells built (a band's, see GridBand) refines to the whole refined grid
// less the hexes of the cells not built: templates depend on their own cell's marks only.
TEST(GridRefinement, CellsTheGridDidNotBuildAreLeftOutAndTheRestIsUnchanged) {
    std::mt19937 rng(11);
    for (int trial = 0; trial < 6; ++trial) {
        const int nx = 4, ny = 3, nz = 3;
        const BackgroundGrid whole = unit_grid(nx, ny, nz);
        std::vector<std::uint8_t> marks(static_cast<std::size_t>((nx + 1) * (ny + 1) * (nz + 1)), 0);
        std::bernoulli_distribution mark(0.25), keep(0.6);
        for (auto& m : marks) m = mark(rng);
        BackgroundGrid part = whole;
        part.built.resize(static_cast<std::size_t>(nx * ny * nz));
        for (auto& b : part.built) b = keep(rng);
        const RefinedGrid all = refine_grid(whole, marks);
        const RefinedGrid some = refine_grid(part, marks);
        SCOPED_TRACE("trial " + std::to_string(trial));
        // (Not check(): a random mask leaves cells touching along an edge only, a non-manifold
        // boundary that the band's blocks never make.)
        ASSERT_EQ(some.transition_of.size(), some.mesh.cell_count());
        // Each hex as its sorted corner positions (on the 1/36 lattice, so exact after rounding).
        auto key = [](const HexMesh& m, Cell c) {
            std::array<std::array<long, 3>, 8> k;
            const auto pts = m.cell_points(c);
            for (std::size_t i = 0; i < 8; ++i) k[i] = {std::lround(pts[i].x * 36), std::lround(pts[i].y * 36), std::lround(pts[i].z * 36)};
            std::sort(k.begin(), k.end());
            return k;
        };
        std::vector<std::array<std::array<long, 3>, 8>> expected, got;
        for (Cell c : all.mesh.cells()) {
            const Vec3 centre = all.mesh.cell_centre(c);
            const int i = static_cast<int>(std::floor(centre.x)), j = static_cast<int>(std::floor(centre.y)), k = static_cast<int>(std::floor(centre.z));
            if (part.built[static_cast<std::size_t>(i + nx * (j + ny * k))]) expected.push_back(key(all.mesh, c));
        }
        for (Cell c : some.mesh.cells()) got.push_back(key(some.mesh, c));
        std::sort(expected.begin(), expected.end());
        std::sort(got.begin(), got.end());
        EXPECT_EQ(got, expected);
        EXPECT_LT(got.size(), all.mesh.cell_count());
        // The centres the sizing uses are those of the hexes made, in their order.
        const std::vector<Vec3> centres = refined_hex_centres(part, marks);
        ASSERT_EQ(centres.size(), some.mesh.cell_count());
        double worst = 0.0;
        for (Cell c : some.mesh.cells()) worst = std::max(worst, length(centres[static_cast<std::size_t>(c.idx())] - some.mesh.cell_centre(c)));
        EXPECT_LT(worst, 1e-12);
    }
}

}  // namespace
}  // namespace hexsheet
