// Tests of collapse_chord (libsheet/src/collapse_chord.cpp) and doublets (doublets.cpp).
#include <gtest/gtest.h>

#include <cmath>

#include "hexsheet/hex/chords.h"
#include "hexsheet/hex/grid.h"
#include "hexsheet/hex/sheets.h"
#include "hexsheet/sheet/collapse_chord.h"
#include "hexsheet/sheet/doublets.h"
#include "hexsheet/sheet/extract_sheet.h"
#include "sheet/sheet_test_support.h"
#include "twisted_ring.h"

namespace hexsheet {
namespace {

/// The bottom face of cell c.
Face bottom(const HexMesh& mesh, Cell c) { return face_of(mesh.cell_halffaces(c)[0]); }

TEST(CollapseChord, CentreColumnOfAThinGridReconnectsTwoSheets) {
    for (int diagonal : {-1, 0, 1}) {
        HexMesh mesh = make_grid(3, 3, 1);
        auto material = mesh.add_property<Cell, int>("material", 0);
        for (Cell c : mesh.cells()) material[c] = c.idx();
        CollapseOptions options;
        options.diagonal = diagonal;
        auto r = collapse_chord(mesh, bottom(mesh, Cell(4)), options);
        ASSERT_TRUE(r.ok()) << r.error().message;
        EXPECT_EQ(r.value().removed_hexes, 1u);
        EXPECT_EQ(r.value().merged_vertices, 2u);  // one per quad of the column (bottom and top)
        EXPECT_GT(r.value().min_scaled_jacobian, 0.0);
        mesh.collect_garbage();
        EXPECT_EQ(mesh.cell_count(), 8u);
        EXPECT_EQ(mesh.vertex_count(), 30u);
        test::expect_valid(mesh, "diagonal " + std::to_string(diagonal));
        // The x- and y-sheets that crossed in the column are reconnected into two L-shaped
        // sheets of two hexes each; the other five sheets are untouched.
        SheetSet sheets = compute_sheets(mesh);
        EXPECT_EQ(sheets.sheets.size(), 7u);
        std::size_t two = 0;
        for (const Sheet& s : sheets.sheets) two += s.hexes.size() == 2 ? 1 : 0;
        EXPECT_EQ(two, 2u);
        // Every survivor keeps its material (no cell got 4, the collapsed one).
        std::set<int> left;
        for (Cell c : mesh.cells()) left.insert(material[c]);
        EXPECT_EQ(left, (std::set<int>{0, 1, 2, 3, 5, 6, 7, 8}));
    }
}

TEST(CollapseChord, LongColumnAndRefusals) {
    HexMesh mesh = make_grid(3, 3, 4);
    ChordSet chords = compute_chords(mesh);
    auto r = collapse_chord(mesh, bottom(mesh, Cell(4)));
    ASSERT_TRUE(r.ok()) << r.error().message;
    EXPECT_EQ(r.value().removed_hexes, 4u);
    test::expect_valid(mesh);
    // A column on the edge of a 1-thick grid: its boundary corner merges with an inner one,
    // which is fine; a column in a 1x1x1 grid leaves nothing valid around it but is allowed.
    HexMesh single = make_grid(1, 1, 1);
    auto s = collapse_chord(single, bottom(single, Cell(0)));
    ASSERT_TRUE(s.ok()) << s.error().message;
    EXPECT_EQ(single.cell_count(), 0u);
    HexMesh fixed_mesh = make_grid(3, 3, 1);
    auto fixed = fixed_mesh.add_property<Vertex, std::uint8_t>("fixed", 1);
    (void)fixed;
    auto refused = collapse_chord(fixed_mesh, bottom(fixed_mesh, Cell(4)));
    ASSERT_FALSE(refused.ok());
    EXPECT_NE(refused.error().message.find("fixed"), std::string::npos) << refused.error().message;
    EXPECT_EQ(fixed_mesh.cell_count(), 9u);
    CollapseOptions bad;
    bad.diagonal = 2;
    EXPECT_THROW(collapse_chord(fixed_mesh, bottom(fixed_mesh, Cell(4)), bad), std::invalid_argument);
}

TEST(CollapseChord, RefusesTheTwistedRing) {
    HexMesh mesh = test::make_twisted_ring(8);
    ChordSet chords = compute_chords(mesh);
    Face start;
    for (const Chord& c : chords.chords) if (c.closed()) start = c.faces.front();
    ASSERT_TRUE(start.is_valid());
    auto r = collapse_chord(mesh, start);
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.error().message.find("twist"), std::string::npos) << r.error().message;
    // Its self-intersecting sheet cannot be extracted either.
    SheetSet sheets = compute_sheets(mesh);
    std::size_t refused = 0;
    for (const Sheet& s : sheets.sheets) {
        if (!s.self_intersecting) continue;
        auto x = extract_sheet(mesh, s.edges.front());
        ASSERT_FALSE(x.ok());
        EXPECT_NE(x.error().message.find("intersects itself"), std::string::npos);
        ++refused;
    }
    EXPECT_EQ(refused, 1u);
    EXPECT_EQ(mesh.cell_count(), 8u);
}

/// A 2x1x1 grid whose first hex has its front-left vertical edge pushed in, so that its left
/// and front faces are nearly coplanar: a boundary doublet at that edge.
HexMesh flat_corner_mesh(double inset) {
    HexMesh mesh = make_grid(2, 1, 1, {0, 0, 0}, {2, 1, 1});  // two unit cubes
    for (Vertex v : {Vertex(0), Vertex(6)}) {
        Vec3 p = mesh.position(v);
        mesh.set_position(v, {inset, inset, p.z});
    }
    return mesh;
}

TEST(Doublets, FindsBoundaryDoubletsByAngle) {
    HexMesh mesh = flat_corner_mesh(0.45);
    auto found = find_doublets(mesh);
    ASSERT_EQ(found.size(), 1u);
    EXPECT_FALSE(found[0].interior);
    EXPECT_EQ(found[0].hexes[0], Cell(0));
    // The hex's angle at the pushed corner, from the two edge vectors (0.55, -0.45) and (-0.45, 0.55).
    const double expected = std::acos(-2 * 0.55 * 0.45 / (0.55 * 0.55 + 0.45 * 0.45)) * 180.0 / M_PI;
    EXPECT_NEAR(found[0].dihedral_degrees, expected, 1e-9);
    EXPECT_TRUE(find_doublets(make_grid(3, 3, 3)).empty());
    DoubletOptions strict;
    strict.min_dihedral_degrees = 179.9;
    EXPECT_TRUE(find_doublets(mesh, strict).empty());
}

TEST(Doublets, BoundaryDoubletRemovedByCollapseAndByPillow) {
    {
        HexMesh mesh = flat_corner_mesh(0.45);
        auto report = fix_doublets(mesh, DoubletFix::collapse);
        EXPECT_EQ(report.found, 1u);
        EXPECT_EQ(report.remaining, 0u);
        EXPECT_EQ(report.operations, 1u);
        test::expect_valid(mesh, "collapse");
    }
    {
        HexMesh mesh = flat_corner_mesh(0.45);
        auto report = fix_doublets(mesh, DoubletFix::pillow);
        EXPECT_EQ(report.remaining, 0u);
        EXPECT_EQ(mesh.cell_count(), 2u + 10u);
        test::expect_valid(mesh, "pillow");
    }
}

TEST(Doublets, InteriorDoubletFoundAndPillowed) {
    // Hex A is the unit cube; hex B wraps around A's vertical edge at (1, 1) and shares A's
    // right and back faces: their common edge has only two hexes.
    HexMesh mesh;
    auto v = [&](double x, double y, double z) { return mesh.add_vertex({x, y, z}); };
    std::array<Vertex, 8> a{v(0, 0, 0), v(1, 0, 0), v(1, 1, 0), v(0, 1, 0), v(0, 0, 1), v(1, 0, 1), v(1, 1, 1), v(0, 1, 1)};
    Vertex o0 = v(2, 2, 0), o1 = v(2, 2, 1);
    mesh.add_cell(a);
    mesh.add_cell({a[2], a[1], o0, a[3], a[6], a[5], o1, a[7]});
    auto found = find_doublets(mesh);
    ASSERT_EQ(found.size(), 1u);
    EXPECT_TRUE(found[0].interior);
    EXPECT_EQ(found[0].edge, mesh.find_edge(a[2], a[6]));
    auto report = fix_doublets(mesh, DoubletFix::pillow);
    EXPECT_EQ(report.remaining, 0u) << (report.refused.empty() ? "" : report.refused[0]);
    CheckReport after = check(mesh, CheckOptions{false, 10});
    EXPECT_TRUE(after.ok());
}

}  // namespace
}  // namespace hexsheet
