// Shared by the libsheet tests.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <string>
#include <vector>

#include "hexsheet/hex/check.h"
#include "hexsheet/hex/mesh.h"

namespace hexsheet::test {

inline void expect_valid(const HexMesh& mesh, const std::string& where = "") {
    CheckReport report = check(mesh);
    std::string all;
    for (const auto& issue : report.issues) all += std::string(to_string(issue.kind)) + ": " + issue.message + "\n";
    EXPECT_TRUE(report.ok()) << where << ": " << report.issue_count << " issues:\n" << all;
}

/// The cells as sets of vertex positions (order-free), for comparing meshes up to renumbering.
inline std::multiset<std::vector<double>> cell_shapes(const HexMesh& mesh) {
    std::multiset<std::vector<double>> out;
    for (Cell c : mesh.cells()) {
        std::vector<std::array<double, 3>> pts;
        for (const Vec3& p : mesh.cell_points(c)) pts.push_back({p.x, p.y, p.z});
        std::sort(pts.begin(), pts.end());
        std::vector<double> flat;
        for (const auto& p : pts) flat.insert(flat.end(), p.begin(), p.end());
        out.insert(flat);
    }
    return out;
}

}  // namespace hexsheet::test
