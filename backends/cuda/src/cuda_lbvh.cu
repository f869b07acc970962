// The LBVH with the CUDA backend, behind the handle of tryon/cuda.hpp.
#include <algorithm>
#include <vector>

#include "tryon/backends/cuda.cuh"
#include "tryon/bvh/batch_queries.hpp"
#include "tryon/cuda.hpp"

namespace tryon {
namespace cuda {

bool available(std::string* reason) { return cuda_detail::probe_device(reason); }

std::size_t memory_in_use() { return cuda_detail::memory_account().in_use.load(); }
void set_memory_limit(std::size_t bytes) { cuda_detail::memory_account().limit = bytes; }
void set_threads_per_block(int threads) {
  if (threads != 0 && (threads < 32 || threads > 1024 || threads % 32 != 0))
    throw InputError("tryon::cuda::set_threads_per_block: " + std::to_string(threads) +
                     " is not 0 (automatic) or a multiple of 32 from 32 to 1024");
  cuda_detail::threads_per_block_setting() = threads;
}
int threads_per_block() { return cuda_detail::threads_per_block_setting().load(); }
void set_query_lanes(int lanes) {
  if (lanes != 0 && lanes != 1 && lanes != 4 && lanes != 8 && lanes != 16 && lanes != 32)
    throw InputError("tryon::cuda::set_query_lanes: " + std::to_string(lanes) +
                     " is not 0 (automatic), 1, 4, 8, 16 or 32");
  cuda_detail::query_lanes_setting() = lanes;
}
int query_lanes() { return cuda_detail::query_lanes_setting().load(); }

std::string device_name() {
  cuda_detail::require_device();
  int device = 0;
  TRYON_CUDA_CHECK(cudaGetDevice(&device));
  cudaDeviceProp prop{};
  TRYON_CUDA_CHECK(cudaGetDeviceProperties(&prop, device));
  return prop.name;
}

struct Lbvh::Impl {
  CudaBackend backend;
  tryon::Lbvh<CudaBackend> tree{backend};
  CudaBackend::Buffer<Aabb> boxes;

  template <class F>
  double median_ms(int repeats, F run) {
    run();  // warm-up
    std::vector<double> times;
    CudaBackend::Event a, b;
    for (int r = 0; r < std::max(1, repeats); ++r) {
      backend.record(a);
      run();
      backend.record(b);
      times.push_back(backend.elapsed_ms(a, b));
    }
    std::sort(times.begin(), times.end());
    return times[times.size() / 2];
  }
};

Lbvh::Lbvh() : impl_(new Impl) {}
Lbvh::~Lbvh() = default;

void Lbvh::build(const std::vector<Aabb>& boxes) {
  impl_->boxes.upload(boxes);
  impl_->tree.build(impl_->boxes.data(), static_cast<int>(boxes.size()));
}
void Lbvh::refit(const std::vector<Aabb>& boxes) {
  impl_->boxes.upload(boxes);
  impl_->tree.refit(impl_->boxes.data(), static_cast<int>(boxes.size()));
}

LbvhSnapshot Lbvh::snapshot() const {
  LbvhSnapshot s;
  const auto& t = impl_->tree;
  s.status = impl_->tree.size() ? const_cast<tryon::Lbvh<CudaBackend>&>(t).status() : BvhStatus{};
  if (t.size() == 0) return s;
  s.codes = t.codes().to_host();
  s.leaf_prim = t.leaf_prim().to_host();
  s.parent = t.parent().to_host();
  s.boxes = t.boxes().to_host();
  if (t.size() > 1) {
    s.left = t.left().to_host();
    s.right = t.right().to_host();
    s.nodes = t.nodes().to_host();
  }
  return s;
}

std::vector<Nearest> Lbvh::nearest_triangles(const std::vector<Vec3>& vertices, const std::vector<Tri>& triangles,
                                             const std::vector<Vec3>& points, float radius) const {
  CudaBackend::Buffer<Vec3> v, p;
  CudaBackend::Buffer<Tri> t;
  CudaBackend::Buffer<Nearest> out(points.size());
  v.upload(vertices);
  t.upload(triangles);
  p.upload(points);
  const float r2 = radius < FLT_MAX ? radius * radius : FLT_MAX;
  impl_->backend.for_each_lanes(points.size(), NearestTriangleQueries<LbvhView>{impl_->tree.view(), v.data(), t.data(),
                                                                          p.data(), r2, out.data()});
  return out.to_host();
}

void Lbvh::overlaps(const std::vector<Aabb>& queries, int capacity, std::vector<int>& counts,
                    std::vector<int>& hits) const {
  CudaBackend::Buffer<Aabb> q;
  CudaBackend::Buffer<int> c(queries.size()), h(queries.size() * static_cast<std::size_t>(capacity));
  q.upload(queries);
  impl_->backend.for_each(queries.size(),
                          OverlapQueries<LbvhView>{impl_->tree.view(), q.data(), capacity, c.data(), h.data()});
  counts = c.to_host();
  hits = h.to_host();
}

double Lbvh::time_build_ms(int repeats) {
  const int n = static_cast<int>(impl_->boxes.size());
  return impl_->median_ms(repeats, [&] { impl_->tree.build(impl_->boxes.data(), n, false); });
}
double Lbvh::time_refit_ms(int repeats) {
  const int n = static_cast<int>(impl_->boxes.size());
  return impl_->median_ms(repeats, [&] { impl_->tree.refit(impl_->boxes.data(), n, false); });
}
double Lbvh::time_nearest_ms(const std::vector<Vec3>& vertices, const std::vector<Tri>& triangles,
                             const std::vector<Vec3>& points, float radius, int repeats) {
  CudaBackend::Buffer<Vec3> v, p;
  CudaBackend::Buffer<Tri> t;
  CudaBackend::Buffer<Nearest> out(points.size());
  v.upload(vertices);
  t.upload(triangles);
  p.upload(points);
  const float r2 = radius < FLT_MAX ? radius * radius : FLT_MAX;
  const NearestTriangleQueries<LbvhView> op{impl_->tree.view(), v.data(), t.data(), p.data(), r2, out.data()};
  return impl_->median_ms(repeats, [&] { impl_->backend.for_each_lanes(points.size(), op); });
}

}  // namespace cuda
}  // namespace tryon
