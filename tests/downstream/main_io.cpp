// A user's program: tryon::io from the installed package reads an OBJ quad.
#include <cstdio>

#include "tryon/io/mesh.hpp"

int main() {
  int split = 0;
  const tryon::TriMesh m = tryon::io::parse_obj("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n", "quad.obj", &split);
  std::printf("downstream io: %zu triangles, %d polygon split\n", m.triangles.size(), split);
  return m.triangles.size() == 2 && split == 1 ? 0 : 1;
}
