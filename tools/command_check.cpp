// hexsheet check MESH: exits 0 exactly when check() finds nothing, listing what it finds.
#include <iostream>

#include "cli_common.h"
#include "hexsheet/hex/check.h"

namespace hexsheet::cli {

void register_check(CLI::App& app) {
    struct Options { std::string input; bool json = false; bool no_geometry = false; std::size_t max = 100; };
    auto options = std::make_shared<Options>();
    CLI::App* command = app.add_subcommand("check", "Validate a mesh: adjacency, orientation, dangling entities, manifold boundary, inverted cells.\n"
                                                    "Exit 0 when nothing is found, 1 otherwise.");
    command->add_option("mesh", options->input, "Input mesh")->required();
    command->add_flag("--json", options->json, "Print a JSON report");
    command->add_flag("--no-geometry", options->no_geometry, "Check topology only (not inverted or degenerate cells)");
    command->add_option("--max-messages", options->max, "List at most this many issues")->capture_default_str();
    command->callback([options]() {
        VolumeData data = load_volume(options->input);
        auto imported = to_mesh(data);
        CheckReport report;
        std::string construction_error;
        if (!imported) {
            // Not even a conformal mesh: that is the finding.
            construction_error = imported.error().message;
        } else {
            CheckOptions check_options;
            check_options.geometry = !options->no_geometry;
            check_options.max_messages = options->max;
            report = check(imported.value().mesh, check_options);
        }
        const std::size_t issues = construction_error.empty() ? report.issue_count : 1;
        if (options->json) {
            nlohmann::json j;
            j["file"] = options->input;
            j["ok"] = issues == 0;
            j["issue_count"] = issues;
            nlohmann::json list = nlohmann::json::array();
            if (!construction_error.empty()) list.push_back({{"kind", "non-conformal"}, {"message", construction_error}});
            for (const auto& issue : report.issues) list.push_back({{"kind", std::string(to_string(issue.kind))}, {"message", issue.message}});
            j["issues"] = list;
            nlohmann::json counts = nlohmann::json::object();
            for (std::size_t k = 0; k < report.count_by_kind.size(); ++k)
                if (report.count_by_kind[k]) counts[std::string(to_string(static_cast<CheckIssueKind>(k)))] = report.count_by_kind[k];
            j["counts"] = counts;
            print_json(j);
        } else {
            if (!construction_error.empty()) std::cout << "non-conformal: " << construction_error << "\n";
            for (const auto& issue : report.issues) std::cout << to_string(issue.kind) << ": " << issue.message << "\n";
            if (report.issue_count > report.issues.size())
                std::cout << "... and " << report.issue_count - report.issues.size() << " more\n";
            std::cout << options->input << ": " << (issues == 0 ? "ok" : std::to_string(issues) + " issue(s)") << "\n";
        }
        if (issues != 0) throw Failure{exit_failed, options->input + ": check found " + std::to_string(issues) + " issue(s)"};
    });
}

}  // namespace hexsheet::cli
