# SPDX-License-Identifier: MIT
find_package(doctest REQUIRED)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/calibration/CMakeLists.txt)
  add_subdirectory(calibration)
endif()
