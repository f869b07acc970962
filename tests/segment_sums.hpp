// A case for Backend::reduce_segments, shared by the CPU and CUDA backends'
// tests: segments of 0 and 1 element, one of exactly the CUDA backend's
// chunk of a block (4,096), one just past it, one of many chunks, and a
// short one last.
#pragma once

#include <cstdint>
#include <numeric>
#include <vector>

#include "tryon/config.hpp"

namespace segment_sums {

inline std::vector<int> sizes() { return {0, 1, 4096, 4097, 70000, 3}; }

inline std::vector<int> offsets() {
  const std::vector<int> n = sizes();
  std::vector<int> o(1, 0);
  for (int k : n) o.push_back(o.back() + k);
  return o;
}

// Depends on the segment and the element, so a segment read as another, or
// an element skipped or read twice, changes a sum.
struct Value {
  TRYON_HD std::int64_t operator()(int s, int j) const { return std::int64_t(s + 1) * 1000003 + j % 97; }
};
struct Add {
  TRYON_HD std::int64_t operator()(std::int64_t a, std::int64_t b) const { return a + b; }
};

// The sums, on the host, one element at a time.
inline std::vector<std::int64_t> expected() {
  const std::vector<int> n = sizes();
  std::vector<std::int64_t> sums;
  for (int s = 0; s < static_cast<int>(n.size()); ++s) {
    std::int64_t acc = 0;
    for (int j = 0; j < n[s]; ++j) acc += Value{}(s, j);
    sums.push_back(acc);
  }
  return sums;
}

}  // namespace segment_sums
