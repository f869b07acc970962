// Tests of CudaBackend's primitives themselves (label `cuda`), compiled by
// nvcc: the graphs that a simulator's frames are replayed from, and the two
// streams of fork_join, each with its own scratch.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdint>
#include <numeric>
#include <string>
#include <vector>

#include "segment_sums.hpp"
#include "tree_checks.hpp"
#include "tryon/backends/cuda.cuh"

using namespace tryon;

namespace {
using Keys = CudaBackend::Buffer<std::uint32_t>;

void require_device() {
  int count = 0;
  const cudaError_t status = cudaGetDeviceCount(&count);
  INFO("cudaGetDeviceCount: " << cudaGetErrorString(status));
  REQUIRE(status == cudaSuccess);
  REQUIRE(count > 0);
}

// n keys with many repeats, and the values 0..n-1, to sort by key.
struct Pairs {
  std::vector<std::uint32_t> keys, values;
};
Pairs make_pairs(std::size_t n, std::uint32_t seed) {
  Pairs p{std::vector<std::uint32_t>(n), std::vector<std::uint32_t>(n)};
  std::uint32_t s = seed;
  for (std::size_t i = 0; i < n; ++i) {
    s = s * 1664525u + 1013904223u;
    p.keys[i] = s >> 20;  // 12 bits: repeats, where stability shows
    p.values[i] = static_cast<std::uint32_t>(i);
  }
  return p;
}
// The stable sort of p on the host.
Pairs sorted(const Pairs& p) {
  std::vector<std::uint32_t> order(p.keys.size());
  std::iota(order.begin(), order.end(), 0u);
  std::stable_sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return p.keys[a] < p.keys[b]; });
  Pairs s{std::vector<std::uint32_t>(order.size()), order};
  for (std::size_t i = 0; i < order.size(); ++i) s.keys[i] = p.keys[order[i]];
  return s;
}
// A pair of device buffers holding p.
struct DevicePairs {
  Keys keys, values;
  void upload(const Pairs& p) {
    keys.upload(p.keys);
    values.upload(p.values);
  }
  void require_equal(const Pairs& expected) const {
    REQUIRE(keys.to_host() == expected.keys);
    REQUIRE(values.to_host() == expected.values);
  }
};
}  // namespace

// A graph holds the addresses of the scratch it was captured with. When later
// work grows that scratch (a reallocation), the graph must not replay into the
// freed memory: the backend captures it again. Run under compute-sanitizer
// memcheck, a replay into freed scratch is an invalid access.
TEST_CASE("cuda backend: a graph survives its scratch growing after the capture", "[cuda]") {
  require_device();
  CudaBackend backend;
  const std::size_t small = 3000, large = 1 << 21;
  DevicePairs d;
  CudaBackend::Graph graph;
  auto sort_small = [&] { backend.sort_pairs(d.keys.data(), d.values.data(), small); };
  auto replay_and_check = [&](std::uint32_t seed) {
    const Pairs p = make_pairs(small, seed);
    d.upload(p);
    backend.replay(graph, sort_small);
    backend.synchronize();
    d.require_equal(sorted(p));
  };
  for (std::uint32_t round = 0; round < 3; ++round) replay_and_check(round);  // run, capture, replay
  {
    // A larger sort on the same stream: its scratch moves to new allocations.
    const Pairs p = make_pairs(large, 99);
    DevicePairs big;
    big.upload(p);
    backend.sort_pairs(big.keys.data(), big.values.data(), large);
    backend.synchronize();
    big.require_equal(sorted(p));
  }
  for (std::uint32_t round = 3; round < 6; ++round) replay_and_check(round);
}

// fork_join's two branches each sort with their own scratch, inside a graph
// too, and a growth of either stream's scratch is survived as above.
TEST_CASE("cuda backend: fork_join's branches sort at once, in a graph", "[cuda]") {
  require_device();
  CudaBackend backend;
  const std::size_t side_n = 5000, main_n = 2000;
  DevicePairs side, main;
  CudaBackend::Graph graph;
  auto both = [&] {
    backend.fork_join([&] { backend.sort_pairs(side.keys.data(), side.values.data(), side_n); },
                      [&] { backend.sort_pairs(main.keys.data(), main.values.data(), main_n); });
  };
  auto replay_and_check = [&](std::uint32_t seed) {
    const Pairs ps = make_pairs(side_n, seed), pm = make_pairs(main_n, seed + 1000);
    side.upload(ps);
    main.upload(pm);
    backend.replay(graph, both);
    backend.synchronize();  // the main stream waits for the side branch (the join)
    side.require_equal(sorted(ps));
    main.require_equal(sorted(pm));
  };
  for (std::uint32_t round = 0; round < 3; ++round) replay_and_check(round);
  {
    const Pairs p = make_pairs(1 << 20, 7);
    DevicePairs big;
    big.upload(p);
    backend.fork_join([&] { backend.sort_pairs(big.keys.data(), big.values.data(), p.keys.size()); }, [] {});
    backend.synchronize();
    big.require_equal(sorted(p));
  }
  for (std::uint32_t round = 3; round < 6; ++round) replay_and_check(round);
}

TEST_CASE("cuda backend: 64-bit keys sort stably", "[cuda]") {
  require_device();
  CudaBackend backend;
  for (std::size_t n : {std::size_t{0}, std::size_t{1}, std::size_t{5000}, std::size_t{1} << 20}) {
    std::vector<std::uint64_t> keys(n);
    std::vector<std::uint32_t> values(n);
    std::uint64_t s = n + 1;
    for (std::size_t i = 0; i < n; ++i) {
      s = s * 6364136223846793005ull + 1442695040888963407ull;
      // A tree's index (0 to 1,055) above a 30-bit code with repeats, as
      // Lbvh::BatchBuild sorts them.
      keys[i] = ((s >> 33) % 1056) << 30 | ((s >> 8) & 0xfffu);
      values[i] = static_cast<std::uint32_t>(i);
    }
    std::vector<std::uint32_t> order(n);
    std::iota(order.begin(), order.end(), 0u);
    std::stable_sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return keys[a] < keys[b]; });
    std::vector<std::uint64_t> want(n);
    for (std::size_t i = 0; i < n; ++i) want[i] = keys[order[i]];
    CudaBackend::Buffer<std::uint64_t> dk;
    CudaBackend::Buffer<std::uint32_t> dv;
    dk.upload(keys);
    dv.upload(values);
    backend.sort_pairs(dk.data(), dv.data(), n, 41);
    backend.synchronize();
    REQUIRE(dk.to_host() == want);
    REQUIRE(dv.to_host() == order);
  }
}

TEST_CASE("cuda backend: trees built as a batch equal trees built one by one", "[cuda]") {
  require_device();
  bvh_cases::check_batch_build<CudaBackend>({700, 0, 1, 2, 3, 5000, 1, 2500, 64, 65});
  // Many trees of a body's size, as a batch of pairs rebuilds them.
  bvh_cases::check_batch_build<CudaBackend>(std::vector<int>(300, 3000));
}

// One launch for the segments that fit a block's chunk, a second pass for
// those past it; the sums equal the host's, element by element.
TEST_CASE("cuda backend: reduce_segments over segments of 0 to 70,000 elements", "[cuda]") {
  require_device();
  CudaBackend be;
  const std::vector<int> offsets = segment_sums::offsets();
  const int segments = static_cast<int>(offsets.size()) - 1;
  CudaBackend::Buffer<int> device_offsets;
  device_offsets.upload(offsets);
  CudaBackend::Buffer<std::int64_t> out;
  out.upload(std::vector<std::int64_t>(segments, -1));
  be.reduce_segments(device_offsets.data(), segments, 70000, segment_sums::Value{}, std::int64_t{0},
                     segment_sums::Add{}, out.data());
  REQUIRE(out.to_host() == segment_sums::expected());
  // Segments that each fit one chunk take the single launch.
  const std::vector<int> small = {0, 3, 3 + 4096};
  device_offsets.upload(small);
  be.reduce_segments(device_offsets.data(), 2, 4096, segment_sums::Value{}, std::int64_t{0}, segment_sums::Add{},
                     out.data());
  const std::vector<std::int64_t> got = out.to_host();
  REQUIRE(got[0] == 3 * 1000003 + (0 + 1 + 2));
  std::int64_t second = 0;
  for (int j = 0; j < 4096; ++j) second += segment_sums::Value{}(1, j);
  REQUIRE(got[1] == second);
}
