// Tests of the topology kernel (libhex/src/mesh.cpp, grid.cpp) and check() (check.cpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <random>
#include <set>

#include "hexsheet/hex/check.h"
#include "hexsheet/hex/grid.h"
#include "hexsheet/hex/hex_tables.h"
#include "hexsheet/hex/mesh.h"

namespace hexsheet {
namespace {

std::size_t boundary_face_count(const HexMesh& mesh) {
    std::size_t n = 0;
    for (Face f : mesh.faces()) n += mesh.is_boundary(f) ? 1 : 0;
    return n;
}

void expect_clean(const HexMesh& mesh) {
    CheckReport report = check(mesh);
    std::string all;
    for (const auto& issue : report.issues) all += std::string(to_string(issue.kind)) + ": " + issue.message + "\n";
    EXPECT_TRUE(report.ok()) << report.issue_count << " issues:\n" << all;
}

class GridCounts : public ::testing::TestWithParam<std::array<int, 3>> {};

TEST_P(GridCounts, CountsEulerAndBoundary) {
    auto [n, m, k] = GetParam();
    HexMesh mesh = make_grid(n, m, k);
    const std::size_t v = static_cast<std::size_t>((n + 1) * (m + 1) * (k + 1));
    const std::size_t e = static_cast<std::size_t>(n * (m + 1) * (k + 1) + (n + 1) * m * (k + 1) + (n + 1) * (m + 1) * k);
    const std::size_t f = static_cast<std::size_t>((n + 1) * m * k + n * (m + 1) * k + n * m * (k + 1));
    const std::size_t c = static_cast<std::size_t>(n * m * k);
    EXPECT_EQ(mesh.vertex_count(), v);
    EXPECT_EQ(mesh.edge_count(), e);
    EXPECT_EQ(mesh.face_count(), f);
    EXPECT_EQ(mesh.cell_count(), c);
    // A block is a ball: V - E + F - C = 1.
    EXPECT_EQ(static_cast<long long>(v) - static_cast<long long>(e) + static_cast<long long>(f) - static_cast<long long>(c), 1);
    EXPECT_EQ(boundary_face_count(mesh), static_cast<std::size_t>(2 * (n * m + m * k + n * k)));
    // Every interior face has two cells, every boundary face one.
    for (Face face : mesh.faces()) {
        const auto& fc = mesh.face_cells(face);
        EXPECT_TRUE(fc[0].is_valid() || fc[1].is_valid());
    }
    // Vertex valence: corners of the block have 1 cell, interior vertices 8.
    EXPECT_EQ(mesh.vertex_cells(Vertex(0)).size(), 1u);
    if (n > 1 && m > 1 && k > 1) {
        Vertex inner(1 + (n + 1) * (1 + (m + 1) * 1));
        EXPECT_EQ(mesh.vertex_cells(inner).size(), 8u);
        EXPECT_FALSE(mesh.is_boundary(inner));
    }
    EXPECT_TRUE(mesh.is_boundary(Vertex(0)));
    expect_clean(mesh);
}

INSTANTIATE_TEST_SUITE_P(Sizes, GridCounts,
                         ::testing::Values(std::array<int, 3>{1, 1, 1}, std::array<int, 3>{2, 2, 2}, std::array<int, 3>{3, 3, 3},
                                           std::array<int, 3>{4, 2, 3}, std::array<int, 3>{1, 5, 2}, std::array<int, 3>{7, 6, 5}));

TEST(HexMesh, UnitCubeHasOutwardFacesAndTwelveEdges) {
    HexMesh mesh = make_grid(1, 1, 1);
    Cell c(0);
    auto edges = mesh.cell_edges(c);
    std::set<Edge> distinct(edges.begin(), edges.end());
    EXPECT_EQ(distinct.size(), 12u);
    for (int e = 0; e < 12; ++e) {
        auto ev = mesh.edge_vertices(edges[e]);
        std::set<Vertex> got{ev[0], ev[1]};
        std::set<Vertex> want{mesh.cell_vertices(c)[hex_tables::edge_vertices[e][0]], mesh.cell_vertices(c)[hex_tables::edge_vertices[e][1]]};
        EXPECT_EQ(got, want) << "edge " << e;
    }
    // Outward: the normal of each half-face (Newell) points away from the centre.
    Vec3 centre;
    for (const Vec3& p : mesh.cell_points(c)) centre += p / 8.0;
    EXPECT_LT(length(mesh.cell_centre(c) - Vec3{0.5, 0.5, 0.5}), 1e-15);
    for (HalfFace h : mesh.cell_halffaces(c)) {
        auto vs = mesh.halfface_vertices(h);
        Vec3 a = mesh.position(vs[0]), b = mesh.position(vs[1]), d = mesh.position(vs[3]);
        Vec3 normal = cross(b - a, d - a);
        Vec3 mid = (mesh.position(vs[0]) + mesh.position(vs[2])) / 2.0;
        EXPECT_GT(dot(normal, mid - centre), 0.0);
    }
}

TEST(HexMesh, RadialOrderAroundEdges) {
    HexMesh mesh = make_grid(2, 2, 2);
    for (Edge e : mesh.edges()) {
        auto cells = mesh.edge_cells(e);
        std::size_t faces = mesh.edge_faces(e).size();
        // Interior edge: closed fan, as many cells as faces; boundary: one fewer cell than faces.
        if (mesh.is_boundary(e)) {
            EXPECT_EQ(cells.size() + 1, faces) << e;
        } else {
            EXPECT_EQ(cells.size(), faces) << e;
        }
        std::set<Cell> distinct(cells.begin(), cells.end());
        EXPECT_EQ(distinct.size(), cells.size());
        for (std::size_t i = 0; i + 1 < cells.size(); ++i) {
            auto a = mesh.cell_neighbors(cells[i]);
            EXPECT_NE(std::find(a.begin(), a.end(), cells[i + 1]), a.end()) << "cells " << cells[i] << " and " << cells[i + 1] << " around " << e;
        }
    }
    Vertex a(1 + 3 * (1 + 3 * 1)), b(1 + 3 * (1 + 3 * 2));  // the vertical interior edge at the centre
    Edge centre = mesh.find_edge(a, b);
    ASSERT_TRUE(centre.is_valid());
    EXPECT_EQ(mesh.edge_cells(centre).size(), 4u);
}

TEST(HexMesh, AddCellRejectsMisuseAndLeavesMeshUnchanged) {
    HexMesh mesh = make_grid(1, 1, 2);
    std::array<Vertex, 8> first = mesh.cell_vertices(Cell(0));
    auto repeated = first;
    repeated[3] = repeated[0];
    EXPECT_THROW(mesh.add_cell(repeated), std::invalid_argument);
    auto bad = first;
    bad[0] = Vertex(1000);
    EXPECT_THROW(mesh.add_cell(bad), std::invalid_argument);
    // The same cell again: its faces would be used with the same orientation (overlap).
    EXPECT_THROW(mesh.add_cell(first), std::invalid_argument);
    // A mirrored copy below cell 0's top: shares face with wrong orientation.
    std::array<Vertex, 8> mirrored{first[0], first[3], first[2], first[1], first[4], first[7], first[6], first[5]};
    EXPECT_THROW(mesh.add_cell(mirrored), std::invalid_argument);
    // A third cell on the middle face (between cells 0 and 1).
    std::array<Vertex, 8> top = mesh.cell_vertices(Cell(0));
    std::array<Vertex, 8> third;
    for (int i = 0; i < 4; ++i) third[i] = top[4 + i];
    for (int i = 0; i < 4; ++i) third[4 + i] = mesh.add_vertex({0.0 + i, 5.0, 5.0});
    EXPECT_THROW(mesh.add_cell(third), std::invalid_argument);
    EXPECT_EQ(mesh.cell_count(), 2u);
    EXPECT_EQ(mesh.face_count(), 11u);
    EXPECT_THROW(mesh.delete_cell(Cell(7)), std::invalid_argument);
    EXPECT_THROW(mesh.set_position(Vertex(-1), {}), std::invalid_argument);
}

TEST(HexMesh, DeleteAndCompactRemovesWhatIsUnused) {
    HexMesh mesh = make_grid(3, 1, 1);
    auto material = mesh.add_property<Cell, int>("material", 0);
    for (Cell c : mesh.cells()) material[c] = 10 + c.idx();
    auto mark = mesh.add_property<Vertex, double>("mark", -1.0);
    for (Vertex v : mesh.vertices()) mark[v] = v.idx() * 0.5;
    mesh.delete_cell(Cell(1));
    EXPECT_EQ(mesh.cell_count(), 2u);
    // The two faces shared with cell 1 stay (boundary now); only cell 1's 4 side faces go.
    EXPECT_EQ(mesh.face_count(), 16u - 4u);
    EXPECT_EQ(mesh.vertex_count(), 16u);  // every vertex is still used
    expect_clean(mesh);
    mesh.delete_cell(Cell(0));
    EXPECT_EQ(mesh.vertex_count(), 8u);  // the x = 0 and x = 1 layers are unused now
    auto maps = mesh.collect_garbage();
    EXPECT_EQ(mesh.cell_slots(), 1u);
    EXPECT_EQ(maps.cells[Cell(2)], Cell(0));
    EXPECT_FALSE(maps.cells[Cell(0)].is_valid());
    EXPECT_EQ(material[Cell(0)], 12);
    for (std::int32_t old = 0; old < 16; ++old) {
        Vertex now = maps.vertices[Vertex(old)];
        if (now.is_valid()) {
            EXPECT_DOUBLE_EQ(mark[now], old * 0.5);
        }
    }
    expect_clean(mesh);
    EXPECT_EQ(mesh.face_count(), 6u);
    EXPECT_EQ(mesh.edge_count(), 12u);
}

TEST(HexMesh, GridPartIsTheWholeGridWithTheOtherCellsDeleted) {
    const int nx = 5, ny = 4, nz = 3;
    const Vec3 lo{-1.0, 0.5, 2.0}, hi{1.5, 2.0, 2.7};
    std::mt19937 rng(7);
    for (int trial = 0; trial < 6; ++trial) {
        std::vector<std::uint8_t> keep(static_cast<std::size_t>(nx * ny * nz));
        for (auto& k : keep) k = (rng() % 3) != 0;
        if (trial == 0) std::fill(keep.begin(), keep.end(), 1);
        HexMesh part = make_grid_part(nx, ny, nz, lo, hi, keep);
        HexMesh whole = make_grid(nx, ny, nz, lo, hi);
        for (std::size_t c = 0; c < keep.size(); ++c)
            if (!keep[c]) whole.delete_cell(Cell(static_cast<std::int32_t>(c)));
        whole.collect_garbage();
        ASSERT_EQ(part.cell_count(), whole.cell_count());
        ASSERT_EQ(part.vertex_count(), whole.vertex_count());
        EXPECT_EQ(part.edge_count(), whole.edge_count());
        EXPECT_EQ(part.face_count(), whole.face_count());
        EXPECT_EQ(boundary_face_count(part), boundary_face_count(whole));
        for (Vertex v : part.vertices()) EXPECT_EQ(part.position(v), whole.position(v)) << "vertex " << v.idx();
        for (Cell c : part.cells())
            for (std::size_t k = 0; k < 8; ++k) EXPECT_EQ(part.cell_vertices(c)[k], whole.cell_vertices(c)[k]) << "cell " << c.idx();
        // (A random part may touch itself along edges: check() would rightly call it non-manifold.)
        if (trial == 0) expect_clean(part);
    }
    const std::vector<std::uint8_t> none(static_cast<std::size_t>(nx * ny * nz), 0);
    EXPECT_EQ(make_grid_part(nx, ny, nz, lo, hi, none).vertex_count(), 0u);
    const std::vector<std::uint8_t> short_mask(5, 1);
    EXPECT_THROW(make_grid_part(nx, ny, nz, lo, hi, short_mask), std::invalid_argument);
}

TEST(HexMesh, ShrinkToFitKeepsTheMeshAndItsProperties) {
    HexMesh mesh = make_grid(4, 3, 2);
    auto material = mesh.add_property<Cell, int>("material", 0);
    for (Cell c : mesh.cells()) material[c] = 3 * c.idx();
    mesh.delete_cell(Cell(5));
    mesh.collect_garbage();
    const HexMesh before = mesh;
    mesh.shrink_to_fit();
    ASSERT_EQ(mesh.cell_count(), before.cell_count());
    for (Vertex v : before.vertices()) EXPECT_EQ(mesh.position(v), before.position(v));
    for (Cell c : before.cells()) {
        EXPECT_EQ(mesh.cell_vertices(c), before.cell_vertices(c));
        EXPECT_EQ(mesh.vertex_cells(mesh.cell_vertices(c)[0]).size(), before.vertex_cells(before.cell_vertices(c)[0]).size());
    }
    for (Cell c : mesh.cells()) EXPECT_EQ(material[c], (*before.find_property<Cell, int>("material"))[c]);
    expect_clean(mesh);
    // Still editable: grow past the shrunk capacity and compact again.
    const Vertex extra = mesh.add_vertex({9, 9, 9});
    mesh.delete_vertex(extra);
    mesh.delete_cell(Cell(static_cast<std::int32_t>(mesh.cell_slots()) - 1));  // a corner of the block
    mesh.collect_garbage();
    EXPECT_EQ(mesh.cell_count(), before.cell_count() - 1);
    expect_clean(mesh);
}

TEST(HexMesh, PropertiesHaveDefaultsFollowGrowthAndCanBeRemoved) {
    HexMesh mesh;
    auto weight = mesh.add_property<Vertex, double>("weight", 2.5);
    EXPECT_THROW((mesh.add_property<Vertex, double>("weight", 1.0)), std::invalid_argument);
    Vertex v = mesh.add_vertex({1, 2, 3});
    EXPECT_DOUBLE_EQ(weight[v], 2.5);
    EXPECT_TRUE((mesh.find_property<Vertex, double>("weight").has_value()));
    EXPECT_FALSE((mesh.find_property<Vertex, int>("weight").has_value()));  // wrong type
    EXPECT_FALSE((mesh.find_property<Vertex, double>("nothing").has_value()));
    EXPECT_THROW(mesh.remove_property<Vertex>("position"), std::invalid_argument);
    EXPECT_TRUE(mesh.remove_property<Vertex>("weight"));
    EXPECT_FALSE(mesh.remove_property<Vertex>("weight"));
    {
        ScopedProperty<Vertex, int> scratch(mesh, 7);
        EXPECT_EQ(scratch[v], 7);
        EXPECT_TRUE(mesh.vertex_properties().contains(scratch.name()));
    }
    EXPECT_TRUE(mesh.vertex_properties().names().empty());
}

TEST(HexMesh, CopyAndMoveKeepEverything) {
    HexMesh mesh = make_grid(2, 2, 1);
    auto tag = mesh.add_property<Cell, int>("tag", 3);
    tag[Cell(1)] = 9;
    HexMesh copy = mesh;
    mesh.delete_cell(Cell(0));
    EXPECT_EQ(copy.cell_count(), 4u);
    EXPECT_EQ((*copy.find_property<Cell, int>("tag"))[Cell(1)], 9);
    expect_clean(copy);
    HexMesh moved = std::move(copy);
    EXPECT_EQ(moved.cell_count(), 4u);
    expect_clean(moved);
    EXPECT_EQ(copy.cell_count(), 0u);  // NOLINT(bugprone-use-after-move): documented empty state
    copy = moved;
    expect_clean(copy);
}

TEST(HexMesh, RandomEditSequencesStayValid) {
    for (unsigned seed = 1; seed <= 6; ++seed) {
        std::mt19937 rng(seed);
        HexMesh mesh = make_grid(4, 3, 3);
        auto id = mesh.add_property<Cell, int>("id", -1);
        int next_id = 0;
        for (Cell c : mesh.cells()) id[c] = next_id++;
        // Remember each live cell's vertex positions by id, to re-add and to check after compaction.
        std::map<int, std::array<Vec3, 8>> geometry;
        for (Cell c : mesh.cells()) geometry[id[c]] = mesh.cell_points(c);
        std::vector<std::array<Vertex, 8>> removed;
        for (int step = 0; step < 40; ++step) {
            int action = std::uniform_int_distribution<int>(0, 9)(rng);
            std::vector<Cell> live(mesh.cells().begin(), mesh.cells().end());
            if (action < 5 && live.size() > 1) {
                // Batch delete of up to 3 cells, keeping vertices so they can be reused.
                std::vector<Cell> batch;
                for (int i = 0; i < 3; ++i) batch.push_back(live[std::uniform_int_distribution<std::size_t>(0, live.size() - 1)(rng)]);
                std::sort(batch.begin(), batch.end());
                batch.erase(std::unique(batch.begin(), batch.end()), batch.end());
                for (Cell c : batch) removed.push_back(mesh.cell_vertices(c));
                batch.push_back(batch.front());  // duplicates are allowed in a batch
                mesh.delete_cells(batch, DeleteOptions{false});
            } else if (action < 8 && !removed.empty()) {
                // Put a removed cell back (its vertices are still live).
                auto vs = removed.back();
                removed.pop_back();
                bool all_live = std::all_of(vs.begin(), vs.end(), [&](Vertex v) { return mesh.is_live(v); });
                if (all_live) {
                    Cell c = mesh.add_cell(vs);
                    id[c] = next_id++;
                }
            } else {
                auto maps = mesh.collect_garbage();
                for (auto& vs : removed)
                    for (auto& v : vs) v = maps.vertices[v];
            }
            CheckOptions options;
            CheckReport report = check(mesh, options);
            // Random deletion leaves unused vertices and non-manifold boundaries, which check()
            // must report; the structure itself must stay sound.
            EXPECT_EQ(report.count(CheckIssueKind::broken_adjacency), 0u) << "seed " << seed << " step " << step;
            EXPECT_EQ(report.count(CheckIssueKind::inconsistent_orientation), 0u) << "seed " << seed << " step " << step;
            EXPECT_EQ(report.count(CheckIssueKind::inverted_cell), 0u) << "seed " << seed << " step " << step;
            EXPECT_EQ(report.issue_count, report.count(CheckIssueKind::dangling_entity) + report.count(CheckIssueKind::non_manifold_edge) +
                                              report.count(CheckIssueKind::non_manifold_vertex));
            for (const auto& issue : report.issues)
                if (issue.kind == CheckIssueKind::dangling_entity) {
                    EXPECT_NE(issue.message.find("vertex"), std::string::npos) << issue.message;
                }
            for (Cell c : mesh.cells()) ASSERT_GE(id[c], 0);
        }
    }
}

TEST(Check, FindsInvertedCellsAndNonManifoldBoundary) {
    HexMesh mesh = make_grid(2, 1, 1);
    mesh.set_position(Vertex(1), {3.0, 0.0, 0.0});  // pushes vertex 1 past vertex 2's side: inverts cell 0's corner
    CheckReport report = check(mesh);
    EXPECT_GE(report.count(CheckIssueKind::inverted_cell), 1u);
    // Two cubes sharing only an edge: the boundary is non-manifold along it.
    HexMesh pair;
    std::vector<Vertex> v;
    for (int k = 0; k <= 1; ++k)
        for (int j = 0; j <= 2; ++j)
            for (int i = 0; i <= 2; ++i) v.push_back(pair.add_vertex({double(i), double(j), double(k)}));
    auto at = [&](int i, int j, int k) { return v[static_cast<std::size_t>(i + 3 * (j + 3 * k))]; };
    pair.add_cell({at(0, 0, 0), at(1, 0, 0), at(1, 1, 0), at(0, 1, 0), at(0, 0, 1), at(1, 0, 1), at(1, 1, 1), at(0, 1, 1)});
    pair.add_cell({at(1, 1, 0), at(2, 1, 0), at(2, 2, 0), at(1, 2, 0), at(1, 1, 1), at(2, 1, 1), at(2, 2, 1), at(1, 2, 1)});
    CheckReport r2 = check(pair);
    EXPECT_EQ(r2.count(CheckIssueKind::non_manifold_edge), 1u);
    // Two cubes sharing one vertex: a non-manifold node.
    HexMesh corner;
    std::vector<Vertex> w;
    for (int k = 0; k <= 2; ++k)
        for (int j = 0; j <= 2; ++j)
            for (int i = 0; i <= 2; ++i) w.push_back(corner.add_vertex({double(i), double(j), double(k)}));
    auto at2 = [&](int i, int j, int k) { return w[static_cast<std::size_t>(i + 3 * (j + 3 * k))]; };
    corner.add_cell({at2(0, 0, 0), at2(1, 0, 0), at2(1, 1, 0), at2(0, 1, 0), at2(0, 0, 1), at2(1, 0, 1), at2(1, 1, 1), at2(0, 1, 1)});
    corner.add_cell({at2(1, 1, 1), at2(2, 1, 1), at2(2, 2, 1), at2(1, 2, 1), at2(1, 1, 2), at2(2, 1, 2), at2(2, 2, 2), at2(1, 2, 2)});
    CheckReport r3 = check(corner);
    EXPECT_EQ(r3.count(CheckIssueKind::non_manifold_vertex), 1u);
    EXPECT_EQ(r3.count(CheckIssueKind::non_manifold_edge), 0u);
    EXPECT_EQ(r3.count(CheckIssueKind::dangling_entity), 27u - 15u);  // unused vertices
}

}  // namespace
}  // namespace hexsheet
