#include "hexsheet/sheet/staircase_smoothing.h"

#include <array>
#include <stdexcept>

namespace hexsheet {

StaircaseSmoothingReport smooth_staircase(const HexMesh& mesh, std::vector<std::uint8_t>& in_set,
                                          const std::function<bool(Cell)>& may_move) {
    if (in_set.size() != mesh.cell_slots()) throw std::invalid_argument("smooth_staircase: the set has one flag per cell slot");
    auto member = [&](Cell c) { return c.is_valid() && in_set[static_cast<std::size_t>(c.idx())] != 0; };
    std::vector<Cell> flip;
    for (Cell c : mesh.cells()) {
        const bool in = member(c);
        const std::array<Cell, 6> neighbours = mesh.cell_neighbors(c);
        int same = 0;
        Cell support;
        bool on_boundary = false;
        for (Cell n : neighbours) {
            if (member(n) == in) {
                ++same;
                support = n;
            }
            on_boundary = on_boundary || !n.is_valid();
        }
        if (same != 1) continue;
        if (!in && on_boundary) continue;  // the set would reach the mesh's boundary
        if (in) {
            // The support's four neighbours across the bump's axis (faces 2k and 2k+1 of a hex
            // are opposite) must all be in the set.
            const std::array<Cell, 6> around = mesh.cell_neighbors(support);
            int towards = -1;
            for (int g = 0; g < 6; ++g)
                if (around[static_cast<std::size_t>(g)] == c) towards = g;
            bool flat = towards >= 0;
            for (int g = 0; g < 6 && flat; ++g)
                if (g != towards && g != (towards ^ 1)) flat = member(around[static_cast<std::size_t>(g)]);
            if (!flat) continue;
        }
        if (may_move(c)) flip.push_back(c);
    }
    StaircaseSmoothingReport report;
    for (Cell c : flip) {
        std::uint8_t& flag = in_set[static_cast<std::size_t>(c.idx())];
        (flag ? report.removed : report.added) += 1;
        flag = flag ? 0 : 1;
    }
    return report;
}

}  // namespace hexsheet
