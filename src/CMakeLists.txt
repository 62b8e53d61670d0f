# The library's floors (see the top-level CMakeLists.txt): every .cpp under src/<concern>/ is part
# of its concern's floor (CONFIGURE_DEPENDS re-globs on build, so adding a file needs no edit here).
function(he_floor_sources var)
  set(out)
  foreach(dir ${ARGN})
    file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.cpp)
    list(APPEND out ${srcs})
  endforeach()
  set(${var} ${out} PARENT_SCOPE)
endfunction()

he_floor_sources(base_srcs geometry io control)
he_floor_library(base ${CMAKE_CURRENT_SOURCE_DIR}/version.cpp ${base_srcs})
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/version.cpp PROPERTIES COMPILE_DEFINITIONS HE_VERSION_STRING="${PROJECT_VERSION}")
target_link_libraries(hilbert_explorer_base PUBLIC Eigen3::Eigen hilbert_explorer_deps::opencv PRIVATE yaml-cpp)

# planning/ is header-only (Eigen): an interface floor.
add_library(hilbert_explorer_planning INTERFACE)
add_library(hilbert_explorer::planning ALIAS hilbert_explorer_planning)
set_target_properties(hilbert_explorer_planning PROPERTIES EXPORT_NAME planning)
target_compile_features(hilbert_explorer_planning INTERFACE cxx_std_17)
target_include_directories(hilbert_explorer_planning INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(hilbert_explorer_planning INTERFACE Eigen3::Eigen)

he_floor_sources(mapping_srcs mapping)
he_floor_library(mapping ${mapping_srcs})
# octomap's CMake config gives variables, not targets.
target_include_directories(hilbert_explorer_mapping SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
target_link_libraries(hilbert_explorer_mapping PUBLIC hilbert_explorer_base PRIVATE ${OCTOMAP_LIBRARIES})

he_floor_sources(sim_srcs sim)
he_floor_library(sim ${sim_srcs})
target_link_libraries(hilbert_explorer_sim PUBLIC hilbert_explorer_base)

he_floor_sources(explore_srcs explore)
he_floor_library(explore ${explore_srcs})
target_link_libraries(hilbert_explorer_explore PUBLIC hilbert_explorer_mapping hilbert_explorer_planning PRIVATE fcl)

he_floor_sources(mission_srcs mission)
he_floor_library(mission ${mission_srcs})
target_link_libraries(hilbert_explorer_mission PUBLIC hilbert_explorer_explore hilbert_explorer_sim nlohmann_json::nlohmann_json
                      PRIVATE yaml-cpp)

he_floor_sources(viz_srcs viz)
he_floor_library(viz ${viz_srcs})
target_link_libraries(hilbert_explorer_viz PUBLIC hilbert_explorer_explore)

# The layers, checked by the linker: each floor linked whole into a program with only the floors
# below it; a symbol from a floor above (an include that ran back up) leaves it unresolved.
foreach(floor base mapping sim explore mission viz)
  add_executable(he_floor_check_${floor} ${CMAKE_CURRENT_SOURCE_DIR}/floor_check.cpp)
  target_link_libraries(he_floor_check_${floor} PRIVATE "$<LINK_LIBRARY:WHOLE_ARCHIVE,hilbert_explorer_${floor}>")
endforeach()
