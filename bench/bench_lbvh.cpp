// LBVH build, refit and nearest-triangle queries on the CPU backend, with
// Embree's Morton builder timed side by side in the same process.
#include <benchmark/benchmark.h>

#include "bench_common.hpp"
#include "tryon/backends/cpu.hpp"
#include "tryon/bvh/lbvh.hpp"

#ifdef TRYON_BENCH_EMBREE
#include <embree3/rtcore.h>
#endif

using namespace tryon;
using namespace bvh_cases;

static void BM_CpuLbvhBuild(benchmark::State& state) {
  const Soup s = make_soup(static_cast<int>(state.range(0)), Layout::random, 1);
  const std::vector<Aabb> boxes = s.boxes();
  CpuBackend be;
  Lbvh<CpuBackend> tree(be);
  for (auto _ : state) {
    tree.build(boxes.data(), static_cast<int>(boxes.size()), false);
    benchmark::DoNotOptimize(tree.view().boxes);
  }
}
BENCHMARK(BM_CpuLbvhBuild)->Arg(1000)->Arg(10000)->Arg(100000)->Arg(1000000)->Unit(benchmark::kMillisecond)->UseRealTime();

static void BM_CpuLbvhRefit(benchmark::State& state) {
  const Soup s = make_soup(static_cast<int>(state.range(0)), Layout::random, 1);
  const std::vector<Aabb> boxes = s.boxes();
  CpuBackend be;
  Lbvh<CpuBackend> tree(be);
  tree.build(boxes.data(), static_cast<int>(boxes.size()));
  for (auto _ : state) {
    tree.refit(boxes.data(), static_cast<int>(boxes.size()), false);
    benchmark::DoNotOptimize(tree.view().boxes);
  }
}
BENCHMARK(BM_CpuLbvhRefit)->Arg(1000)->Arg(10000)->Arg(100000)->Arg(1000000)->Unit(benchmark::kMillisecond)->UseRealTime();

// Nearest triangle of Q points among T triangles: range(0) = Q, range(1) = T.
static void BM_CpuNearest(benchmark::State& state) {
  const Soup s = make_soup(static_cast<int>(state.range(1)), Layout::random, 2);
  const std::vector<Aabb> boxes = s.boxes();
  const std::vector<Vec3> pts = random_points(static_cast<int>(state.range(0)), 3);
  CpuBackend be;
  Lbvh<CpuBackend> tree(be);
  tree.build(boxes.data(), static_cast<int>(boxes.size()));
  std::vector<Nearest> out(pts.size());
  const NearestTriangleQueries<LbvhView> op{tree.view(), s.verts.data(), s.tris.data(), pts.data(), 0.05f * 0.05f,
                                            out.data()};
  for (auto _ : state) {
    be.for_each(pts.size(), op);
    benchmark::DoNotOptimize(out.data());
  }
}
BENCHMARK(BM_CpuNearest)->Args({7000, 10000})->Args({7000, 100000})->Args({100000, 10000})->Args({100000, 100000})
    ->Unit(benchmark::kMillisecond)->UseRealTime();

#ifdef TRYON_BENCH_EMBREE
// Embree 3's Morton builder (RTC_BUILD_QUALITY_LOW) on the same boxes.
namespace {
struct EmbreeNode {
  void* child[2];
  RTCBounds bounds[2];
};
void* create_node(RTCThreadLocalAllocator alloc, unsigned int, void*) {
  return new (rtcThreadLocalAlloc(alloc, sizeof(EmbreeNode), 16)) EmbreeNode{};
}
void set_children(void* node, void** children, unsigned int count, void*) {
  for (unsigned i = 0; i < count && i < 2; ++i) static_cast<EmbreeNode*>(node)->child[i] = children[i];
}
void set_bounds(void* node, const RTCBounds** bounds, unsigned int count, void*) {
  for (unsigned i = 0; i < count && i < 2; ++i) static_cast<EmbreeNode*>(node)->bounds[i] = *bounds[i];
}
void* create_leaf(RTCThreadLocalAllocator alloc, const RTCBuildPrimitive* prims, size_t, void*) {
  unsigned* leaf = static_cast<unsigned*>(rtcThreadLocalAlloc(alloc, sizeof(unsigned), 16));
  *leaf = prims[0].primID;
  return leaf;
}
}  // namespace

static void BM_EmbreeMortonBuild(benchmark::State& state) {
  const Soup s = make_soup(static_cast<int>(state.range(0)), Layout::random, 1);
  const std::vector<Aabb> boxes = s.boxes();
  RTCDevice device = rtcNewDevice("threads=2");
  RTCBVH bvh = rtcNewBVH(device);
  std::vector<RTCBuildPrimitive> prims(boxes.size());
  for (auto _ : state) {
    state.PauseTiming();  // Embree consumes the primitive array; refill it untimed
    for (std::size_t i = 0; i < boxes.size(); ++i)
      prims[i] = {boxes[i].lo.x, boxes[i].lo.y, boxes[i].lo.z, 0u, boxes[i].hi.x, boxes[i].hi.y, boxes[i].hi.z,
                  static_cast<unsigned>(i)};
    state.ResumeTiming();
    RTCBuildArguments args = rtcDefaultBuildArguments();
    args.buildQuality = RTC_BUILD_QUALITY_LOW;
    args.maxBranchingFactor = 2;
    args.maxLeafSize = 1;
    args.bvh = bvh;
    args.primitives = prims.data();
    args.primitiveCount = prims.size();
    args.primitiveArrayCapacity = prims.size();
    args.createNode = create_node;
    args.setNodeChildren = set_children;
    args.setNodeBounds = set_bounds;
    args.createLeaf = create_leaf;
    benchmark::DoNotOptimize(rtcBuildBVH(&args));
  }
  rtcReleaseBVH(bvh);
  rtcReleaseDevice(device);
}
BENCHMARK(BM_EmbreeMortonBuild)->Arg(1000)->Arg(10000)->Arg(100000)->Arg(1000000)->Unit(benchmark::kMillisecond)->UseRealTime();
#endif

BENCHMARK_MAIN();
