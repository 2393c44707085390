# SPDX-License-Identifier: MIT
# One folder per reference plugin, each declared with tilth_add_plugin (cmake/TilthPlugin.cmake),
# the same function an out-of-tree plugin uses through find_package(Tilth).
tilth_add_plugin(hertz_mindlin SOURCES hertz_mindlin/hertz_mindlin.cpp)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/jkr/jkr.cpp)
  tilth_add_plugin(jkr SOURCES jkr/jkr.cpp)
endif()
