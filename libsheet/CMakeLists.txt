# libsheet: topology edits that keep a conformal all-hex mesh (pillow, extract sheet, cut, ...)
# and the surface -> hex pipeline built on them (winding-number classification, surface diagnosis,
# fidelity measures; node placement through libopt). Target hexsheet::sheet. CGAL and TBB are
# private, as in libopt.
file(GLOB HEXSHEET_SHEET_SOURCES CONFIGURE_DEPENDS src/*.cpp)
add_library(hexsheet_sheet ${HEXSHEET_SHEET_SOURCES})
add_library(hexsheet::sheet ALIAS hexsheet_sheet)
set_target_properties(hexsheet_sheet PROPERTIES EXPORT_NAME sheet OUTPUT_NAME hexsheet_sheet
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
target_include_directories(hexsheet_sheet PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
find_package(CGAL REQUIRED)
find_package(TBB REQUIRED)
target_link_libraries(hexsheet_sheet PUBLIC hexsheet::hex hexsheet::opt
  PRIVATE $<BUILD_INTERFACE:hexsheet_warnings> $<BUILD_INTERFACE:CGAL::CGAL> $<BUILD_INTERFACE:TBB::tbb>)
install(TARGETS hexsheet_sheet EXPORT hexsheetTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/hexsheet DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
