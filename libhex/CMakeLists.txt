# libhex: the hex topology kernel, quality metrics and file I/O. Target hexsheet::hex.
file(GLOB HEXSHEET_HEX_SOURCES CONFIGURE_DEPENDS src/*.cpp src/io/*.cpp)
add_library(hexsheet_hex ${HEXSHEET_HEX_SOURCES})
add_library(hexsheet::hex ALIAS hexsheet_hex)
set_target_properties(hexsheet_hex PROPERTIES EXPORT_NAME hex OUTPUT_NAME hexsheet_hex
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
target_compile_features(hexsheet_hex PUBLIC cxx_std_20)
target_include_directories(hexsheet_hex
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(hexsheet_hex PRIVATE $<BUILD_INTERFACE:hexsheet_warnings>)
# The Verdict-exact metrics depend on the order of floating-point operations: no fused multiply-add.
target_compile_options(hexsheet_hex PRIVATE -ffp-contract=off)

# zlib: compressed VTU payloads (vtkZLibDataCompressor), as meshio and ParaView write by default.
find_package(ZLIB REQUIRED)
target_link_libraries(hexsheet_hex PRIVATE ZLIB::ZLIB)

# Exodus II writer: Debian's libexodusii-dev (SEACAS exodus, on netCDF).
find_path(EXODUS_INCLUDE_DIR exodusII.h PATH_SUFFIXES exodusii)
find_library(EXODUS_LIBRARY NAMES exodus exoIIv2c)
find_library(NETCDF_LIBRARY NAMES netcdf)
if(EXODUS_INCLUDE_DIR AND EXODUS_LIBRARY AND NETCDF_LIBRARY)
  target_include_directories(hexsheet_hex PRIVATE ${EXODUS_INCLUDE_DIR})
  target_link_libraries(hexsheet_hex PRIVATE ${EXODUS_LIBRARY} ${NETCDF_LIBRARY})
  target_compile_definitions(hexsheet_hex PRIVATE HEXSHEET_HAVE_EXODUS=1)
else()
  message(WARNING "Exodus II library not found: .exo output disabled (install libexodusii-dev)")
endif()

install(TARGETS hexsheet_hex EXPORT hexsheetTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/hexsheet DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
