// Tests of pillow (libsheet/src/pillow.cpp) and extract_sheet (extract_sheet.cpp), which undo
// each other.
#include <gtest/gtest.h>

#include <random>

#include "hexsheet/hex/grid.h"
#include "hexsheet/hex/sheets.h"
#include "hexsheet/sheet/extract_sheet.h"
#include "hexsheet/sheet/hex_set_boundary.h"
#include "hexsheet/sheet/pillow.h"
#include "sheet/sheet_test_support.h"

namespace hexsheet {
namespace {

std::vector<Cell> all_cells(const HexMesh& mesh) { return {mesh.cells().begin(), mesh.cells().end()}; }

std::vector<Cell> box_of_cells(const HexMesh& mesh, int nx, int ny, std::array<int, 3> lo, std::array<int, 3> hi) {
    std::vector<Cell> out;
    for (int k = lo[2]; k < hi[2]; ++k)
        for (int j = lo[1]; j < hi[1]; ++j)
            for (int i = lo[0]; i < hi[0]; ++i) out.push_back(Cell(i + nx * (j + ny * k)));
    (void)mesh;
    return out;
}

TEST(Pillow, WholeGridAddsOneHexPerBoundaryQuadAndOneClosedSheet) {
    for (auto [n, m, k] : std::vector<std::array<int, 3>>{{1, 1, 1}, {2, 3, 4}, {3, 3, 3}}) {
        HexMesh mesh = make_grid(n, m, k);
        auto material = mesh.add_property<Cell, int>("material", 0);
        for (Cell c : mesh.cells()) material[c] = 5;
        const std::size_t boundary_quads = static_cast<std::size_t>(2 * (n * m + m * k + n * k));
        auto report = pillow(mesh, all_cells(mesh));
        ASSERT_TRUE(report.ok()) << report.error().message;
        EXPECT_EQ(report.value().new_hexes.size(), boundary_quads);
        EXPECT_EQ(mesh.cell_count(), static_cast<std::size_t>(n * m * k) + boundary_quads);
        test::expect_valid(mesh, "after pillow");
        SheetSet sheets = compute_sheets(mesh);
        EXPECT_EQ(sheets.sheets.size(), static_cast<std::size_t>(n + m + k + 1));
        std::size_t closed = 0;
        for (const Sheet& s : sheets.sheets) closed += s.closed() ? 1 : 0;
        EXPECT_EQ(closed, 1u);
        for (Cell c : mesh.cells()) EXPECT_EQ(material[c], 5);  // new hexes take the material
    }
}

TEST(Pillow, ThenExtractGivesBackTheOriginalMesh) {
    HexMesh mesh = make_grid(3, 2, 2, {0, 0, 0}, {3, 2, 2});
    HexMesh original = mesh;
    auto report = pillow(mesh, all_cells(mesh));
    ASSERT_TRUE(report.ok());
    auto extracted = extract_sheet(mesh, report.value().sheet_edge);
    ASSERT_TRUE(extracted.ok()) << extracted.error().message;
    EXPECT_EQ(extracted.value().removed_hexes, report.value().new_hexes.size());
    mesh.collect_garbage();
    test::expect_valid(mesh, "after extract");
    EXPECT_EQ(mesh.cell_count(), original.cell_count());
    EXPECT_EQ(mesh.vertex_count(), original.vertex_count());
    EXPECT_EQ(mesh.face_count(), original.face_count());
    EXPECT_EQ(mesh.edge_count(), original.edge_count());
    for (Vertex v : original.vertices()) EXPECT_EQ(mesh.position(v), original.position(v)) << v;
    EXPECT_EQ(test::cell_shapes(mesh), test::cell_shapes(original));
}

TEST(Pillow, InteriorBlockAndLShape) {
    HexMesh mesh = make_grid(4, 4, 4);
    auto set = box_of_cells(mesh, 4, 4, {1, 1, 1}, {3, 3, 3});
    auto report = pillow(mesh, set);
    ASSERT_TRUE(report.ok()) << report.error().message;
    EXPECT_EQ(report.value().new_hexes.size(), 24u);
    EXPECT_EQ(report.value().new_vertices.size(), 26u);
    test::expect_valid(mesh);
    EXPECT_EQ(compute_sheets(mesh).sheets.size(), 13u);
    // An L-shaped set (concave edge) is fine too.
    HexMesh l = make_grid(2, 2, 1);
    std::vector<Cell> lset{Cell(0), Cell(1), Cell(2)};
    auto lr = pillow(l, lset);
    ASSERT_TRUE(lr.ok()) << lr.error().message;
    EXPECT_EQ(lr.value().new_hexes.size(), 14u);  // 3*6 - 2*2 shared faces
    test::expect_valid(l);
}

TEST(Pillow, RefusesNonManifoldSetsAndSaysWhere) {
    HexMesh mesh = make_grid(2, 2, 2);
    // Cells (0,0,0) and (1,1,0) share only an edge.
    std::vector<Cell> edge_pair{Cell(0), Cell(3)};
    auto b = hex_set_boundary(mesh, edge_pair);
    EXPECT_EQ(b.non_manifold_edges.size(), 1u);
    auto r = pillow(mesh, edge_pair);
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.error().message.find("non-manifold edge"), std::string::npos) << r.error().message;
    // Cells (0,0,0) and (1,1,1) share only a vertex: a non-manifold node.
    std::vector<Cell> vertex_pair{Cell(0), Cell(7)};
    auto bv = hex_set_boundary(mesh, vertex_pair);
    EXPECT_TRUE(bv.non_manifold_edges.empty());
    EXPECT_EQ(bv.non_manifold_vertices.size(), 1u);
    auto rv = pillow(mesh, vertex_pair);
    ASSERT_FALSE(rv.ok());
    EXPECT_NE(rv.error().message.find("non-manifold vertex 13"), std::string::npos) << rv.error().message;
    EXPECT_EQ(mesh.cell_count(), 8u);  // unchanged
    EXPECT_FALSE(pillow(mesh, std::vector<Cell>{}).ok());
    EXPECT_THROW(pillow(mesh, std::vector<Cell>{Cell(99)}), std::invalid_argument);
}

TEST(ExtractSheet, InteriorLayerOfAGrid) {
    for (auto [n, m, k] : std::vector<std::array<int, 3>>{{3, 2, 2}, {4, 3, 5}}) {
        HexMesh mesh = make_grid(n, m, k);
        // An x-edge of layer i = 1: from vertex (1, 0, 0) to (2, 0, 0).
        Edge e = mesh.find_edge(Vertex(1), Vertex(2));
        auto r = extract_sheet(mesh, e);
        ASSERT_TRUE(r.ok()) << r.error().message;
        EXPECT_EQ(mesh.cell_count(), static_cast<std::size_t>((n - 1) * m * k));
        EXPECT_EQ(r.value().removed_hexes, static_cast<std::size_t>(m * k));
        mesh.collect_garbage();
        test::expect_valid(mesh);
        EXPECT_EQ(compute_sheets(mesh).sheets.size(), static_cast<std::size_t>(n - 1 + m + k));
    }
}

TEST(ExtractSheet, RefusesFixedPairsAndDegenerateResults) {
    HexMesh mesh = make_grid(3, 1, 1);
    auto fixed = mesh.add_property<Vertex, std::uint8_t>("fixed", 0);
    fixed[Vertex(1)] = 1;
    fixed[Vertex(2)] = 1;
    auto r = extract_sheet(mesh, mesh.find_edge(Vertex(1), Vertex(2)));
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.error().message.find("fixed"), std::string::npos);
    EXPECT_EQ(mesh.cell_count(), 3u);
    // A single layer grid: extracting its only y-sheet would leave nothing to glue, which is
    // fine (the mesh becomes empty of that layer); extracting the only sheet in a 1x1x1 removes it.
    HexMesh one = make_grid(1, 1, 1);
    auto all = extract_sheet(one, Edge(0));
    ASSERT_TRUE(all.ok());
    EXPECT_EQ(one.cell_count(), 0u);
}

TEST(PillowAndExtract, RandomSequencesStayValid) {
    int pillows = 0, extractions = 0;
    for (unsigned seed = 1; seed <= 4; ++seed) {
        std::mt19937 rng(seed);
        HexMesh mesh = make_grid(4, 4, 3);
        for (int step = 0; step < 8; ++step) {
            std::vector<Cell> live = all_cells(mesh);
            if (live.empty()) break;
            if (step % 2 == 0) {
                // Pillow a random axis-aligned block of cells (chosen by centre position).
                std::uniform_int_distribution<int> pick(0, static_cast<int>(live.size()) - 1);
                Cell seed_cell = live[static_cast<std::size_t>(pick(rng))];
                Vec3 centre;
                for (const Vec3& p : mesh.cell_points(seed_cell)) centre += p / 8.0;
                std::vector<Cell> set;
                for (Cell c : live) {
                    Vec3 cc;
                    for (const Vec3& p : mesh.cell_points(c)) cc += p / 8.0;
                    if (std::abs(cc.x - centre.x) < 0.3 && std::abs(cc.y - centre.y) < 0.3 && std::abs(cc.z - centre.z) < 0.4) set.push_back(c);
                }
                auto r = pillow(mesh, set);
                if (r.ok()) {
                    ++pillows;
                } else {
                    EXPECT_NE(r.error().message.find("manifold"), std::string::npos) << r.error().message;
                }
            } else {
                std::vector<Edge> edges(mesh.edges().begin(), mesh.edges().end());
                Edge e = edges[std::uniform_int_distribution<std::size_t>(0, edges.size() - 1)(rng)];
                std::size_t before = mesh.cell_count();
                auto r = extract_sheet(mesh, e);
                if (r.ok()) {
                    ++extractions;
                } else {
                    EXPECT_EQ(mesh.cell_count(), before) << r.error().message;
                }
            }
            if (step % 3 == 2) mesh.collect_garbage();
            CheckReport report = check(mesh, CheckOptions{false, 20});
            EXPECT_EQ(report.count(CheckIssueKind::broken_adjacency), 0u) << "seed " << seed << " step " << step;
            EXPECT_EQ(report.count(CheckIssueKind::inconsistent_orientation), 0u) << "seed " << seed << " step " << step;
            EXPECT_EQ(report.count(CheckIssueKind::dangling_entity), 0u) << "seed " << seed << " step " << step;
        }
    }
    // The sequences must exercise both operations, not only their refusals.
    EXPECT_GE(pillows, 6);
    EXPECT_GE(extractions, 6);
}

}  // namespace
}  // namespace hexsheet
