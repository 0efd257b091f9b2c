# libdetfrac: every module of DESIGN.md in one static library; the apps and tests link it.
add_library(detfrac_lib STATIC
  core/units.cpp core/deck.cpp core/log.cpp core/progress.cpp
  geometry/tube.cpp
  meshfree/neighbours.cpp meshfree/mls.cpp
  load/wall_pressure.cpp
  material/viscoplastic.cpp
  solid/solid.cpp solid/probes.cpp
  io/atomic_file.cpp io/vtu.cpp io/csv.cpp
  run/pipeline.cpp run/report.cpp run/material_driver.cpp
  ${DETFRAC_VERSION_CPP})
add_dependencies(detfrac_lib detfrac_version)
set_source_files_properties(${DETFRAC_VERSION_CPP} PROPERTIES GENERATED TRUE)
target_include_directories(detfrac_lib PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_compile_definitions(detfrac_lib PRIVATE DETFRAC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(detfrac_lib
  PUBLIC Eigen3::Eigen fmt::fmt spdlog::spdlog OpenMP::OpenMP_CXX
  PRIVATE tomlplusplus::tomlplusplus nanoflann::nanoflann nlohmann_json::nlohmann_json detfrac_warnings)
