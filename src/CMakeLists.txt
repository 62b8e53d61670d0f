# One file per concern lists its compiled parts; keeps concurrent work on different concerns apart.
include(${CMAKE_CURRENT_SOURCE_DIR}/mapping/sources.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/io/sources.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/sim/sources.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/planning/sources.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/explore/sources.cmake OPTIONAL)
