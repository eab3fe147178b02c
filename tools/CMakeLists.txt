# The hexsheet command: thin subcommands over the libraries.
find_package(CLI11 CONFIG QUIET)
find_path(CLI11_INCLUDE_DIR CLI/CLI.hpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
# glog: Ceres (inside libopt) logs through it; the command keeps it to errors (see main.cpp).
find_package(glog REQUIRED)
add_executable(hexsheet main.cpp cli_common.cpp command_info.cpp command_check.cpp command_quality.cpp
  command_convert.cpp command_grid.cpp command_dual.cpp command_edit.cpp command_opt.cpp command_mesh.cpp svg_histogram.cpp)
target_include_directories(hexsheet PRIVATE ${CLI11_INCLUDE_DIR})
target_link_libraries(hexsheet PRIVATE hexsheet::sheet hexsheet::opt hexsheet::hex nlohmann_json::nlohmann_json glog::glog hexsheet_warnings)
install(TARGETS hexsheet RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
