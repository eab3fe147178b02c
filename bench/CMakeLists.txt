# Benchmarks (Google Benchmark) — see docs/benchmarks.md for the figures and how to reproduce them.
#   kernel_bench    build, adjacency passes and memory per hex of the hex kernel
#   sheet_bench     all sheets / chords, one sheet from one edge, extract sheet, pillow
#   quality_bench   hex_metrics / hex_scaled_jacobian / summarize_quality over a perturbed grid
#   opt_bench       untangle / optimise / smooth on the optimiser cases (a table for docs/benchmarks.md)
#   closest_point_bench  closest-point queries of TriangleSurface against CGAL's AABB tree
#   vtk_peer_bench  the same work in VTK 9 plus both programs above, so one run times both sides;
#                   built only when VTK 9 is installed (scripts/install-bench-deps.sh), so the
#                   normal CI build does not need it.
find_package(benchmark REQUIRED)

add_executable(kernel_bench kernel_bench.cpp)
target_link_libraries(kernel_bench PRIVATE hexsheet::hex benchmark::benchmark_main hexsheet_warnings)

add_executable(quality_bench quality_bench.cpp)
target_link_libraries(quality_bench PRIVATE hexsheet::hex benchmark::benchmark_main hexsheet_warnings)

add_executable(sheet_bench sheet_bench.cpp)
target_link_libraries(sheet_bench PRIVATE hexsheet::sheet benchmark::benchmark_main hexsheet_warnings)

find_package(VTK 9 COMPONENTS CommonCore CommonDataModel FiltersVerdict QUIET)
if(VTK_FOUND)
  message(STATUS "hexsheet bench: VTK ${VTK_VERSION} found, building vtk_peer_bench")
  add_executable(vtk_peer_bench vtk_peer_bench.cpp kernel_bench.cpp quality_bench.cpp)
  target_link_libraries(vtk_peer_bench PRIVATE hexsheet::hex benchmark::benchmark_main hexsheet_warnings
    VTK::CommonCore VTK::CommonDataModel VTK::FiltersVerdict)
  vtk_module_autoinit(TARGETS vtk_peer_bench MODULES VTK::CommonCore VTK::CommonDataModel VTK::FiltersVerdict)
else()
  message(STATUS "hexsheet bench: VTK 9 not found, vtk_peer_bench skipped (scripts/install-bench-deps.sh installs it)")
endif()

# The optimiser table of docs/benchmarks.md (plain program: each run takes seconds).
add_executable(opt_bench opt_bench.cpp)
target_include_directories(opt_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(opt_bench PRIVATE hexsheet::opt hexsheet::sheet hexsheet_warnings)

# Fast winding number on an 80k-triangle sphere: build, queries per second at accuracy 1-3, exact().
add_executable(winding_number_bench winding_number_bench.cpp)
target_include_directories(winding_number_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests)  # tests/surface_cases.h
target_link_libraries(winding_number_bench PRIVATE hexsheet::sheet benchmark::benchmark_main hexsheet_warnings)

# Closest-point queries: TriangleSurface's own tree against CGAL's AABB tree in the same run.
find_package(CGAL REQUIRED)
add_executable(closest_point_bench closest_point_bench.cpp)
target_include_directories(closest_point_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests)  # tests/surface_cases.h
target_link_libraries(closest_point_bench PRIVATE hexsheet::opt CGAL::CGAL benchmark::benchmark_main hexsheet_warnings)
