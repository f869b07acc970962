// The query-rounds probe (query-rounds-probe.patch): one lane's steps of each
// contact-candidate query on the CPU, and for the queries of 90 steps or more
// the rounds of 4, 8 and 32 lanes (tests/thread_lanes.hpp), printed to
// stderr. Not part of the library. Copy this file beside
// include/tryon/cloth/kernels.hpp, apply query-rounds-probe.patch, and build
// tryon-drape with -DTRYON_CUDA=OFF -DCMAKE_CXX_FLAGS=-I$PWD/tests; then
// OMP_NUM_THREADS=1 tryon-drape --scene ... --backend cpu 2> rounds.log.
#pragma once
#include <array>
#include <condition_variable>
#include <cstdio>
#include <cstring>
#include <mutex>
#include <thread>
#include <vector>
#include <algorithm>
#include "thread_lanes.hpp"  // tests/: build with it on the include path
#include "tryon/bvh/bvh_view.hpp"
namespace probe {
using namespace tryon;
using thread_lanes::CountingLane;
using thread_lanes::ThreadLanes;

template <int G, class D>
long rounds_of(const LbvhView& bvh, Vec3 p, float r2, const D& d2, Nearest* out) {
  typename ThreadLanes<G>::Shared shared;
  std::vector<std::thread> th;
  for (int r = 0; r < G; ++r)
    th.emplace_back([&, r] {
      const ThreadLanes<G> me(shared, r);
      const Nearest n = query_nearest(bvh, p, r2, d2, me);
      if (r == 0) *out = n;
    });
  for (auto& t : th) t.join();
  return shared.rounds;
}
template <class D>
void record(const LbvhView& bvh, int i, Vec3 p, float r2, const D& d2) {
  static std::mutex m;
  long steps = 0;
  const Nearest one = query_nearest(bvh, p, r2, d2, CountingLane{{}, &steps});
  static long count = 0, total = 0, longest = 0;
  std::lock_guard<std::mutex> lock(m);
  ++count; total += steps; longest = std::max(longest, steps);
  if (count % 7168 == 0) std::fprintf(stderr, "queries %ld mean %.1f longest %ld\n", count, double(total) / count, longest);
  if (steps < 90) return;
  Nearest n4, n8, n32;
  const long r4 = rounds_of<4>(bvh, p, r2, d2, &n4), r8 = rounds_of<8>(bvh, p, r2, d2, &n8), r32 = rounds_of<32>(bvh, p, r2, d2, &n32);
  std::fprintf(stderr, "long %d steps %ld rounds4 %ld rounds8 %ld rounds32 %ld same %d r %.4f d %.4f p %.3f %.3f %.3f\n", i, steps, r4, r8, r32,
               n4.prim == one.prim && n8.prim == one.prim && n32.prim == one.prim, std::sqrt(r2), std::sqrt(one.distance2), p.x, p.y, p.z);
}
}  // namespace probe
