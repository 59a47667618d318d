# A program outside the deckland package, built against it with find_package(deckland):
#   cmake -S examples -B build-example -Ddeckland_DIR=<deckland build dir>
#   cmake -S examples -B build-example -DCMAKE_PREFIX_PATH=<deckland install prefix>
cmake_minimum_required(VERSION 3.16)
project(deckland_examples LANGUAGES CXX)

find_package(deckland 0.1 REQUIRED)

add_executable(pad_summary pad_summary.cpp)
target_link_libraries(pad_summary PRIVATE deckland::deckland)
target_compile_features(pad_summary PRIVATE cxx_std_17)
