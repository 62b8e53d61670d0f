include(GoogleTest)
# Each test/<concern>/test_<name>.cpp is one GoogleTest executable `test_<name>` linked to the
# library and registered with CTest (one CTest test per TEST). Tests that read ../shared/data get
# its path as HE_SHARED_DATA_DIR and GTEST_SKIP with a clear message when it is absent.
set(HE_SHARED_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH "Read-only test data shared beside the project")
set(HE_TEST_TIMEOUT_S 600)
function(he_add_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE hilbert_explorer::hilbert_explorer GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE
    HE_SHARED_DATA_DIR="${HE_SHARED_DATA_DIR}" HE_PROJECT_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
  he_set_warnings(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${HE_TEST_TIMEOUT_S})
endfunction()
file(GLOB HE_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/test_*.cpp)
foreach(src ${HE_TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  he_add_test(${name} ${src})
endforeach()
