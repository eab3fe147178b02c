find_package(GTest REQUIRED)
include(GoogleTest)
# One test program per library; the test tree mirrors the source tree.
file(GLOB HEXSHEET_HEX_TESTS CONFIGURE_DEPENDS hex/*_test.cpp hex/io/*_test.cpp hex/regression_*.cpp)
add_executable(hex_tests ${HEXSHEET_HEX_TESTS})
find_package(ZLIB REQUIRED)
target_link_libraries(hex_tests PRIVATE hexsheet::hex GTest::gtest_main ZLIB::ZLIB hexsheet_warnings)
target_include_directories(hex_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/libhex/src)
target_compile_definitions(hex_tests PRIVATE
  HEXSHEET_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  HEXSHEET_BINARY_DIR="${PROJECT_BINARY_DIR}"
  HEXSHEET_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(hex_tests DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "HEXSHEET_CLI=$<TARGET_FILE:hexsheet>")

# End-to-end tests of the hexsheet command, run through popen: they judge the command from outside,
# so tools_tests links none of the hexsheet libraries (shared helpers: tools/cli_test_support.h).
find_package(nlohmann_json 3 REQUIRED)
file(GLOB HEXSHEET_TOOLS_TESTS CONFIGURE_DEPENDS tools/*_test.cpp)
add_executable(tools_tests ${HEXSHEET_TOOLS_TESTS})
target_link_libraries(tools_tests PRIVATE GTest::gtest_main nlohmann_json::nlohmann_json hexsheet_warnings)
target_compile_definitions(tools_tests PRIVATE
  HEXSHEET_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data" HEXSHEET_BINARY_DIR="${PROJECT_BINARY_DIR}")
add_dependencies(tools_tests hexsheet)
target_sources(tools_tests PRIVATE ${PROJECT_SOURCE_DIR}/tools/svg_histogram.cpp)
target_include_directories(tools_tests PRIVATE ${PROJECT_SOURCE_DIR}/tools)
gtest_discover_tests(tools_tests DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "HEXSHEET_CLI=$<TARGET_FILE:hexsheet>")

# The installed package works with find_package(hexsheet) from a separate project.
# (Not in the sanitizer build: the example is built without sanitizers.)
if(NOT HEXSHEET_SANITIZE)
  add_test(NAME install_and_find_package COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/install_and_use.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
  set_tests_properties(install_and_find_package PROPERTIES TIMEOUT 600)
endif()

# libsheet: the topology operations.
file(GLOB HEXSHEET_SHEET_TESTS CONFIGURE_DEPENDS sheet/*_test.cpp sheet/regression_*.cpp)
add_executable(sheet_tests ${HEXSHEET_SHEET_TESTS})
target_link_libraries(sheet_tests PRIVATE hexsheet::sheet GTest::gtest_main hexsheet_warnings)
target_include_directories(sheet_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
gtest_discover_tests(sheet_tests DISCOVERY_TIMEOUT 60)

# libopt: constraints, surfaces, smoothers, the optimiser (cases built by tests/opt/opt_cases.h,
# which uses libsheet's pillow for the pillowed balls).
file(GLOB HEXSHEET_OPT_TESTS CONFIGURE_DEPENDS opt/*_test.cpp opt/regression_*.cpp)
add_executable(opt_tests ${HEXSHEET_OPT_TESTS})
target_link_libraries(opt_tests PRIVATE hexsheet::opt hexsheet::sheet GTest::gtest_main hexsheet_warnings)
# hex_terms_test.cpp checks the private per-term gradients (libopt/src/hex_terms.h) against
# Ceres' AutoDiff (ceres::Jet).
find_package(Ceres 2.1 REQUIRED)
target_link_libraries(opt_tests PRIVATE Ceres::ceres)
target_include_directories(opt_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/libopt/src)
target_compile_definitions(opt_tests PRIVATE HEXSHEET_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  HEXSHEET_BINARY_DIR="${PROJECT_BINARY_DIR}")
gtest_discover_tests(opt_tests DISCOVERY_TIMEOUT 60)
