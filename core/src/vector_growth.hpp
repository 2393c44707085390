// SPDX-License-Identifier: MIT
#pragma once
// Arrays sized again at every neighbour-list rebuild. Growing one to exactly its new size makes
// each rebuild of a filling scene (a pour) allocate, and fault in page by page, a fresh block;
// an eighth more than asked lets the next few rebuilds reuse it.
#include <cstddef>
#include <vector>

namespace tilth::detail {

template <class T>
void reserve_with_headroom(std::vector<T>& array, std::size_t size) {
  if (size > array.capacity()) {
    array.clear();  // nothing to copy into the new block
    array.reserve(size + size / 8);
  }
}

template <class T>
void assign_with_headroom(std::vector<T>& array, std::size_t size, const T& value) {
  reserve_with_headroom(array, size);
  array.assign(size, value);
}

}  // namespace tilth::detail
