// The CPU nearest queries under callgrind, one build per tree (b302452 in
// .base, this tree):
//   g++ -O3 -std=c++17 -fopenmp -DNDEBUG -I$T/include -I$T/backends/cpu/include -I$T/tests \
//       -o qbench query_callgrind.cpp
//   OMP_NUM_THREADS=1 valgrind --tool=callgrind ./qbench
#include <cstdio>
#include "bvh_cases.hpp"
#include "tryon/backends/cpu.hpp"
#include "tryon/bvh/lbvh.hpp"
using namespace tryon;
using namespace bvh_cases;
int main() {
  const Soup s = make_soup(100000, Layout::random, 2);
  const std::vector<Aabb> boxes = s.boxes();
  const std::vector<Vec3> pts = random_points(100000, 3);
  CpuBackend be;
  Lbvh<CpuBackend> tree(be);
  tree.build(boxes.data(), static_cast<int>(boxes.size()));
  std::vector<Nearest> out(pts.size());
  const NearestTriangleQueries<LbvhView> op{tree.view(), s.verts.data(), s.tris.data(), pts.data(), 0.05f * 0.05f, out.data()};
  long sum = 0;
  for (int k = 0; k < 3; ++k) {
    be.for_each(pts.size(), op);
    for (const Nearest& n : out) sum += n.prim;
  }
  std::printf("%ld\n", sum);
}
