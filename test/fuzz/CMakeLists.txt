# libFuzzer targets (HE_BUILD_FUZZERS=ON, clang). Each test/fuzz/fuzz_<name>.cpp is one fuzz target
# `fuzz_<name>` (globbed: adding a target is one file plus its seed folder corpus/<name>/, and an
# optional dictionary <name>.dict). Each target is registered with CTest twice:
#   fuzz_<name>.corpus   runs every seed once (-runs=0): the regression test of past findings;
#   fuzz_<name>.bounded  fuzzes for HE_FUZZ_BOUNDED_SECONDS, new inputs going to a scratch folder in
#                        the build tree (work/<name>/corpus), crashes to work/<name>/crashes/.
# The bounded runs are RUN_SERIAL: one fuzzer process at a time whatever `ctest -j` says.
set(HE_FUZZ_BOUNDED_SECONDS 10 CACHE STRING "Seconds of fuzzing per target in the fuzz_<name>.bounded tests")
set(HE_FUZZ_SEED 1 CACHE STRING "libFuzzer -seed of the fuzz_<name>.bounded tests (a fixed seed: the same mutations on every run)")
# Generous per-input limits: a slower input is a hang, a larger allocation a finding.
set(HE_FUZZ_FLAGS -timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=1024 -print_final_stats=1)

file(GLOB HE_FUZZ_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_*.cpp)
foreach(src ${HE_FUZZ_SOURCES})
  get_filename_component(target ${src} NAME_WE)
  string(REGEX REPLACE "^fuzz_" "" name ${target})
  set(corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  if(NOT IS_DIRECTORY ${corpus})
    message(FATAL_ERROR "fuzz target ${target} has no seed corpus: add ${corpus}/ with a few small real inputs")
  endif()
  add_executable(${target} ${src})
  target_link_libraries(${target} PRIVATE hilbert_explorer::hilbert_explorer)
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  he_set_warnings(${target})

  set(dict_flag "")
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${name}.dict)
    set(dict_flag -dict=${CMAKE_CURRENT_SOURCE_DIR}/${name}.dict)
  endif()
  set(work ${CMAKE_CURRENT_BINARY_DIR}/work/${name})
  add_test(NAME ${target}.dirs COMMAND ${CMAKE_COMMAND} -E make_directory ${work}/corpus ${work}/crashes)
  set_tests_properties(${target}.dirs PROPERTIES FIXTURES_SETUP ${target}.dirs)
  add_test(NAME ${target}.corpus
           COMMAND ${target} -runs=0 ${HE_FUZZ_FLAGS} -artifact_prefix=${work}/crashes/ ${corpus})
  add_test(NAME ${target}.bounded
           COMMAND ${target} -max_total_time=${HE_FUZZ_BOUNDED_SECONDS} -seed=${HE_FUZZ_SEED} ${HE_FUZZ_FLAGS} ${dict_flag}
                   -artifact_prefix=${work}/crashes/ ${work}/corpus ${corpus})
  set_tests_properties(${target}.corpus PROPERTIES FIXTURES_REQUIRED ${target}.dirs LABELS fuzz-corpus TIMEOUT 300)
  set_tests_properties(${target}.bounded PROPERTIES FIXTURES_REQUIRED ${target}.dirs LABELS fuzz-bounded
                       RUN_SERIAL TRUE DEPENDS ${target}.corpus TIMEOUT 600)
endforeach()

# Writes the binary seeds (saved maps, encoded images) that cannot be written by hand:
#   build-fuzz/test/fuzz/make_fuzz_seeds test/fuzz/corpus
add_executable(make_fuzz_seeds make_fuzz_seeds.cpp)
target_link_libraries(make_fuzz_seeds PRIVATE hilbert_explorer::hilbert_explorer)
he_set_warnings(make_fuzz_seeds)
