cmake_minimum_required(VERSION 3.16)
project(hilbert_explorer VERSION 0.1.0 DESCRIPTION "Real-time multi-objective exploration on Bayesian Hilbert Maps" LANGUAGES CXX)

option(HE_BUILD_TESTS "Build the unit tests" ON)
option(HE_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(HE_BUILD_APPS "Build the command-line programs" ON)
option(HE_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(HE_BUILD_FUZZERS "Build the libFuzzer targets in test/fuzz (clang only; instruments everything)" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()
list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(Warnings)
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

if(HE_SANITIZE)
  # Applied to everything this project builds (library, tests, apps) but not exported.
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()
if(HE_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "HE_BUILD_FUZZERS needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++-14")
  endif()
  if(HE_SANITIZE)
    message(FATAL_ERROR "HE_BUILD_FUZZERS already builds with ASan + UBSan: leave HE_SANITIZE off")
  endif()
  # Everything this project builds gets coverage instrumentation and the sanitizers; only the
  # fuzz targets link libFuzzer's main (test/fuzz/CMakeLists.txt adds -fsanitize=fuzzer there).
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(octomap REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(fcl REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
include(HilbertExplorerOpenCV)

# ---- the library: one static library per floor, the umbrella over them --------------------------
# Floors, lowest first (docs/contributing.md): base (the top-level headers, geometry/, io/,
# control/), planning/ (header-only), mapping/, sim/, explore/, mission/, viz/. Each links only the
# floors below it; src/CMakeLists.txt builds a link check per floor, so an include that runs back
# up a floor fails the build. hilbert_explorer::hilbert_explorer is the umbrella users link.
function(he_floor_library name)
  add_library(hilbert_explorer_${name} ${ARGN})
  add_library(hilbert_explorer::${name} ALIAS hilbert_explorer_${name})
  target_compile_features(hilbert_explorer_${name} PUBLIC cxx_std_17)
  set_target_properties(hilbert_explorer_${name} PROPERTIES CXX_EXTENSIONS OFF POSITION_INDEPENDENT_CODE ON
                                                             EXPORT_NAME ${name})
  target_include_directories(hilbert_explorer_${name} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  he_set_warnings(hilbert_explorer_${name})
endfunction()
add_subdirectory(src)
add_library(hilbert_explorer INTERFACE)
add_library(hilbert_explorer::hilbert_explorer ALIAS hilbert_explorer)
target_link_libraries(hilbert_explorer INTERFACE hilbert_explorer_mission hilbert_explorer_viz)

# ---- apps, tests, benchmarks -----------------------------------------------------------------------
if(HE_BUILD_APPS)
  find_package(CLI11 REQUIRED)
  add_subdirectory(apps)
endif()
if(HE_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(test)
endif()
if(HE_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(test/bench)
endif()
if(HE_BUILD_FUZZERS)
  enable_testing()
  add_subdirectory(test/fuzz)
endif()

# ---- install + package config ---------------------------------------------------------------------
install(TARGETS hilbert_explorer hilbert_explorer_base hilbert_explorer_planning hilbert_explorer_mapping
                hilbert_explorer_sim hilbert_explorer_explore hilbert_explorer_mission hilbert_explorer_viz
  EXPORT hilbert_explorerTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
set(HE_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/hilbert_explorer)
install(EXPORT hilbert_explorerTargets NAMESPACE hilbert_explorer:: DESTINATION ${HE_CMAKE_DIR})
configure_package_config_file(cmake/hilbert_explorerConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/hilbert_explorerConfig.cmake INSTALL_DESTINATION ${HE_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/hilbert_explorerConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/hilbert_explorerConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/hilbert_explorerConfigVersion.cmake
              cmake/HilbertExplorerOpenCV.cmake
        DESTINATION ${HE_CMAKE_DIR})
