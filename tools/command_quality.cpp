// hexsheet quality MESH [--cells-csv OUT.csv] [--json]: Verdict-exact hex metrics per cell and
// their summary (min / max / mean, histogram, share in Verdict's acceptable range, inverted hexes).
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>

#include "cli_common.h"
#include "hexsheet/hex/quality_summary.h"

namespace hexsheet::cli {

namespace {

std::string format_value(double v) {
    if (std::isnan(v)) return "nan";
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.17g", v);
    return buffer;
}

void write_cells_csv(const std::string& path, const std::vector<HexMetrics>& metrics) {
    std::filesystem::path target(path);
    std::filesystem::path temporary = target.parent_path() / ("." + target.filename().string() + ".tmp" + std::to_string(std::random_device{}()));
    {
        std::ofstream out(temporary);
        if (!out) throw Failure{exit_failed, path + ": cannot write"};
        out << "cell";
        for (auto name : hex_metric_names) out << "," << name;
        out << "\n";
        for (std::size_t c = 0; c < metrics.size(); ++c) {
            out << c;
            for (std::size_t k = 0; k < hex_metric_names.size(); ++k) out << "," << format_value(hex_metric_value(metrics[c], k));
            out << "\n";
        }
        if (!out.flush()) {
            std::filesystem::remove(temporary);
            throw Failure{exit_failed, path + ": write failed"};
        }
    }
    std::error_code ec;
    std::filesystem::rename(temporary, target, ec);
    if (ec) throw Failure{exit_failed, path + ": cannot replace: " + ec.message()};
}

std::string range_text(const std::optional<AcceptableRange>& r) {
    if (!r) return "-";
    char buffer[64];
    if (std::isinf(r->high)) std::snprintf(buffer, sizeof buffer, "[%g, inf)", r->low);
    else std::snprintf(buffer, sizeof buffer, "[%g, %g]", r->low, r->high);
    return buffer;
}

}  // namespace

void register_quality(CLI::App& app) {
    struct Options { std::string input, cells_csv; bool json = false; std::size_t bins = 10; };
    auto options = std::make_shared<Options>();
    CLI::App* command = app.add_subcommand("quality", "Verdict-exact hex quality metrics: a summary, and optionally one CSV row per cell.\n"
                                                      "Size metrics compare against the mean cell volume of the mesh.");
    command->add_option("mesh", options->input, "Input mesh")->required();
    command->add_option("--cells-csv", options->cells_csv, "Write one row per cell: cell, then every metric under Verdict's name");
    command->add_flag("--json", options->json, "Print a JSON summary");
    command->add_option("--bins", options->bins, "Histogram bins")->capture_default_str()->check(CLI::Range(1, 1000));
    command->callback([options]() {
        // Quality is computed on the raw cells, so collapsed or non-conformal hexes are evaluated too.
        VolumeData data = load_volume(options->input);
        Stopwatch clock;
        double mean_volume = 0;
        std::vector<HexMetrics> metrics = cell_metrics(data.points, data.hexes, &mean_volume);
        QualitySummary summary = summarize_quality(metrics, mean_volume, options->bins);
        progress("evaluated " + std::to_string(metrics.size()) + " hexes in " + std::to_string(clock.seconds()) + " s");
        if (!options->cells_csv.empty()) {
            write_cells_csv(options->cells_csv, metrics);
            progress("wrote " + options->cells_csv);
        }
        if (options->json) {
            nlohmann::json j;
            j["file"] = options->input;
            j["cells"] = summary.cells;
            j["inverted"] = summary.inverted;
            j["mean_volume"] = json_number(summary.mean_volume);
            nlohmann::json ms = nlohmann::json::object();
            for (const auto& m : summary.metrics) {
                nlohmann::json x;
                x["min"] = json_number(m.min);
                x["max"] = json_number(m.max);
                x["mean"] = json_number(m.mean);
                x["finite"] = m.finite;
                x["sentinels"] = m.sentinels;
                x["nan"] = m.nans;
                x["histogram"] = m.histogram;
                if (m.acceptable) {
                    x["acceptable_range"] = {json_number(m.acceptable->low), json_number(m.acceptable->high)};
                    x["acceptable_share"] = summary.cells ? json_number(static_cast<double>(m.in_acceptable) / static_cast<double>(summary.cells)) : nullptr;
                }
                ms[std::string(m.name)] = x;
            }
            j["metrics"] = ms;
            print_json(j);
            return;
        }
        std::printf("%s: %zu hexes, %zu inverted, mean volume %.6g\n", options->input.c_str(), summary.cells, summary.inverted, summary.mean_volume);
        std::printf("%-22s %13s %13s %13s  %-14s %s\n", "metric", "min", "max", "mean", "acceptable", "in range");
        for (const auto& m : summary.metrics) {
            std::string share = "-";
            if (m.acceptable && summary.cells) {
                char b[32];
                std::snprintf(b, sizeof b, "%.1f %%", 100.0 * static_cast<double>(m.in_acceptable) / static_cast<double>(summary.cells));
                share = b;
            }
            std::printf("%-22s %13.6g %13.6g %13.6g  %-14s %s%s\n", std::string(m.name).c_str(), m.min, m.max, m.mean, range_text(m.acceptable).c_str(),
                        share.c_str(), m.sentinels ? ("  (" + std::to_string(m.sentinels) + " at Verdict's 1e30 sentinel)").c_str() : "");
        }
        if (const MetricSummary* sj = summary.find("scaled_jacobian"); sj && !sj->histogram.empty()) {
            std::printf("\nscaled Jacobian histogram (%zu bins over [%.4g, %.4g]):\n", sj->histogram.size(), sj->min, sj->max);
            std::size_t peak = *std::max_element(sj->histogram.begin(), sj->histogram.end());
            double width = (sj->max - sj->min) / static_cast<double>(sj->histogram.size());
            for (std::size_t b = 0; b < sj->histogram.size(); ++b) {
                int bar = peak ? static_cast<int>(50.0 * static_cast<double>(sj->histogram[b]) / static_cast<double>(peak) + 0.5) : 0;
                std::printf("  %8.4f .. %8.4f %9zu %s\n", sj->min + width * static_cast<double>(b), sj->min + width * static_cast<double>(b + 1),
                            sj->histogram[b], std::string(static_cast<std::size_t>(bar), '#').c_str());
            }
        }
    });
}

}  // namespace hexsheet::cli
