// hexsheet: the command-line front end of the hexsheet libraries.
#include <glog/logging.h>

#include <exception>
#include <iostream>

#include "cli_common.h"

int main(int argc, char** argv) {
    using namespace hexsheet::cli;
    // Ceres reports recoverable events (a failed line search, a trial step that inverts a hex) as
    // glog warnings; the optimiser handles them, so the command shows only errors.
    FLAGS_minloglevel = google::GLOG_ERROR;
    FLAGS_logtostderr = true;
    google::InitGoogleLogging(argv[0]);
    CLI::App app{"hexsheet: all-hexahedral meshes built around sheets.\n"
                 "Exit status: 0 success, 1 the operation failed, 2 bad usage or unreadable input."};
    app.set_version_flag("--version", "hexsheet 0.1.0");
    app.add_flag("-q,--quiet", global_options().quiet, "No progress messages on stderr");
    app.require_subcommand(1);
    app.fallthrough();
    register_mesh(app);
    register_info(app);
    register_check(app);
    register_quality(app);
    register_convert(app);
    register_grid(app);
    register_sheets(app);
    register_chords(app);
    register_pillow(app);
    register_extract_sheet(app);
    register_collapse_chord(app);
    register_doublets(app);
    register_untangle(app);
    register_optimize(app);
    register_smooth(app);
    CLI::App* help = app.add_subcommand("help", "Show this help");
    help->callback([&app]() { std::cout << app.help(); });
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        int code = app.exit(e);
        return code == 0 ? exit_ok : exit_bad_input;
    } catch (const Failure& f) {
        std::cerr << "hexsheet: error: " << f.message << std::endl;
        return f.exit_code;
    } catch (const std::exception& e) {
        std::cerr << "hexsheet: error: " << e.what() << std::endl;
        return exit_failed;
    }
    return exit_ok;
}
