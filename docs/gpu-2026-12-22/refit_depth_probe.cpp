// The refit's walk on a body's LBVH (CPU build): for each leaf, the levels
// above it whose node lies in one chunk (block scope) and those that do
// not (device scope), for fixed windows of C leaves ("chunk") and for the
// largest subtrees of at most C leaves ("treelet", what RefitBoxes uses).
//   g++ -O2 -std=c++17 -fopenmp -Iinclude -Ibackends/cpu/include \
//       docs/gpu-2026-12-22/refit_depth_probe.cpp -o depth -ltinyobjloader
//   ./depth build/data/rumba/shell0.obj
#include <cstdio>
#include <vector>
#include <algorithm>
#include "tryon/backends/cpu.hpp"
#include "tryon/bvh/lbvh.hpp"
#include "tryon/io/obj.hpp"
using namespace tryon;
int main(int argc, char** argv) {
  TriMesh m = io::read_obj(argv[1]);
  std::vector<Aabb> boxes;
  for (const Tri& t : m.triangles) boxes.push_back(triangle_aabb(m.vertices[t.a], m.vertices[t.b], m.vertices[t.c]));
  CpuBackend be;
  Lbvh<CpuBackend> tree(be);
  const int n = boxes.size();
  tree.build(boxes.data(), n);
  auto left = tree.left().to_host(), right = tree.right().to_host(), parent = tree.parent().to_host();
  // ranges by recursion from the root
  std::vector<int> lo(2 * n - 1), hi(2 * n - 1);
  const int leaf0 = n - 1;
  std::vector<int> order; std::vector<int> st{0};
  while (!st.empty()) { int v = st.back(); st.pop_back(); order.push_back(v); if (v < leaf0) { st.push_back(left[v]); st.push_back(right[v]); } }
  for (int k = order.size() - 1; k >= 0; --k) { int v = order[k]; if (v >= leaf0) lo[v] = hi[v] = v - leaf0; else { lo[v] = lo[left[v]]; hi[v] = hi[right[v]]; } }
  std::printf("n %d depth %d\n", n, tree.status().depth);
  for (int mode : {0, 1}) for (int C : {256, 512, 1024}) {
    int max_depth = 0, max_global = 0, max_local = 0;
    double sum_global = 0;
    for (int i = 0; i < n; ++i) {
      int node = leaf0 + i, depth = 0, global = 0, local = 0;
      for (int p = parent[node]; p >= 0; p = parent[p]) {
        ++depth;
        const bool in = mode ? hi[p] - lo[p] + 1 <= C : lo[p] / C == hi[p] / C;
        if (in) ++local; else ++global;
      }
      max_depth = std::max(max_depth, depth); max_global = std::max(max_global, global); max_local = std::max(max_local, local);
      sum_global += global;
    }
    std::printf("%s %d: deepest path %d, most device-scope steps %d (mean %.1f), most block-scope %d\n", mode ? "treelet" : "chunk", C, max_depth, max_global, sum_global / n, max_local);
  }
}
