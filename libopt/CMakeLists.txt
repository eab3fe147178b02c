# libopt: node placement for hex meshes: untangling, condition-number and mean-ratio optimisation
# (Ceres), Laplacian / smart Laplacian / centroidal-area smoothing, surface and curve constraints.
# Target hexsheet::opt. Ceres, OpenMesh and TBB are private: they never appear in the
# public headers, so a user links hexsheet::opt and needs none of their headers.
file(GLOB HEXSHEET_OPT_SOURCES CONFIGURE_DEPENDS src/*.cpp)
add_library(hexsheet_opt ${HEXSHEET_OPT_SOURCES})
add_library(hexsheet::opt ALIAS hexsheet_opt)
set_target_properties(hexsheet_opt PROPERTIES EXPORT_NAME opt OUTPUT_NAME hexsheet_opt
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
target_include_directories(hexsheet_opt
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)

find_package(Ceres 2.1 REQUIRED)
find_package(OpenMesh REQUIRED)
find_package(TBB REQUIRED)
target_link_libraries(hexsheet_opt PUBLIC hexsheet::hex
  PRIVATE $<BUILD_INTERFACE:hexsheet_warnings> $<BUILD_INTERFACE:Ceres::ceres> $<BUILD_INTERFACE:OpenMeshCore>
  $<BUILD_INTERFACE:TBB::tbb>)
target_compile_definitions(hexsheet_opt PRIVATE _USE_MATH_DEFINES)

install(TARGETS hexsheet_opt EXPORT hexsheetTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/hexsheet DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
