# SPDX-License-Identifier: MIT
# A third party's contact model, built against an installed tilth and nothing else:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<tilth prefix> && cmake --build build
#   TILTH_PLUGIN_PATH=$PWD/build <prefix>/bin/tilth run scene.yaml --out out
cmake_minimum_required(VERSION 3.25)
project(linear_cohesion_plugin LANGUAGES CXX)
find_package(Tilth 0.1 CONFIG REQUIRED)
tilth_add_plugin(linear_cohesion SOURCES linear_cohesion.cpp INSTALL)
