include(GoogleTest)
# he_add_test(NAME src...): one GoogleTest executable linked to the library, registered with CTest.
# Tests that read ../shared/data get its path as HE_SHARED_DATA_DIR and skip (GTEST_SKIP) when absent.
set(HE_SHARED_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH "Read-only test data shared beside the project")
set(HE_TEST_TIMEOUT_S 600)
function(he_add_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE hilbert_explorer::hilbert_explorer GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    HE_SHARED_DATA_DIR="${HE_SHARED_DATA_DIR}" HE_PROJECT_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
  he_set_warnings(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${HE_TEST_TIMEOUT_S})
endfunction()
foreach(area mapping io sim planning explore)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()
