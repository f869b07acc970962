// Host stand-ins for a GPU's groups of lanes (tryon::OneLane says what a
// group provides), for checking and counting the lanes' queries on the CPU:
// test_lbvh_cpu, and docs/gpu-2026-12-21/probe_lanes.hpp.
#pragma once

#include <algorithm>
#include <array>
#include <condition_variable>
#include <cstdint>
#include <cstring>
#include <mutex>
#include <thread>
#include <vector>

#include "tryon/bvh/bvh_view.hpp"

namespace thread_lanes {
using tryon::OneLane;

// G host threads as one group of lanes (tryon::OneLane lists what a group
// provides), in lockstep through a barrier: the lanes' query of a GPU
// backend, checked where there is no GPU.
template <int G>
class ThreadLanes {
 public:
  struct Shared {
    std::mutex mutex;
    std::condition_variable changed;
    int arrived = 0;
    long generation = 0;
    std::array<unsigned long long, G> slot{};
    long rounds = 0;  // of all the queries
  };
  static constexpr int size = G;
  static constexpr unsigned all = G == 32 ? 0xffffffffu : (1u << G) - 1u;
  ThreadLanes(Shared& shared, int rank) : shared_(&shared), rank_(rank) {}

  int rank() const { return rank_; }
  void sync() const { barrier(); }
  unsigned ballot(bool b) const {
    const auto all_values = exchange(b ? 1u : 0u);
    unsigned mask = 0;
    for (int k = 0; k < G; ++k) mask |= static_cast<unsigned>(all_values[k]) << k;
    return mask;
  }
  int count(unsigned mask) const { return __builtin_popcount(mask); }
  int count_below(unsigned mask) const { return __builtin_popcount(mask & ((1u << rank_) - 1u)); }
  int nth_lane(unsigned mask, int n) const {
    for (int k = 0; k < n; ++k) mask &= mask - 1u;
    return __builtin_ctz(mask);
  }
  template <class T>
  T shuffle(T value, int lane) const {
    static_assert(sizeof(T) == 4, "ThreadLanes::shuffle: int or float");
    std::uint32_t bits;
    std::memcpy(&bits, &value, 4);
    bits = static_cast<std::uint32_t>(exchange(bits)[lane]);
    std::memcpy(&value, &bits, 4);
    return value;
  }
  void round() const {
    if (rank_ == 0) ++shared_->rounds;
  }
  unsigned long long min(unsigned long long value) const {
    const auto all_values = exchange(value);
    return *std::min_element(all_values.begin(), all_values.end());
  }
  unsigned min(unsigned value) const { return static_cast<unsigned>(min(static_cast<unsigned long long>(value))); }

 private:
  void barrier() const {
    std::unique_lock<std::mutex> lock(shared_->mutex);
    const long generation = shared_->generation;
    if (++shared_->arrived == G) {
      shared_->arrived = 0;
      ++shared_->generation;
      shared_->changed.notify_all();
    } else {
      shared_->changed.wait(lock, [&] { return shared_->generation != generation; });
    }
  }
  // Every lane's value: each writes its own, all wait, all read, all wait.
  std::array<unsigned long long, G> exchange(unsigned long long value) const {
    shared_->slot[rank_] = value;
    barrier();
    const auto values = shared_->slot;
    barrier();
    return values;
  }
  Shared* shared_;
  int rank_;
};

// Runs body(lanes) on G host threads, each with its lane of one group;
// returns the rounds that the group's queries took in all.
template <int G, class Body>
long run_on_lanes(const Body& body) {
  typename ThreadLanes<G>::Shared shared;
  std::vector<std::thread> threads;
  for (int r = 0; r < G; ++r) threads.emplace_back([&, r] { body(ThreadLanes<G>(shared, r)); });
  for (std::thread& t : threads) t.join();
  return shared.rounds;
}

// One lane that counts its rounds (a step each: one node or leaf).
struct CountingLane : OneLane {
  long* rounds;
  void round() const { ++*rounds; }
};

}  // namespace thread_lanes
