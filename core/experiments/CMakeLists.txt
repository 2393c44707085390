# SPDX-License-Identifier: MIT
# tilth_experiments (Tilth::experiments): the virtual experiments and their measurement
# operators. Every src/*.cpp is part of it, so scenes and runners are added by dropping a file
# into src/ (CONFIGURE_DEPENDS re-globs on the next build).

# Image files: stb_image / stb_image_write from Debian's libstb-dev, through its pkg-config file,
# linking the compiled libstb.so (see include/tilth/experiments/image.hpp).
find_package(PkgConfig REQUIRED)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)

file(GLOB tilth_experiments_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(tilth_experiments SHARED ${tilth_experiments_sources})
add_library(Tilth::experiments ALIAS tilth_experiments)
set_target_properties(tilth_experiments PROPERTIES
  EXPORT_NAME experiments
  VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR}
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
target_include_directories(tilth_experiments PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(tilth_experiments PUBLIC cxx_std_20)
# stb stays private: no public header includes it, so consumers need neither it nor its flags.
target_link_libraries(tilth_experiments PUBLIC Tilth::core Eigen3::Eigen PRIVATE fmt::fmt yaml-cpp PkgConfig::STB)
tilth_set_warnings(tilth_experiments)

if(TILTH_INSTALL)
  install(TARGETS tilth_experiments EXPORT TilthTargets
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
    INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(DIRECTORY include/tilth DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endif()
