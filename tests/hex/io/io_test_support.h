// Shared by the file-format tests: a small mesh with cell and point data, comparisons, temporary
// paths, and the real-client checks (meshio, gmsh) that run Debian's programs on our files.
#pragma once

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

#include "hexsheet/hex/io/volume_data.h"

namespace hexsheet::test {

/// An nx*ny*nz grid of hexes in VTK order, slightly perturbed (so coordinates are not all
/// integers), with cell data "material" (integer) and "quality" (real) and point data "fixed".
inline VolumeData make_test_volume(int nx = 2, int ny = 3, int nz = 2, unsigned seed = 7) {
    VolumeData d;
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> jitter(-0.1, 0.1);
    auto vid = [&](int i, int j, int k) { return static_cast<std::int32_t>(i + (nx + 1) * (j + (ny + 1) * k)); };
    for (int k = 0; k <= nz; ++k)
        for (int j = 0; j <= ny; ++j)
            for (int i = 0; i <= nx; ++i) d.points.push_back({i + jitter(rng), j * 1.5 + jitter(rng), k * 0.7 + jitter(rng)});
    DataArray material{"material", 1, true, {}};
    DataArray quality{"quality", 1, false, {}};
    for (int k = 0; k < nz; ++k)
        for (int j = 0; j < ny; ++j)
            for (int i = 0; i < nx; ++i) {
                d.hexes.push_back({vid(i, j, k), vid(i + 1, j, k), vid(i + 1, j + 1, k), vid(i, j + 1, k),
                                   vid(i, j, k + 1), vid(i + 1, j, k + 1), vid(i + 1, j + 1, k + 1), vid(i, j + 1, k + 1)});
                material.values.push_back(static_cast<double>((i + j + k) % 3 + 1));
                quality.values.push_back(0.25 + 0.01 * static_cast<double>(d.hexes.size()));
            }
    d.cell_data.push_back(material);
    d.cell_data.push_back(quality);
    DataArray fixed{"fixed", 1, true, {}};
    for (std::size_t v = 0; v < d.points.size(); ++v) fixed.values.push_back(v % 4 == 0 ? 1.0 : 0.0);
    d.point_data.push_back(fixed);
    return d;
}

/// Same points (to `tolerance`, relative to the coordinate magnitude) and the same hexes.
inline void expect_same_geometry(const VolumeData& a, const VolumeData& b, double tolerance = 0.0) {
    ASSERT_EQ(a.points.size(), b.points.size());
    ASSERT_EQ(a.hexes.size(), b.hexes.size());
    for (std::size_t i = 0; i < a.points.size(); ++i)
        for (int c = 0; c < 3; ++c) {
            double scale = std::max(1.0, std::abs(a.points[i][c]));
            ASSERT_NEAR(a.points[i][c], b.points[i][c], tolerance * scale) << "point " << i << " component " << c;
        }
    for (std::size_t i = 0; i < a.hexes.size(); ++i) ASSERT_EQ(a.hexes[i], b.hexes[i]) << "hex " << i;
}

/// The named cell array of `b` equals that of `a`.
inline void expect_same_cell_data(const VolumeData& a, const VolumeData& b, const std::string& name, double tolerance = 0.0) {
    const DataArray* x = a.find_cell_data(name);
    const DataArray* y = b.find_cell_data(name);
    ASSERT_NE(x, nullptr) << name;
    ASSERT_NE(y, nullptr) << "cell data '" << name << "' was lost";
    ASSERT_EQ(x->values.size(), y->values.size()) << name;
    for (std::size_t i = 0; i < x->values.size(); ++i) ASSERT_NEAR(x->values[i], y->values[i], tolerance) << name << "[" << i << "]";
}

/// A fresh path in a per-test temporary folder.
inline std::filesystem::path temp_path(const std::string& file_name) {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::filesystem::path dir = std::filesystem::temp_directory_path() / "hexsheet_tests" /
                                (std::string(info->test_suite_name()) + "." + info->name());
    std::filesystem::create_directories(dir);
    return dir / file_name;
}

inline bool meshio_available() {
    return std::system("/usr/bin/python3 -c 'import meshio' >/dev/null 2>&1") == 0;
}

/// Runs Debian's meshio on `mesh_path` and checks that it reads the same points and hexahedra as
/// `expected` (the script tests/hex/io/meshio_check.py does the comparison; see there).
/// Cell data names listed in `cell_arrays` must be present too.
inline void expect_meshio_reads(const std::filesystem::path& mesh_path, const VolumeData& expected,
                                const std::string& cell_arrays = "") {
    if (!meshio_available()) GTEST_SKIP() << "python3-meshio is not installed (scripts/install-deps.sh installs it)";
    std::filesystem::path reference = mesh_path;
    reference += ".reference.txt";
    {
        std::ofstream out(reference);
        out.precision(17);
        out << expected.points.size() << " " << expected.hexes.size() << "\n";
        for (const auto& p : expected.points) out << p.x << " " << p.y << " " << p.z << "\n";
        for (const auto& h : expected.hexes) {
            for (int i = 0; i < 8; ++i) out << h[i] << (i == 7 ? "\n" : " ");
        }
    }
    std::string command = "/usr/bin/python3 " HEXSHEET_SOURCE_DIR "/tests/hex/io/meshio_check.py '" + mesh_path.string() +
                          "' '" + reference.string() + "' '" + cell_arrays + "' 2>&1";
    std::string output;
    FILE* pipe = popen(command.c_str(), "r");
    ASSERT_NE(pipe, nullptr);
    char buffer[512];
    while (std::fgets(buffer, sizeof buffer, pipe)) output += buffer;
    int status = pclose(pipe);
    EXPECT_EQ(status, 0) << "meshio disagrees with our file " << mesh_path << ":\n" << output;
}

}  // namespace hexsheet::test
