# An outside project that links hilbert_explorer through its installed package config.
# scripts/test.sh installs the library to a prefix and builds this against it.
cmake_minimum_required(VERSION 3.16)
project(hilbert_explorer_consumer LANGUAGES CXX)
find_package(hilbert_explorer 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE hilbert_explorer::hilbert_explorer)
