# libdetfrac: every module of DESIGN.md in one static library; the apps and tests link it.
# Every module's sources by glob (CONFIGURE_DEPENDS re-globs at build time), so adding a file to a
# module never needs an edit here.
file(GLOB DETFRAC_LIB_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/*.cpp)
add_library(detfrac_lib STATIC
  ${DETFRAC_LIB_SOURCES}
  ${DETFRAC_VERSION_CPP})
add_dependencies(detfrac_lib detfrac_version)
set_source_files_properties(${DETFRAC_VERSION_CPP} PROPERTIES GENERATED TRUE)
target_include_directories(detfrac_lib PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_compile_definitions(detfrac_lib PRIVATE DETFRAC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(detfrac_lib
  PUBLIC Eigen3::Eigen fmt::fmt spdlog::spdlog OpenMP::OpenMP_CXX
  PRIVATE tomlplusplus::tomlplusplus nanoflann::nanoflann nlohmann_json::nlohmann_json PkgConfig::HDF5
          detfrac_warnings)
