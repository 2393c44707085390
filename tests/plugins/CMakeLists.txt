# SPDX-License-Identifier: MIT
# Deliberately broken or conflicting plugins, for the plugin-loading error tests, and one model
# that reports any critical time step it is given. They are
# built into their own folder, never into the plugin folder the core searches.
set(broken_dir ${CMAKE_CURRENT_BINARY_DIR}/broken)
function(tilth_test_plugin name)
  add_library(${name} MODULE ${ARGN})
  target_link_libraries(${name} PRIVATE Tilth::plugin_api)
  set_target_properties(${name} PROPERTIES PREFIX "" CXX_VISIBILITY_PRESET hidden LIBRARY_OUTPUT_DIRECTORY ${broken_dir})
endfunction()
tilth_test_plugin(wrong_abi wrong_abi.cpp)
tilth_test_plugin(wrong_toolchain wrong_toolchain.cpp)
tilth_test_plugin(no_descriptor no_descriptor.cpp)
tilth_test_plugin(duplicate_model duplicate_model.cpp)
tilth_test_plugin(failing_registration failing_registration.cpp)
tilth_test_plugin(ignored_clash duplicate_model.cpp)
tilth_test_plugin(fixed_critical_step fixed_critical_step.cpp)
tilth_test_plugin(throwing_registration throwing_registration.cpp)
tilth_test_plugin(throwing_registration_non_std throwing_registration.cpp)
target_compile_definitions(ignored_clash PRIVATE TILTH_IGNORE_REFUSAL)
target_compile_definitions(throwing_registration_non_std PRIVATE TILTH_THROW_NON_STD)
# The same plugin (one descriptor name) twice in one folder, for the search's shadowing.
set(shadow_dir ${CMAKE_CURRENT_BINARY_DIR}/shadowed)
foreach(copy a_fixed_critical_step b_fixed_critical_step)
  add_library(${copy} MODULE fixed_critical_step.cpp)
  target_link_libraries(${copy} PRIVATE Tilth::plugin_api)
  set_target_properties(${copy} PROPERTIES PREFIX "" CXX_VISIBILITY_PRESET hidden LIBRARY_OUTPUT_DIRECTORY ${shadow_dir})
endforeach()
add_custom_target(tilth_test_plugins DEPENDS wrong_abi wrong_toolchain no_descriptor duplicate_model failing_registration ignored_clash
                                             fixed_critical_step throwing_registration throwing_registration_non_std a_fixed_critical_step
                                             b_fixed_critical_step)
set(TILTH_TEST_SHADOWED_PLUGIN_DIR ${shadow_dir} PARENT_SCOPE)
set(TILTH_TEST_BROKEN_PLUGIN_DIR ${broken_dir} PARENT_SCOPE)
