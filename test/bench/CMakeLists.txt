# Each test/bench/bench_<name>.cpp is one Google Benchmark program `bench_<name>` (not run by ctest;
# results and commands are in docs/benchmarks.md). Data from ../shared is found via HE_SHARED_DATA_DIR.
file(GLOB HE_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(src ${HE_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE hilbert_explorer::hilbert_explorer benchmark::benchmark)
  target_include_directories(${name} SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
  target_link_libraries(${name} PRIVATE ${OCTOMAP_LIBRARIES})
  target_compile_definitions(${name} PRIVATE
    HE_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data" HE_PROJECT_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
  he_set_warnings(${name})
endforeach()
