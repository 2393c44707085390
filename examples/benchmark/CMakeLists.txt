# SPDX-License-Identifier: MIT
# Benchmarks against the peer engines (not run by CI): see README.md here.
add_executable(settle_benchmark settle_benchmark.cpp)
target_link_libraries(settle_benchmark PRIVATE Tilth::core)
tilth_set_warnings(settle_benchmark)
