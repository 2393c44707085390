# SPDX-License-Identifier: MIT
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/calibration/CMakeLists.txt)
  add_subdirectory(calibration)
endif()
add_subdirectory(embedding)
add_subdirectory(benchmark)
