cmake_minimum_required(VERSION 3.20)
project(hexsheet VERSION 0.1.0 DESCRIPTION "All-hexahedral meshes built around sheets" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(BUILD_SHARED_LIBS "Build shared libraries" ON)
option(HEXSHEET_BUILD_TESTS "Build the GoogleTest suite" ON)
option(HEXSHEET_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(HEXSHEET_BUILD_FUZZ "Build libFuzzer targets (needs clang)" OFF)
option(HEXSHEET_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

include(GNUInstallDirs)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
# Installed programs find the installed libraries.
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")

if(HEXSHEET_BUILD_FUZZ)
  # Coverage instrumentation and sanitizers everywhere; the fuzz targets add libFuzzer's main.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
  set(HEXSHEET_BUILD_TESTS OFF)
  set(HEXSHEET_BUILD_BENCH OFF)
endif()

if(HEXSHEET_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# Warnings for our own targets only.
add_library(hexsheet_warnings INTERFACE)
target_compile_options(hexsheet_warnings INTERFACE -Wall -Wextra -Wpedantic)

add_subdirectory(libhex)
# The fuzz build needs only libhex's readers.
if(NOT HEXSHEET_BUILD_FUZZ)
  add_subdirectory(libopt)
  add_subdirectory(libsheet)
  add_subdirectory(tools)
endif()

if(HEXSHEET_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(HEXSHEET_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(HEXSHEET_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()

# --- install: headers, libraries, the hexsheet command and a CMake package ---
include(CMakePackageConfigHelpers)
install(EXPORT hexsheetTargets NAMESPACE hexsheet:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hexsheet)
configure_package_config_file(cmake/hexsheetConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/hexsheetConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hexsheet)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/hexsheetConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/hexsheetConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/hexsheetConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hexsheet)
