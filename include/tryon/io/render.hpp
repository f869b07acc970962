// Off-screen previews: meshes rendered with OSMesa (Mesa's software OpenGL,
// no display or GPU needed) and written as PNG through stb_image_write.
#pragma once

#include <GL/gl.h>
#include <GL/osmesa.h>
#include <stb_image_write.h>

#include <algorithm>
#include <cfloat>
#include <string>
#include <vector>

#include "tryon/error.hpp"
#include "tryon/geometry.hpp"
#include "tryon/procedural.hpp"

namespace tryon::io {

struct ColouredMesh {
  const std::vector<Vec3>* vertices;
  const std::vector<Tri>* triangles;
  float r, g, b;
};

// Renders the meshes from the front (looking down -z, y up), framed to their
// bounding box, on white, with one directional light, and writes a PNG.
inline void render_png(const std::string& path, int width, int height, const std::vector<ColouredMesh>& meshes) {
  if (width <= 0 || height <= 0) throw InputError(path + ": image size must be positive");
  OSMesaContext ctx = OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 0, nullptr);
  if (!ctx) throw Error(path + ": could not create an OSMesa context");
  std::vector<unsigned char> pixels(static_cast<std::size_t>(width) * height * 4);
  if (!OSMesaMakeCurrent(ctx, pixels.data(), GL_UNSIGNED_BYTE, width, height)) {
    OSMesaDestroyContext(ctx);
    throw Error(path + ": could not bind the OSMesa buffer");
  }
  Aabb box = empty_aabb();
  for (const ColouredMesh& m : meshes)
    for (const Vec3& v : *m.vertices) box = merge(box, v);
  const Vec3 c = centroid(box), e = box.hi - box.lo;
  const float aspect = static_cast<float>(width) / height;
  float half_h = 0.55f * std::max(e.y, e.x / aspect);
  if (!(half_h > 0.f)) half_h = 1.f;
  glViewport(0, 0, width, height);
  glClearColor(1.f, 1.f, 1.f, 1.f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glMatrixMode(GL_PROJECTION);
  glLoadIdentity();
  glOrtho(c.x - half_h * aspect, c.x + half_h * aspect, c.y - half_h, c.y + half_h, -(box.hi.z + 1.f), -(box.lo.z - 1.f));
  glMatrixMode(GL_MODELVIEW);
  glLoadIdentity();
  glEnable(GL_DEPTH_TEST);
  glEnable(GL_LIGHTING);
  glEnable(GL_LIGHT0);
  glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, GL_TRUE);  // cloth is seen from both sides
  const GLfloat light_dir[4] = {0.3f, 0.5f, 1.f, 0.f}, ambient[4] = {0.35f, 0.35f, 0.35f, 1.f};
  glLightfv(GL_LIGHT0, GL_POSITION, light_dir);
  glLightModelfv(GL_LIGHT_MODEL_AMBIENT, ambient);
  glEnable(GL_COLOR_MATERIAL);
  glColorMaterial(GL_FRONT_AND_BACK, GL_AMBIENT_AND_DIFFUSE);
  for (const ColouredMesh& m : meshes) {
    glColor3f(m.r, m.g, m.b);
    glBegin(GL_TRIANGLES);
    for (const Tri& t : *m.triangles) {
      const Vec3 a = (*m.vertices)[t.a], b = (*m.vertices)[t.b], d = (*m.vertices)[t.c];
      const Vec3 n = triangle_normal(a, b, d);
      glNormal3f(n.x, n.y, n.z);
      glVertex3f(a.x, a.y, a.z);
      glVertex3f(b.x, b.y, b.z);
      glVertex3f(d.x, d.y, d.z);
    }
    glEnd();
  }
  glFinish();
  const bool gl_ok = glGetError() == GL_NO_ERROR;
  OSMesaDestroyContext(ctx);
  if (!gl_ok) throw Error(path + ": OpenGL reported an error while rendering");
  // OpenGL's rows start at the bottom; PNG's at the top.
  const int stride = width * 4;
  std::vector<unsigned char> flipped(pixels.size());
  for (int y = 0; y < height; ++y)
    std::copy_n(&pixels[static_cast<std::size_t>(height - 1 - y) * stride], stride, &flipped[static_cast<std::size_t>(y) * stride]);
  if (!stbi_write_png(path.c_str(), width, height, 4, flipped.data(), stride))
    throw Error(path + ": cannot write the PNG file");
}

}  // namespace tryon::io
