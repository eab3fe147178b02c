// Tests for the Exodus II writer (libhex/src/io/exodus.cpp).
#include "hexsheet/hex/io/exodus.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <numeric>
#include <string>

#include "hex/io/io_test_support.h"

namespace hexsheet {
namespace {

/// `data` with its hexes (and cell data) in the order Exodus stores them: grouped by material,
/// increasing, stable within a material.
VolumeData grouped_by_material(const VolumeData& data) {
    const DataArray* m = data.find_cell_data("material");
    std::vector<std::size_t> order(data.hexes.size());
    std::iota(order.begin(), order.end(), 0);
    if (m) std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return m->values[a] < m->values[b]; });
    VolumeData g = data;
    for (std::size_t i = 0; i < order.size(); ++i) g.hexes[i] = data.hexes[order[i]];
    for (std::size_t k = 0; k < data.cell_data.size(); ++k)
        for (std::size_t i = 0; i < order.size(); ++i) g.cell_data[k].values[i] = data.cell_data[k].values[order[i]];
    return g;
}

/// Runs a Python snippet (netCDF4) on `path` and returns its output, or "" if netCDF4 is missing.
std::string netcdf_query(const std::filesystem::path& path, const std::string& script) {
    std::string command = "/usr/bin/python3 -c 'import sys, netCDF4, numpy as np\nnc = netCDF4.Dataset(sys.argv[1])\n" + script +
                          "' '" + path.string() + "' 2>&1";
    std::string output;
    FILE* pipe = popen(command.c_str(), "r");
    if (!pipe) return output;
    char buffer[512];
    while (std::fgets(buffer, sizeof buffer, pipe)) output += buffer;
    pclose(pipe);
    return output;
}

bool have_exodus() {
    VolumeData d;
    auto r = write_exodus_file(test::temp_path("probe.exo"), d);
    return r.ok() || r.error().code != ErrorCode::unsupported;
}

TEST(ExodusWrite, MeshioReadsCellsGroupedByMaterial) {
    if (!have_exodus()) GTEST_SKIP() << "built without Exodus II support";
    VolumeData d = test::make_test_volume(3, 2, 2);
    auto path = test::temp_path("grid.exo");
    auto r = write_exodus_file(path, d);
    ASSERT_TRUE(r.ok()) << r.error().message;
    test::expect_meshio_reads(path, grouped_by_material(d), "quality");
}

TEST(ExodusWrite, SingleMaterialKeepsOrder) {
    if (!have_exodus()) GTEST_SKIP() << "built without Exodus II support";
    VolumeData d = test::make_test_volume(2, 2, 2);
    d.cell_data.erase(d.cell_data.begin());  // no material: one block, original order
    auto path = test::temp_path("one_block.exo");
    auto r = write_exodus_file(path, d);
    ASSERT_TRUE(r.ok()) << r.error().message;
    test::expect_meshio_reads(path, d, "quality");
}

TEST(ExodusWrite, BlocksVariablesAndValues) {
    if (!have_exodus()) GTEST_SKIP() << "built without Exodus II support";
    VolumeData d = test::make_test_volume(3, 2, 2);
    DataArray direction{"dir", 3, false, {}};
    for (std::size_t h = 0; h < d.hexes.size(); ++h)
        for (int c = 0; c < 3; ++c) direction.values.push_back(static_cast<double>(10 * h + c));
    d.cell_data.push_back(direction);
    auto path = test::temp_path("vars.exo");
    auto r = write_exodus_file(path, d);
    ASSERT_TRUE(r.ok()) << r.error().message;
    std::string out = netcdf_query(path,
                                   "print(list(nc.variables[\"eb_prop1\"][:]))\n"
                                   "print([bytes(n.compressed()).decode() for n in nc.variables[\"name_elem_var\"][:]])\n"
                                   "print([bytes(n.compressed()).decode() for n in nc.variables[\"name_nod_var\"][:]])\n"
                                   "print([bytes(n.compressed()).decode() for n in nc.variables[\"eb_names\"][:]])\n"
                                   "print(\"%.6f\" % float(np.sum(nc.variables[\"vals_elem_var1eb2\"][0])))\n"
                                   "print(int(np.sum(nc.variables[\"vals_nod_var1\"][0])))\n");
    if (out.find("No module named") != std::string::npos) GTEST_SKIP() << out;
    EXPECT_NE(out.find("[1, 2, 3]"), std::string::npos) << out;
    EXPECT_NE(out.find("['quality', 'dir_X', 'dir_Y', 'dir_Z']"), std::string::npos) << out;
    EXPECT_NE(out.find("['fixed']"), std::string::npos) << out;
    EXPECT_NE(out.find("['material_1', 'material_2', 'material_3']"), std::string::npos) << out;
    double quality_of_material_2 = 0;
    for (std::size_t h = 0; h < d.hexes.size(); ++h)
        if (d.cell_data[0].values[h] == 2) quality_of_material_2 += d.cell_data[1].values[h];
    char expected[64];
    std::snprintf(expected, sizeof expected, "%.6f", quality_of_material_2);
    EXPECT_NE(out.find(expected), std::string::npos) << out << " expected " << expected;
    int fixed = 0;
    for (double v : d.point_data[0].values) fixed += static_cast<int>(v);
    EXPECT_NE(out.find("\n" + std::to_string(fixed) + "\n"), std::string::npos) << out;
}

TEST(ExodusWrite, NonPositiveMaterialsGetSequentialIds) {
    if (!have_exodus()) GTEST_SKIP() << "built without Exodus II support";
    VolumeData d = test::make_test_volume(2, 1, 1);
    d.cell_data[0].values = {0, -4};
    auto path = test::temp_path("ids.exo");
    auto r = write_exodus_file(path, d);
    ASSERT_TRUE(r.ok()) << r.error().message;
    test::expect_meshio_reads(path, grouped_by_material(d));
    std::string out = netcdf_query(path,
                                   "print(list(nc.variables[\"eb_prop1\"][:]))\n"
                                   "print([bytes(n.compressed()).decode() for n in nc.variables[\"eb_names\"][:]])\n");
    if (out.find("No module named") != std::string::npos) GTEST_SKIP() << out;
    EXPECT_NE(out.find("[1, 2]"), std::string::npos) << out;
    EXPECT_NE(out.find("['material_-4', 'material_0']"), std::string::npos) << out;
}

TEST(ExodusWrite, PointsOnly) {
    if (!have_exodus()) GTEST_SKIP() << "built without Exodus II support";
    VolumeData d;
    d.points = {{0, 0, 0}, {1, 2, 3}, {4, 5, 6}};
    auto path = test::temp_path("points.exo");
    auto r = write_exodus_file(path, d);
    ASSERT_TRUE(r.ok()) << r.error().message;
    test::expect_meshio_reads(path, d);
}

TEST(ExodusWrite, Errors) {
    if (!have_exodus()) GTEST_SKIP() << "built without Exodus II support";
    VolumeData d = test::make_test_volume(1, 1, 1);
    auto missing_dir = test::temp_path("no_such_dir") / "x.exo";
    auto r = write_exodus_file(missing_dir, d);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().code, ErrorCode::io);
    EXPECT_NE(r.error().message.find("x.exo: ex_create failed"), std::string::npos) << r.error().message;
    d.hexes[0][2] = 100;
    r = write_exodus_file(test::temp_path("bad.exo"), d);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().code, ErrorCode::invalid);
    EXPECT_NE(r.error().message.find("hex 0 has vertex index 100 out of range"), std::string::npos) << r.error().message;
    d = test::make_test_volume(1, 1, 1);
    d.cell_data[1].values.push_back(1.0);
    r = write_exodus_file(test::temp_path("bad2.exo"), d);
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.error().message.find("data array 'quality' has 2 values for 1 entities"), std::string::npos) << r.error().message;
}

}  // namespace
}  // namespace hexsheet
