# SPDX-License-Identifier: MIT
cmake_minimum_required(VERSION 3.25)
project(Tilth VERSION 0.1.0 DESCRIPTION "Discrete-element simulation of soil and soil-engaging tools" LANGUAGES CXX)

# Install rules and tests only when tilth is the top-level project, not when it is
# pulled in with add_subdirectory (the "master project" switch of fmt).
set(TILTH_MASTER_PROJECT OFF)
if(CMAKE_CURRENT_SOURCE_DIR STREQUAL CMAKE_SOURCE_DIR)
  set(TILTH_MASTER_PROJECT ON)
endif()
option(TILTH_BUILD_TESTS "Build tilth's tests" ${TILTH_MASTER_PROJECT})
option(TILTH_BUILD_EXAMPLES "Build tilth's examples" ${TILTH_MASTER_PROJECT})
option(TILTH_INSTALL "Generate tilth's install rules" ${TILTH_MASTER_PROJECT})
option(TILTH_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

include(GNUInstallDirs)
list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(TilthWarnings)
if(TILTH_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)
find_package(fmt REQUIRED)
find_package(yaml-cpp REQUIRED)
# Threads in the core: OpenMP comes with the compiler (libgomp), so it adds no dependency.
find_package(OpenMP REQUIRED)

# Where plugins live, relative to the install prefix; the core looks there last.
set(TILTH_PLUGIN_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/tilth/plugins)
# Plugins built in this tree land in one folder so the build tree runs like an install.
set(TILTH_BUILD_PLUGIN_DIR ${CMAKE_BINARY_DIR}/lib/tilth/plugins)
include(TilthPlugin)

add_subdirectory(core)
add_subdirectory(plugins)
if(TILTH_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(TILTH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(TILTH_INSTALL)
  include(TilthInstall)
endif()
