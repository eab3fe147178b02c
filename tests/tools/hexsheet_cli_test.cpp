// End-to-end tests of the hexsheet command (tools/): the contracts of info, check, quality,
// convert and grid, run as a user would, on files the test writes.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "cli_test_support.h"

namespace {

using namespace hexsheet_cli_test;

TEST(HexsheetCli, HelpAndBadUsage) {
    EXPECT_EQ(run("--help").status, 0);
    for (const char* sub : {"info", "check", "quality", "convert", "grid", "sheets", "chords", "pillow", "extract-sheet",
                            "collapse-chord", "doublets", "untangle", "optimize", "smooth", "help"}) {
        CommandResult r = run(std::string(sub) + " --help");
        EXPECT_EQ(r.status, 0) << sub;
        EXPECT_NE(r.out.find("Usage"), std::string::npos) << sub;
    }
    EXPECT_EQ(run("").status, 2);
    EXPECT_EQ(run("no-such-command").status, 2);
    EXPECT_EQ(run("grid --dims 2 2").status, 2);
    EXPECT_EQ(run("info /nonexistent/file.vtk").status, 2);
    auto dir = temp_dir();
    std::ofstream(dir / "bad.vtk") << "# vtk DataFile Version 4.2\nbad\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS 3 double\n0 0 0\n";
    EXPECT_EQ(run("info " + (dir / "bad.vtk").string()).status, 2);
    EXPECT_EQ(run("convert " + (dir / "bad.vtk").string() + " -o " + (dir / "out.vtu").string()).status, 2);
    EXPECT_FALSE(std::filesystem::exists(dir / "out.vtu"));
}

TEST(HexsheetCli, GridInfoAndCheck) {
    auto dir = temp_dir();
    std::string grid = (dir / "g.vtu").string();
    ASSERT_EQ(run("grid --dims 3 4 5 --box 0 0 0 3 8 1 -o " + grid).status, 0);
    CommandResult info = run("info " + grid + " --json");
    ASSERT_EQ(info.status, 0);
    auto j = nlohmann::json::parse(info.out);
    EXPECT_EQ(j["vertices"], 4 * 5 * 6);
    EXPECT_EQ(j["cells"], 60);
    EXPECT_EQ(j["faces"], 4 * 4 * 5 + 3 * 5 * 5 + 3 * 4 * 6);
    EXPECT_EQ(j["edges"], 3 * 5 * 6 + 4 * 4 * 6 + 4 * 5 * 5);
    EXPECT_EQ(j["boundary_faces"], 2 * (12 + 20 + 15));
    EXPECT_DOUBLE_EQ(j["bounding_box"]["max"][1].get<double>(), 8.0);
    EXPECT_EQ(run("check " + grid).status, 0);
    CommandResult json = run("check " + grid + " --json");
    EXPECT_TRUE(nlohmann::json::parse(json.out)["ok"].get<bool>());
}

TEST(HexsheetCli, CheckReportsInvertedAndNonConformal) {
    auto dir = temp_dir();
    // Two hexes, the second mirrored (inverted) but sharing no face: conformal, one inverted cell.
    std::ofstream(dir / "inv.vtk") << "# vtk DataFile Version 4.2\nx\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS 8 double\n"
                                      "0 0 0 1 0 0 1 1 0 0 1 0 0 0 1 1 0 1 1 1 1 0 1 1\n"
                                      "CELLS 1 9\n8 0 3 2 1 4 7 6 5\nCELL_TYPES 1\n12\n";
    CommandResult r = run("check " + (dir / "inv.vtk").string() + " --json");
    EXPECT_EQ(r.status, 1);
    auto j = nlohmann::json::parse(r.out);
    EXPECT_FALSE(j["ok"].get<bool>());
    EXPECT_EQ(j["counts"]["inverted cell"], 1);
    // The same hex twice: a face shared by the cells with the same orientation.
    std::ofstream(dir / "dup.vtk") << "# vtk DataFile Version 4.2\nx\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS 8 double\n"
                                      "0 0 0 1 0 0 1 1 0 0 1 0 0 0 1 1 0 1 1 1 1 0 1 1\n"
                                      "CELLS 2 18\n8 0 1 2 3 4 5 6 7\n8 0 1 2 3 4 5 6 7\nCELL_TYPES 2\n12\n12\n";
    EXPECT_EQ(run("check " + (dir / "dup.vtk").string()).status, 1);
    EXPECT_EQ(run("info " + (dir / "dup.vtk").string()).status, 2);
}

/// Every hex of Verdict's own table, written as one mesh (8 points per hex): the cells CSV must
/// reproduce every metric column, including the size metrics, whose average is the mean volume
/// of the file — the same mean our command uses.
TEST(HexsheetCli, QualityCellsCsvMatchesVerdict) {
    auto dir = temp_dir();
    Table verdict = read_csv(HEXSHEET_TEST_DATA_DIR "/verdict/hex_public.csv");
    ASSERT_GT(verdict.rows.size(), 100u);
    int x0 = verdict.column("x0");
    ASSERT_GE(x0, 0);
    {
        std::ofstream vtk(dir / "verdict.vtk");
        vtk << "# vtk DataFile Version 4.2\nverdict hexes\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS " << verdict.rows.size() * 8 << " double\n";
        for (const auto& row : verdict.rows)
            for (int i = 0; i < 24; ++i) vtk << row[static_cast<std::size_t>(x0 + i)] << (i % 3 == 2 ? "\n" : " ");
        vtk << "CELLS " << verdict.rows.size() << " " << verdict.rows.size() * 9 << "\n";
        for (std::size_t c = 0; c < verdict.rows.size(); ++c) {
            vtk << 8;
            for (int i = 0; i < 8; ++i) vtk << " " << c * 8 + static_cast<std::size_t>(i);
            vtk << "\n";
        }
        vtk << "CELL_TYPES " << verdict.rows.size() << "\n";
        for (std::size_t c = 0; c < verdict.rows.size(); ++c) vtk << "12\n";
    }
    CommandResult r = run("quality " + (dir / "verdict.vtk").string() + " --cells-csv " + (dir / "cells.csv").string());
    ASSERT_EQ(r.status, 0) << r.out;
    Table ours = read_csv(dir / "cells.csv");
    ASSERT_EQ(ours.rows.size(), verdict.rows.size());
    ASSERT_FALSE(ours.header.empty());
    EXPECT_EQ(ours.header[0], "cell");
    // Every metric column of Verdict's table (not the *_ref1 repeats) is in ours, same name.
    int first_metric = verdict.column("volume");
    std::size_t compared = 0;
    for (std::size_t col = static_cast<std::size_t>(first_metric); col < verdict.header.size(); ++col) {
        const std::string& name = verdict.header[col];
        if (name.size() > 5 && name.substr(name.size() - 5) == "_ref1") continue;
        int mine = ours.column(name);
        ASSERT_GE(mine, 0) << "column " << name << " missing from the cells CSV";
        for (std::size_t row = 0; row < verdict.rows.size(); ++row) {
            double want = number(verdict.rows[row][col]);
            double got = number(ours.rows[row][static_cast<std::size_t>(mine)]);
            if (std::isnan(want)) {
                EXPECT_TRUE(std::isnan(got)) << name << " row " << row;
                continue;
            }
            double tolerance = std::max(1e-9 * std::abs(want), 1e-12);
            EXPECT_NEAR(got, want, tolerance) << name << " row " << row << " (" << verdict.rows[row][1] << ")";
            ++compared;
        }
    }
    EXPECT_GT(compared, 20u * verdict.rows.size());
    for (std::size_t row = 0; row < ours.rows.size(); ++row) EXPECT_EQ(ours.rows[row][0], std::to_string(row));
    // The summary counts inverted hexes.
    CommandResult json = run("quality " + (dir / "verdict.vtk").string() + " --json");
    ASSERT_EQ(json.status, 0);
    auto j = nlohmann::json::parse(json.out);
    EXPECT_EQ(j["cells"], verdict.rows.size());
    EXPECT_GT(j["inverted"].get<int>(), 0);
    EXPECT_TRUE(j["metrics"].contains("scaled_jacobian"));
}

TEST(HexsheetCli, SheetsAndChordsOfAGrid) {
    auto dir = temp_dir();
    std::string grid = (dir / "g.vtk").string();
    ASSERT_EQ(run("grid --dims 2 3 4 -o " + grid).status, 0);
    CommandResult sheets = run("sheets " + grid + " --json --write " + (dir / "sheets.vtu").string());
    ASSERT_EQ(sheets.status, 0);
    auto j = nlohmann::json::parse(sheets.out);
    ASSERT_EQ(j["sheets"].size(), 2u + 3u + 4u);
    int hexes = 0;
    for (const auto& s : j["sheets"]) {
        EXPECT_FALSE(s["closed"].get<bool>());
        EXPECT_TRUE(s["boundary"].get<bool>());
        EXPECT_FALSE(s["self_intersecting"].get<bool>());
        EXPECT_GT(s["edges"].get<int>(), 0);
        hexes += s["hexes"].get<int>();
    }
    EXPECT_EQ(hexes, 3 * 24);
    EXPECT_EQ(j["sheets"][0]["id"], 0);
    auto info = nlohmann::json::parse(run("info " + (dir / "sheets.vtu").string() + " --json").out);
    EXPECT_NE(std::find(info["cell_data"].begin(), info["cell_data"].end(), "sheet_2"), info["cell_data"].end());
    CommandResult chords = run("chords " + grid + " --json");
    ASSERT_EQ(chords.status, 0);
    auto c = nlohmann::json::parse(chords.out);
    ASSERT_EQ(c["chords"].size(), 2u * 3u + 3u * 4u + 2u * 4u);
    for (const auto& x : c["chords"]) EXPECT_EQ(x["faces"].get<int>(), x["hexes"].get<int>() + 1);
}

TEST(HexsheetCli, PillowThenExtractTheNewSheet) {
    auto dir = temp_dir();
    std::string grid = (dir / "g.vtu").string();
    ASSERT_EQ(run("grid --dims 2 2 2 -o " + grid).status, 0);
    {
        std::ofstream cells(dir / "cells.txt");
        cells << "# every cell\n";
        for (int c = 0; c < 8; ++c) cells << c << "\n";
    }
    std::string pillowed = (dir / "p.vtu").string();
    CommandResult p = run("pillow " + grid + " --cells " + (dir / "cells.txt").string() + " -o " + pillowed + " --json");
    ASSERT_EQ(p.status, 0) << p.out;
    EXPECT_EQ(nlohmann::json::parse(p.out)["new_hexes"], 24);
    EXPECT_EQ(nlohmann::json::parse(run("info " + pillowed + " --json").out)["cells"], 32);
    EXPECT_EQ(run("check " + pillowed).status, 0);
    auto sheets = nlohmann::json::parse(run("sheets " + pillowed + " --json").out)["sheets"];
    ASSERT_EQ(sheets.size(), 7u);
    int closed = -1;
    for (const auto& s : sheets) if (s["closed"].get<bool>()) closed = s["id"].get<int>();
    ASSERT_GE(closed, 0);
    std::string back = (dir / "back.vtu").string();
    CommandResult e = run("extract-sheet " + pillowed + " --sheet " + std::to_string(closed) + " -o " + back + " --json");
    ASSERT_EQ(e.status, 0) << e.out;
    EXPECT_EQ(nlohmann::json::parse(e.out)["removed_hexes"], 24);
    auto info = nlohmann::json::parse(run("info " + back + " --json").out);
    EXPECT_EQ(info["cells"], 8);
    EXPECT_EQ(info["vertices"], 27);
    // Bad input: a cell file with junk, a material that is not there.
    std::ofstream(dir / "junk.txt") << "3\nfour\n";
    EXPECT_EQ(run("pillow " + grid + " --cells " + (dir / "junk.txt").string() + " -o " + (dir / "x.vtu").string()).status, 2);
    EXPECT_EQ(run("pillow " + grid + " --material 1 -o " + (dir / "x.vtu").string()).status, 2);
    EXPECT_EQ(run("extract-sheet " + grid + " --sheet 99 -o " + (dir / "x.vtu").string()).status, 2);
    EXPECT_FALSE(std::filesystem::exists(dir / "x.vtu"));
}

TEST(HexsheetCli, CollapseChordAndDoublets) {
    auto dir = temp_dir();
    std::string grid = (dir / "g.vtk").string();
    ASSERT_EQ(run("grid --dims 3 3 2 -o " + grid).status, 0);
    auto chords = nlohmann::json::parse(run("chords " + grid + " --json").out)["chords"];
    ASSERT_EQ(chords.size(), 9u + 6u + 6u);
    std::string out = (dir / "c.vtk").string();
    CommandResult c = run("collapse-chord " + grid + " --chord 0 -o " + out + " --json");
    ASSERT_EQ(c.status, 0) << c.out;
    auto j = nlohmann::json::parse(c.out);
    EXPECT_EQ(j["removed_hexes"].get<int>(), chords[0]["hexes"].get<int>());
    EXPECT_EQ(nlohmann::json::parse(run("info " + out + " --json").out)["cells"].get<int>(), 18 - chords[0]["hexes"].get<int>());
    EXPECT_EQ(run("check " + out + " --no-geometry").status, 0);
    auto d = nlohmann::json::parse(run("doublets " + grid + " --json").out);
    EXPECT_EQ(d["count"], 0);
    EXPECT_EQ(run("doublets " + grid + " --fix pillow").status, 2);  // --fix needs -o
    EXPECT_EQ(run("collapse-chord " + grid + " --chord 0 --diagonal 3 -o " + out).status, 2);
}

TEST(HexsheetCli, ConvertBetweenEveryFormatPair) {
    auto dir = temp_dir();
    std::string source = (dir / "g.vtk").string();
    ASSERT_EQ(run("grid --dims 2 3 2 --box -1 -1 -1 1 2 0.5 -o " + source).status, 0);
    const std::vector<std::string> readable{"vtk", "vtu", "msh", "mesh", "ovm"};
    for (const auto& from : readable) {
        std::string a = (dir / ("a." + from)).string();
        ASSERT_EQ(run("convert " + source + " -o " + a).status, 0) << from;
        for (const auto& to : {"vtk", "vtu", "msh", "mesh", "ovm", "inp", "exo"}) {
            std::string b = (dir / ("b_" + from + "." + to)).string();
            ASSERT_EQ(run("convert " + a + " -o " + b + " --binary").status, 0) << from << " -> " << to;
            if (std::string(to) == "inp" || std::string(to) == "exo") continue;
            CommandResult info = run("info " + b + " --json");
            ASSERT_EQ(info.status, 0) << b;
            auto j = nlohmann::json::parse(info.out);
            EXPECT_EQ(j["cells"], 12) << b;
            EXPECT_EQ(j["vertices"], 3 * 4 * 3) << b;
        }
    }
    EXPECT_EQ(run("convert " + source + " -o " + (dir / "x.unknown").string()).status, 2);
    EXPECT_EQ(run("convert " + (dir / "b_vtk.inp").string() + " -o " + (dir / "y.vtk").string()).status, 2);
}

}  // namespace
