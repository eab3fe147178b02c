// The edits on perturbed grids: topology must not depend on geometry, and nothing may invert
// where the geometry leaves room.
#include <gtest/gtest.h>

#include <random>

#include "hexsheet/hex/chords.h"
#include "hexsheet/hex/grid.h"
#include "hexsheet/hex/sheets.h"
#include "hexsheet/sheet/collapse_chord.h"
#include "hexsheet/sheet/extract_sheet.h"
#include "hexsheet/sheet/pillow.h"
#include "sheet/sheet_test_support.h"

namespace hexsheet {
namespace {

HexMesh perturbed_grid(int n, double amplitude, unsigned seed) {
    HexMesh mesh = make_grid(n, n, n, {0, 0, 0}, {1.0 * n, 1.0 * n, 1.0 * n});
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-amplitude, amplitude);
    for (Vertex v : mesh.vertices()) {
        if (mesh.is_boundary(v)) continue;
        Vec3 p = mesh.position(v);
        mesh.set_position(v, {p.x + u(rng), p.y + u(rng), p.z + u(rng)});
    }
    return mesh;
}

TEST(PerturbedGrid, PillowExtractAndCollapseStayValid) {
    for (unsigned seed = 1; seed <= 3; ++seed) {
        HexMesh mesh = perturbed_grid(5, 0.2, seed);
        test::expect_valid(mesh, "perturbed");
        const std::size_t cells = mesh.cell_count();
        // Pillow the inner 3^3 block: 54 new hexes, one more sheet, still valid.
        std::vector<Cell> inner;
        for (int k = 1; k < 4; ++k)
            for (int j = 1; j < 4; ++j)
                for (int i = 1; i < 4; ++i) inner.push_back(Cell(i + 5 * (j + 5 * k)));
        auto p = pillow(mesh, inner);
        ASSERT_TRUE(p.ok()) << p.error().message;
        EXPECT_EQ(p.value().new_hexes.size(), 54u);
        EXPECT_EQ(compute_sheets(mesh).sheets.size(), 16u);
        test::expect_valid(mesh, "pillowed");
        // Extracting the new sheet gives the perturbed grid back, topologically.
        auto x = extract_sheet(mesh, p.value().sheet_edge);
        ASSERT_TRUE(x.ok()) << x.error().message;
        mesh.collect_garbage();
        EXPECT_EQ(mesh.cell_count(), cells);
        EXPECT_EQ(compute_sheets(mesh).sheets.size(), 15u);
        EXPECT_EQ(compute_chords(mesh).chords.size(), 75u);
        // Interior vertices moved to the midpoints of their merged pairs: nothing may be inverted.
        test::expect_valid(mesh, "extracted");
        // And a chord collapse through the middle.
        ChordSet chords = compute_chords(mesh);
        auto c = collapse_chord(mesh, chords.chords[static_cast<std::size_t>(chords.face_chord[face_of(mesh.cell_halffaces(Cell(62))[0])])].faces.front());
        ASSERT_TRUE(c.ok()) << c.error().message;
        EXPECT_EQ(c.value().removed_hexes, 5u);
        CheckReport after = check(mesh, CheckOptions{false, 5});
        EXPECT_TRUE(after.ok());
    }
}

}  // namespace
}  // namespace hexsheet
