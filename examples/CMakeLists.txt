# Programs that use an installed hexsheet the way research code would:
#   cmake -S examples -B build-examples -DCMAKE_PREFIX_PATH=/path/to/prefix
cmake_minimum_required(VERSION 3.20)
project(hexsheet_examples LANGUAGES CXX)
find_package(hexsheet 0.1 REQUIRED)
add_executable(grid_quality grid_quality.cpp)
target_link_libraries(grid_quality PRIVATE hexsheet::hex)
add_executable(untangle_grid untangle_grid.cpp)
target_link_libraries(untangle_grid PRIVATE hexsheet::opt)
add_executable(mesh_surface mesh_surface.cpp)
target_link_libraries(mesh_surface PRIVATE hexsheet::sheet)
