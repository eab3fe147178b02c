// Tests of sheets and chords (libhex/src/sheets.cpp, chords.cpp) against counts made by hand.
#include <gtest/gtest.h>

#include <set>

#include "hexsheet/hex/chords.h"
#include "hexsheet/hex/grid.h"
#include "hexsheet/hex/check.h"
#include "hexsheet/hex/sheets.h"
#include "twisted_ring.h"

namespace hexsheet {
namespace {

class GridDual : public ::testing::TestWithParam<std::array<int, 3>> {};

TEST_P(GridDual, SheetAndChordCounts) {
    auto [n, m, k] = GetParam();
    HexMesh mesh = make_grid(n, m, k);
    SheetSet sheets = compute_sheets(mesh);
    ASSERT_EQ(sheets.sheets.size(), static_cast<std::size_t>(n + m + k));
    std::size_t hex_total = 0;
    for (const Sheet& s : sheets.sheets) {
        EXPECT_TRUE(s.boundary);
        EXPECT_FALSE(s.self_intersecting);
        hex_total += s.hexes.size();
        // A layer orthogonal to x holds m*k hexes and (m+1)(k+1) edges, and so on.
        std::set<std::size_t> layer_sizes{static_cast<std::size_t>(m * k), static_cast<std::size_t>(n * k), static_cast<std::size_t>(n * m)};
        EXPECT_TRUE(layer_sizes.count(s.hexes.size())) << s.hexes.size();
    }
    EXPECT_EQ(hex_total, 3 * mesh.cell_count());  // every hex in exactly three sheets
    ChordSet chords = compute_chords(mesh);
    ASSERT_EQ(chords.chords.size(), static_cast<std::size_t>(n * m + m * k + n * k));
    std::size_t chord_hexes = 0;
    for (const Chord& c : chords.chords) {
        EXPECT_TRUE(c.boundary);
        EXPECT_FALSE(c.self_intersecting);
        EXPECT_EQ(c.faces.size(), c.hexes.size() + 1);  // a column of h hexes has h+1 faces
        chord_hexes += c.hexes.size();
    }
    EXPECT_EQ(chord_hexes, 3 * mesh.cell_count());
}

INSTANTIATE_TEST_SUITE_P(Sizes, GridDual,
                         ::testing::Values(std::array<int, 3>{1, 1, 1}, std::array<int, 3>{2, 3, 4}, std::array<int, 3>{5, 1, 2},
                                           std::array<int, 3>{6, 6, 6}));

TEST(Sheets, IdsFollowTheLowestEdgeAndLocalLookupAgrees) {
    HexMesh mesh = make_grid(3, 4, 2);
    SheetSet sheets = compute_sheets(mesh);
    std::int32_t previous_lowest = -1;
    for (const Sheet& s : sheets.sheets) {
        ASSERT_FALSE(s.edges.empty());
        EXPECT_GT(s.edges.front().idx(), previous_lowest);
        previous_lowest = s.edges.front().idx();
        for (Edge e : s.edges) EXPECT_EQ(sheets.edge_sheet[e], s.id);
        Sheet local = sheet_of_edge(mesh, s.edges[s.edges.size() / 2]);
        EXPECT_EQ(local.edges, s.edges);
        EXPECT_EQ(local.hexes, s.hexes);
        EXPECT_EQ(local.boundary, s.boundary);
    }
    EXPECT_EQ(sheets.edge_sheet[Edge(0)], 0);
    // A hex's three sheets are distinct, and each holds the hex.
    for (Cell c : mesh.cells()) {
        auto ids = sheets.cell_sheets[c];
        EXPECT_NE(ids[0], ids[1]);
        EXPECT_NE(ids[1], ids[2]);
        for (auto id : ids) {
            const auto& hexes = sheets.sheets[static_cast<std::size_t>(id)].hexes;
            EXPECT_TRUE(std::binary_search(hexes.begin(), hexes.end(), c));
        }
    }
    auto p = store_sheet_ids(mesh, sheets);
    EXPECT_EQ(p[Edge(0)], 0);
    ChordSet chords = compute_chords(mesh);
    for (const Chord& c : chords.chords) {
        Chord local = chord_of_face(mesh, c.faces.back());
        EXPECT_EQ(local.faces, c.faces);
        EXPECT_EQ(local.hexes, c.hexes);
    }
}

TEST(Sheets, HollowBlockSplitsTheCentralColumns) {
    HexMesh mesh = make_grid(3, 3, 3);
    mesh.delete_cell(Cell(13));  // the centre
    mesh.collect_garbage();
    // Every layer stays connected (the middle layers become rings): still 9 sheets.
    SheetSet sheets = compute_sheets(mesh);
    EXPECT_EQ(sheets.sheets.size(), 9u);
    // 27 columns, of which the 3 through the centre are cut in two.
    ChordSet chords = compute_chords(mesh);
    EXPECT_EQ(chords.chords.size(), 30u);
    std::size_t short_columns = 0;
    for (const Chord& c : chords.chords) short_columns += c.hexes.size() == 1 ? 1 : 0;
    EXPECT_EQ(short_columns, 6u);
}

TEST(Sheets, LShapedBlock) {
    HexMesh mesh = make_grid(2, 2, 1);
    mesh.delete_cell(Cell(3));  // cell (1, 1, 0)
    mesh.collect_garbage();
    EXPECT_EQ(compute_sheets(mesh).sheets.size(), 5u);
    EXPECT_EQ(compute_chords(mesh).chords.size(), 7u);
}

TEST(Sheets, TwistedRingHasASelfIntersectingSheetAndAClosedChord) {
    HexMesh mesh = test::make_twisted_ring(8);
    CheckReport report = check(mesh);
    EXPECT_TRUE(report.ok()) << (report.issues.empty() ? "" : report.issues[0].message);
    SheetSet sheets = compute_sheets(mesh);
    // Each hex is its own layer across the ring (8 sheets of its 4 edges along the ring), and all
    // cross-section edges form one sheet that runs through every hex twice.
    ASSERT_EQ(sheets.sheets.size(), 9u);
    std::size_t self = 0;
    for (const Sheet& s : sheets.sheets) {
        EXPECT_TRUE(s.boundary);
        EXPECT_EQ(s.hexes.size(), s.self_intersecting ? 8u : 1u);
        if (!s.self_intersecting) {
            EXPECT_EQ(s.edges.size(), 4u);
        } else {
            ++self;
            EXPECT_EQ(s.edges.size(), 8u * 4u);  // every cross-section edge
            EXPECT_TRUE(sheet_of_edge(mesh, s.edges[3]).self_intersecting);
        }
    }
    EXPECT_EQ(self, 1u);
    ChordSet chords = compute_chords(mesh);
    // One closed column round the ring, and two one-hex chords across the tube per hex.
    ASSERT_EQ(chords.chords.size(), 1u + 2u * 8u);
    std::size_t closed = 0;
    for (const Chord& c : chords.chords) {
        EXPECT_FALSE(c.self_intersecting);
        if (c.closed()) {
            ++closed;
            EXPECT_EQ(c.hexes.size(), 8u);
            EXPECT_EQ(c.faces.size(), 8u);
        } else {
            EXPECT_EQ(c.hexes.size(), 1u);
        }
    }
    EXPECT_EQ(closed, 1u);
}

TEST(Sheets, RejectsDeadHandles) {
    HexMesh mesh = make_grid(1, 1, 1);
    EXPECT_THROW(sheet_of_edge(mesh, Edge(99)), std::invalid_argument);
    EXPECT_THROW(chord_of_face(mesh, Face(-1)), std::invalid_argument);
}

}  // namespace
}  // namespace hexsheet
