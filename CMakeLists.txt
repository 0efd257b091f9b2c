# detfrac — top-level build. C++20, warnings clean, Debian-packaged dependencies only.
cmake_minimum_required(VERSION 3.25)
project(detfrac VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(DETFRAC_NATIVE "Build for this machine's CPU (-march=native); the default build runs on any x86-64" OFF)
option(DETFRAC_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(DETFRAC_WERROR "Treat warnings as errors" OFF)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nanoflann REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(spdlog REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(OpenMP REQUIRED)
# Checkpoint files (io/checkpoint.*): the serial HDF5 C library, through its pkg-config file (FindHDF5 needs
# the C language enabled).
find_package(PkgConfig REQUIRED)
pkg_check_modules(HDF5 REQUIRED IMPORTED_TARGET hdf5)

add_library(detfrac_warnings INTERFACE)
target_compile_options(detfrac_warnings INTERFACE -Wall -Wextra -Wpedantic $<$<BOOL:${DETFRAC_WERROR}>:-Werror>)
if(DETFRAC_NATIVE)
  target_compile_options(detfrac_warnings INTERFACE -march=native)
endif()
if(DETFRAC_SANITIZE)
  target_compile_options(detfrac_warnings INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer)
  target_link_options(detfrac_warnings INTERFACE -fsanitize=address,undefined)
endif()

# Version and git hash, regenerated at every build but rewritten only when they change.
set(DETFRAC_VERSION_CPP "${CMAKE_BINARY_DIR}/generated/version.cpp")
add_custom_target(detfrac_version
  COMMAND ${CMAKE_COMMAND} -DOUT=${DETFRAC_VERSION_CPP} -DVERSION=${PROJECT_VERSION}
          -DSRC=${CMAKE_SOURCE_DIR} -P ${CMAKE_SOURCE_DIR}/cmake/version.cmake
  BYPRODUCTS ${DETFRAC_VERSION_CPP}
  COMMENT "detfrac version stamp")

add_subdirectory(src/detfrac)
add_subdirectory(apps)

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
