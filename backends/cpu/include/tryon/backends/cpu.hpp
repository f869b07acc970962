// The OpenMP CPU backend: the reference that cross-checks the CUDA backend.
#pragma once

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <type_traits>
#include <vector>

#include "tryon/error.hpp"

namespace tryon {

class CpuBackend {
 public:
  static constexpr const char* name = "cpu";
  static constexpr bool is_device = false;
  static constexpr bool has_fused_path = false;  // see SimParams::frame_path

  // Owning storage; data() is the view that per-element functions receive.
  template <class T>
  class Buffer {
   public:
    Buffer() = default;
    explicit Buffer(std::size_t n) : data_(n) {}
    void resize(std::size_t n) { data_.resize(n); }
    std::size_t size() const { return data_.size(); }
    T* data() { return data_.data(); }
    const T* data() const { return data_.data(); }
    void upload(const T* host, std::size_t n) {
      data_.assign(host, host + n);
    }
    void upload(const std::vector<T>& host) { upload(host.data(), host.size()); }
    void download(T* host, std::size_t n) const {
      if (n > data_.size()) throw Error("tryon: download of more elements than the buffer holds");
      std::copy(data_.begin(), data_.begin() + static_cast<std::ptrdiff_t>(n), host);
    }
    std::vector<T> to_host() const { return data_; }

   private:
    std::vector<T> data_;
  };

  // Runs f(i) for i in [0, n). Static scheduling keeps the work split fixed.
  template <class F>
  void for_each(std::size_t n, const F& f) {
    const std::int64_t count = static_cast<std::int64_t>(n);
#pragma omp parallel for schedule(static) if (count > 2048)
    for (std::int64_t i = 0; i < count; ++i) f(static_cast<int>(i));
  }

  // A function that can use a group of lanes an element (tryon::OneLane):
  // here, one thread each, f(i).
  template <class F>
  void for_each_lanes(std::size_t n, const F& f) {
    for_each(n, f);
  }

  // Runs f(i) for the groups [offsets[g], offsets[g+1]) one after the other,
  // each group in parallel (the constraint colours). One parallel region for
  // all groups: a fork and join per group would cost more than small groups.
  template <class F>
  void for_each_group(const std::vector<int>& offsets, const F& f) {
    const int groups = static_cast<int>(offsets.size()) - 1;
    if (groups <= 0) return;
    const bool parallel = offsets.back() - offsets.front() > 2048 * groups / 4;
#pragma omp parallel if (parallel)
    for (int g = 0; g < groups; ++g) {
#pragma omp for schedule(static)
      for (int i = offsets[g]; i < offsets[g + 1]; ++i) f(i);
    }
  }

  template <class T>
  void fill(T* dst, std::size_t n, T value) {
    for_each(n, [=](int i) { dst[i] = value; });
  }

  template <class T>
  void copy(T* dst, const T* src, std::size_t n) {
    if (n) std::memcpy(dst, src, n * sizeof(T));
  }
  // Host memory to backend memory, in queue order; `host` may change once
  // the call returns.
  template <class T>
  void upload_async(T* dst, const T* host, std::size_t n) {
    copy(dst, host, n);
  }

  // Stable LSD radix sort of (key, value) pairs on bits [0, key_bits), in place.
  // Passes of 8 bits; each pass splits the array into one contiguous chunk per
  // thread, counts digits per chunk, and scatters in (digit, chunk) order, which
  // keeps equal keys in input order.
  // Keys of 32 or 64 bits.
  template <class Key>
  void sort_pairs(Key* keys, std::uint32_t* values, std::size_t n, int key_bits = 8 * static_cast<int>(sizeof(Key))) {
    static_assert(std::is_same<Key, std::uint32_t>::value || std::is_same<Key, std::uint64_t>::value,
                  "sort_pairs: 32- or 64-bit unsigned keys");
    if (n < 2) return;
    std::vector<Key>& scratch_keys = scratch_keys_of(keys);
    scratch_keys.resize(n);
    scratch_values_.resize(n);
    Key* src_k = keys;
    std::uint32_t* src_v = values;
    Key* dst_k = scratch_keys.data();
    std::uint32_t* dst_v = scratch_values_.data();
    const int threads = std::max(1, std::min(omp_get_max_threads(), static_cast<int>(n / 4096) + 1));
    std::vector<std::size_t> counts(static_cast<std::size_t>(threads) * 256);
    for (int shift = 0; shift < key_bits; shift += 8) {
      std::fill(counts.begin(), counts.end(), 0);
#pragma omp parallel num_threads(threads)
      {
        const int t = omp_get_thread_num();
        const std::size_t begin = n * t / threads, end = n * (t + 1) / threads;
        std::size_t* local = &counts[static_cast<std::size_t>(t) * 256];
        for (std::size_t i = begin; i < end; ++i) ++local[(src_k[i] >> shift) & 0xffu];
#pragma omp barrier
#pragma omp single
        {
          std::size_t offset = 0;
          for (int d = 0; d < 256; ++d)
            for (int c = 0; c < threads; ++c) {
              std::size_t& slot = counts[static_cast<std::size_t>(c) * 256 + d];
              const std::size_t here = slot;
              slot = offset;
              offset += here;
            }
        }
        for (std::size_t i = begin; i < end; ++i) {
          const std::size_t at = local[(src_k[i] >> shift) & 0xffu]++;
          dst_k[at] = src_k[i];
          dst_v[at] = src_v[i];
        }
      }
      std::swap(src_k, dst_k);
      std::swap(src_v, dst_v);
    }
    if (src_k != keys) {
      copy(keys, src_k, n);
      copy(values, src_v, n);
    }
  }

  // out[i] = sum of in[0..i). out may alias in.
  template <class T>
  void exclusive_scan(const T* in, T* out, std::size_t n) {
    T running{};
    for (std::size_t i = 0; i < n; ++i) {
      const T v = in[i];
      out[i] = running;
      running = running + v;
    }
  }

  // *out = op(init, in[0], ..., in[n-1]) in a fixed order, so results repeat
  // bitwise. `out` is backend memory, so device backends need not synchronize.
  template <class T, class Op>
  void reduce(const T* in, std::size_t n, T init, Op op, T* out) {
    const int chunks = 64;
    T partial[chunks];
    const std::int64_t count = static_cast<std::int64_t>(n);
#pragma omp parallel for schedule(static) if (count > 16384)
    for (int c = 0; c < chunks; ++c) {
      T acc = init;
      const std::int64_t begin = count * c / chunks, end = count * (c + 1) / chunks;
      for (std::int64_t i = begin; i < end; ++i) acc = op(acc, in[i]);
      partial[c] = acc;
    }
    T acc = init;
    for (int c = 0; c < chunks; ++c) acc = op(acc, partial[c]);
    *out = acc;
  }

  // out[s] = op over init and value(s, j) for j in [0, offsets[s + 1] -
  // offsets[s]), for each of `segments` segments (offsets and out in
  // backend memory; init is op's identity). `largest`, the largest
  // segment's size, shapes a device's launch.
  template <class T, class F, class Op>
  void reduce_segments(const int* offsets, int segments, int largest, const F& value, T init, Op op, T* out) {
    (void)largest;
#pragma omp parallel for schedule(dynamic, 1) if (segments > 1)
    for (int s = 0; s < segments; ++s) {
      T acc = init;
      const int n = offsets[s + 1] - offsets[s];
      for (int j = 0; j < n; ++j) acc = op(acc, value(s, j));
      out[s] = acc;
    }
  }

  // Reads one value of backend memory back to the host.
  template <class T>
  T read(const T* src) {
    return *src;
  }
  template <class T>
  void write(T* dst, const T& value) {
    *dst = value;
  }

  void synchronize() {}

  // Two independent parts of the work (the CUDA backend runs them on two
  // streams at once): here one after the other, side first.
  template <class Side, class Main>
  void fork_join(Side&& side, Main&& main) {
    side();
    main();
  }

  // The CPU runs a fixed sequence of work directly (the CUDA backend captures
  // it into a graph).
  struct Graph {};
  template <class Enqueue>
  void replay(Graph&, Enqueue&& enqueue) {
    enqueue();
  }

  // Stage timing: record(e) marks a point in the work queue.
  struct Event {
    std::chrono::steady_clock::time_point at{};
  };
  void record(Event& e) { e.at = std::chrono::steady_clock::now(); }
  double elapsed_ms(const Event& a, const Event& b) {
    return std::chrono::duration<double, std::milli>(b.at - a.at).count();
  }

 private:
  std::vector<std::uint32_t>& scratch_keys_of(std::uint32_t*) { return scratch_keys_; }
  std::vector<std::uint64_t>& scratch_keys_of(std::uint64_t*) { return scratch_keys64_; }
  std::vector<std::uint32_t> scratch_keys_, scratch_values_;
  std::vector<std::uint64_t> scratch_keys64_;
};

}  // namespace tryon
