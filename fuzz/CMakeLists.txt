# libFuzzer targets, one per reader. Configure with clang:
#   cmake -S . -B build-fuzz -G Ninja -DCMAKE_CXX_COMPILER=clang++-14 -DHEXSHEET_BUILD_FUZZ=ON
# and run, e.g.: build-fuzz/fuzz/vtu_fuzz -max_total_time=180 corpus/   (scripts/fuzz.sh does all)
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "HEXSHEET_BUILD_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++-14")
endif()
foreach(reader vtk_legacy vtu gmsh medit ovm)
  add_executable(${reader}_fuzz ${reader}_fuzz.cpp)
  target_link_libraries(${reader}_fuzz PRIVATE hexsheet::hex)
  target_include_directories(${reader}_fuzz PRIVATE ${PROJECT_SOURCE_DIR}/libhex/src)
  target_link_options(${reader}_fuzz PRIVATE -fsanitize=fuzzer)
endforeach()

# The triangle-surface readers live in libopt, whose optimiser the fuzz build leaves out: the
# target compiles the reading sources itself.
find_package(OpenMesh REQUIRED)
add_executable(surface_fuzz surface_fuzz.cpp ${PROJECT_SOURCE_DIR}/libopt/src/triangle_surface.cpp
  ${PROJECT_SOURCE_DIR}/libopt/src/closest_point_tree.cpp
  ${PROJECT_SOURCE_DIR}/libopt/src/surface_file_checks.cpp ${PROJECT_SOURCE_DIR}/libopt/src/off_file.cpp
  ${PROJECT_SOURCE_DIR}/libopt/src/ply_file.cpp)
target_link_libraries(surface_fuzz PRIVATE hexsheet::hex OpenMeshCore)
target_include_directories(surface_fuzz PRIVATE ${PROJECT_SOURCE_DIR}/libopt/include ${PROJECT_SOURCE_DIR}/libopt/src)
target_link_options(surface_fuzz PRIVATE -fsanitize=fuzzer)
