cmake_minimum_required(VERSION 3.25)
project(vfit VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)

option(VFIT_BUILD_TESTS "Build the GoogleTest suites" ON)
option(VFIT_BUILD_BENCH "Build the benchmark programs" ON)

# ---- Dependencies: Debian packages only, no downloads ---------------------------------------
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(CHOLMOD REQUIRED)            # cmake/FindCHOLMOD.cmake (Debian ships no config)
find_package(CGAL 5.5 REQUIRED)
find_package(assimp 5.2 REQUIRED)
find_package(tinyobjloader REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(TBB REQUIRED)
find_package(nanoflann REQUIRED)
find_package(xtensor REQUIRED)         # header-only; used for .npy I/O
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
find_path(STB_INCLUDE_DIR stb/stb_image_write.h REQUIRED)

include(VfitWarnings)

# Where the shipped data lives (body assets, fabric presets, patterns); overridable at run time
# with the VFIT_DATA_DIR environment variable.
set(VFIT_DATA_DIR "${CMAKE_CURRENT_SOURCE_DIR}/data" CACHE PATH "vfit shipped data folder")
set(VFIT_PATTERN_DIR "${CMAKE_CURRENT_SOURCE_DIR}/patterns" CACHE PATH "vfit pattern folder")

add_subdirectory(core)
add_subdirectory(render)
add_subdirectory(body)
add_subdirectory(patterns)
add_subdirectory(sim)
add_subdirectory(learn)
add_subdirectory(refine)
add_subdirectory(fit)
add_subdirectory(pipeline)
add_subdirectory(apps)
include(VfitInstall)

if(VFIT_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(VFIT_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
