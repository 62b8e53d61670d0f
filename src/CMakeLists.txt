# Every .cpp under src/<concern>/ is a compiled part of the library (CONFIGURE_DEPENDS re-globs on
# build, so adding a file needs no edit here).
file(GLOB HE_LIB_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/*.cpp)
target_sources(hilbert_explorer PRIVATE ${HE_LIB_SOURCES})
