# SPDX-License-Identifier: MIT
# tilth_add_plugin(<name> SOURCES <file>... [INSTALL [DESTINATION <dir>]])
#
# Builds a tilth plugin: a shared object with hidden visibility that sees only the plugin ABI
# (Tilth::plugin_api), named tilth_<name>.so. Works in tilth's own tree and, through
# find_package(Tilth), in a third party's: in tilth's tree the plugin lands in the build
# tree's plugin folder and is installed beside the core; elsewhere it lands in the caller's
# binary folder (point TILTH_PLUGIN_PATH or the scene's `plugins:` at it). INSTALL installs it:
# by default into Tilth_PLUGIN_DIR, the installed tilth's own plugin folder (an absolute path,
# so `cmake --install --prefix` does not move it, and a tilth under /usr needs root), where
# tilth finds it with no setting; with DESTINATION into <dir>, relative to the project's own
# install prefix unless absolute (then put that folder on TILTH_PLUGIN_PATH).
function(tilth_add_plugin name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "INSTALL" "DESTINATION" "SOURCES")
  if(arg_DESTINATION AND NOT arg_INSTALL)
    message(FATAL_ERROR "tilth_add_plugin(${name}): DESTINATION goes with INSTALL")
  endif()
  if(NOT arg_SOURCES)
    message(FATAL_ERROR "tilth_add_plugin(${name}): SOURCES is required")
  endif()
  set(target tilth_plugin_${name})
  add_library(${target} MODULE ${arg_SOURCES})
  set_target_properties(${target} PROPERTIES
    OUTPUT_NAME tilth_${name}
    PREFIX ""
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON)
  if(TARGET Tilth::plugin_api)
    target_link_libraries(${target} PRIVATE Tilth::plugin_api)
  endif()
  target_compile_features(${target} PRIVATE cxx_std_20)
  # GCC's note on passing SIMD vectors by value (tilth/plugin/lanes.hpp: inline helpers only).
  target_compile_options(${target} PRIVATE $<$<CXX_COMPILER_ID:GNU>:-Wno-psabi>)
  if(COMMAND tilth_set_warnings)
    tilth_set_warnings(${target})
  endif()
  if(DEFINED TILTH_BUILD_PLUGIN_DIR)
    # tilth's own tree: the build tree mirrors the installed layout.
    set_target_properties(${target} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${TILTH_BUILD_PLUGIN_DIR})
    if(TILTH_INSTALL)
      install(TARGETS ${target} LIBRARY DESTINATION ${TILTH_PLUGIN_INSTALL_DIR} COMPONENT plugins)
    endif()
  elseif(arg_INSTALL)
    if(arg_DESTINATION)
      install(TARGETS ${target} LIBRARY DESTINATION ${arg_DESTINATION})
    else()
      install(TARGETS ${target} LIBRARY DESTINATION ${Tilth_PLUGIN_DIR})
    endif()
  endif()
endfunction()
