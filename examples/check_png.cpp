// Checks a preview from tryon-drape: usage check_png FILE.png WIDTH HEIGHT.
// The size must match, and the red garment and the blue body must each cover
// at least 1 % of the image. Exits 1 otherwise.
#include <stb_image.h>

#include <cstdio>
#include <cstdlib>

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: check_png FILE.png WIDTH HEIGHT\n");
    return 2;
  }
  int w = 0, h = 0, channels = 0;
  unsigned char* p = stbi_load(argv[1], &w, &h, &channels, 3);
  if (!p) {
    std::fprintf(stderr, "check_png: %s: cannot read\n", argv[1]);
    return 1;
  }
  long cloth = 0, body = 0;
  for (long i = 0; i < static_cast<long>(w) * h; ++i) {
    const int r = p[3 * i], g = p[3 * i + 1], b = p[3 * i + 2];
    if (r > g + 40 && r > b + 40) ++cloth;              // red, whatever the shading
    else if (b > r + 15 && b > g && r < 240) ++body;    // blue-grey
  }
  stbi_image_free(p);
  const long total = static_cast<long>(w) * h;
  const bool ok = w == std::atoi(argv[2]) && h == std::atoi(argv[3]) && cloth > total / 100 && body > total / 100;
  std::printf("check_png: %s: %dx%d, garment %.1f %%, body %.1f %%: %s\n", argv[1], w, h, 100.0 * cloth / total,
              100.0 * body / total, ok ? "as expected" : "MISMATCH");
  return ok ? 0 : 1;
}
