# SPDX-License-Identifier: MIT
# Tillage-tool software embedding tilth: builds inside tilth's tree, or on its own against an
# installed tilth:  cmake -S examples/embedding -B build-embedding -DCMAKE_PREFIX_PATH=<prefix>
cmake_minimum_required(VERSION 3.25)
project(tilth_embedding_example LANGUAGES CXX)
if(NOT TARGET Tilth::core)
  find_package(Tilth 0.1 CONFIG REQUIRED)
endif()
add_executable(soil_bin_draft soil_bin_draft.cpp)
target_link_libraries(soil_bin_draft PRIVATE Tilth::core)
target_compile_features(soil_bin_draft PRIVATE cxx_std_20)
