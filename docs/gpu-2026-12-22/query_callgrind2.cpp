// The CPU's nearest queries and point overlap queries (the feature points'
// kind) under callgrind, one build per tree (b302452 and 95fa339 from git
// archive, the branch refit-chunks); the nearest queries alone were the
// measurement of 2026-12-21 (740.1M at b302452, 765.4M at 95fa339), which
// this program gives again for 95fa339:
//   g++ -O3 -std=c++17 -fopenmp -DNDEBUG -I$T/include -I$T/backends/cpu/include -I$T/tests \
//       -o qcg query_callgrind2.cpp
//   OMP_NUM_THREADS=1 valgrind --tool=callgrind ./qcg
#include <cstdio>
#include "bvh_cases.hpp"
#include "tryon/backends/cpu.hpp"
#include "tryon/bvh/lbvh.hpp"
using namespace tryon;
using namespace bvh_cases;
struct PointHits {
  LbvhView bvh; const Vec3* pts; int* hits;
  void operator()(int i) const {
    int h = 0;
    query_point(bvh, pts[i], [&](int t) { h += t & 1; return true; });
    hits[i] = h;
  }
};
int main() {
  const Soup s = make_soup(100000, Layout::random, 2);
  const std::vector<Aabb> boxes = s.boxes();
  const std::vector<Vec3> pts = random_points(100000, 3);
  CpuBackend be;
  Lbvh<CpuBackend> tree(be);
  tree.build(boxes.data(), static_cast<int>(boxes.size()));
  std::vector<Nearest> out(pts.size());
  std::vector<int> hits(pts.size());
  const NearestTriangleQueries<LbvhView> op{tree.view(), s.verts.data(), s.tris.data(), pts.data(), 0.05f * 0.05f, out.data()};
  long sum = 0;
  for (int k = 0; k < 3; ++k) {
    be.for_each(pts.size(), op);
    for (const Nearest& n : out) sum += n.prim;
    be.for_each(pts.size(), PointHits{tree.view(), pts.data(), hits.data()});
    for (int h : hits) sum += h;
  }
  std::printf("%ld\n", sum);
}
