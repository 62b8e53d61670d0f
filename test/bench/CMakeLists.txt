# he_add_benchmark(NAME src...): a Google Benchmark program (not run by ctest; see docs/benchmarks.md).
function(he_add_benchmark name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE hilbert_explorer::hilbert_explorer benchmark::benchmark)
  target_compile_definitions(${name} PRIVATE
    HE_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data" HE_PROJECT_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
  he_set_warnings(${name})
endfunction()
file(GLOB HE_BENCH_LISTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cmake)
foreach(f ${HE_BENCH_LISTS})
  include(${f})
endforeach()
