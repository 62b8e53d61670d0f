# Each apps/<name>/main.cpp (plus any other .cpp beside it) is one installed command-line program.
# apps/common/ is the small library of what several programs share (their command-line options).
file(GLOB HE_APPS_COMMON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/common/*.cpp)
add_library(he_apps_common STATIC ${HE_APPS_COMMON_SOURCES})
target_include_directories(he_apps_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/common)
target_link_libraries(he_apps_common PUBLIC hilbert_explorer::hilbert_explorer nlohmann_json::nlohmann_json CLI11::CLI11)
he_set_warnings(he_apps_common)

file(GLOB HE_APP_DIRS LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${HE_APP_DIRS})
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/main.cpp)
    get_filename_component(name ${dir} NAME)
    file(GLOB srcs CONFIGURE_DEPENDS ${dir}/*.cpp)
    add_executable(${name} ${srcs})
    target_link_libraries(${name} PRIVATE he_apps_common CLI11::CLI11)
    he_set_warnings(${name})
    install(TARGETS ${name} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  endif()
endforeach()
