find_package(GTest REQUIRED)
include(GoogleTest)
# One test program per library; the test tree mirrors the source tree.
file(GLOB HEXSHEET_HEX_TESTS CONFIGURE_DEPENDS hex/*_test.cpp hex/io/*_test.cpp hex/regression_*.cpp)
add_executable(hex_tests ${HEXSHEET_HEX_TESTS})
target_link_libraries(hex_tests PRIVATE hexsheet::hex GTest::gtest_main hexsheet_warnings)
target_include_directories(hex_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/libhex/src)
target_compile_definitions(hex_tests PRIVATE
  HEXSHEET_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  HEXSHEET_BINARY_DIR="${PROJECT_BINARY_DIR}"
  HEXSHEET_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(hex_tests DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "HEXSHEET_CLI=$<TARGET_FILE:hexsheet>")
