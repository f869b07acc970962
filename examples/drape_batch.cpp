// Many garments at once: N cloth squares, each falling on its own sphere
// that bobs at its own phase, stepped as one BatchSimulator. On a GPU (the
// tryon::cuda build) a frame of the whole batch is one copy of the poses and
// one kernel launch; on the CPU the pairs run in turn.
//   example_drape_batch [pairs] [frames]
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "tryon/backends/cpu.hpp"
#include "tryon/batch.hpp"
#include "tryon/procedural.hpp"
#ifdef TRYON_HAVE_CUDA
#include "tryon/cuda.hpp"
#endif

using namespace tryon;

namespace {
MatrixX3f bobbed(const TriMesh& sphere, int pair, int frame) {
  TriMesh m = sphere;
  translate(m, {0.f, 0.02f * std::sin(0.2f * frame + 0.5f * pair), 0.f});
  return to_matrix(m.vertices);
}

template <class Batch>
int run(Batch& batch, const TriMesh& sphere, int frames, const char* where) {
  const int pairs = batch.size();
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<MatrixX3f> poses(pairs);
  for (int f = 1; f <= frames; ++f) {
    for (int k = 0; k < pairs; ++k) poses[k] = bobbed(sphere, k, f);
    batch.step(poses);
  }
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("%s: %d pairs x %d frames in %.2f s (%.0f garment-frames/s, host time, poses made on the host)\n",
              where, pairs, frames, s, pairs * frames / s);
  // Every pair wears the same garment: one copy of its tables serves them all.
  std::printf("  garment tables held: %d for %d pairs\n", batch.garment_tables(), pairs);
  // Every pair's counts of the last frame, in one reduction for the batch.
  const std::vector<FrameCounts>& counts = batch.counts();
  long contacts = 0;
  for (const FrameCounts& c : counts) contacts += c.contacts;
  std::printf("  vertices in contact after the last frame: %ld over the %d pairs\n", contacts, pairs);
  int bad = 0;
  for (int k = 0; k < pairs; ++k) {
    const QualityMetrics q = batch.measure(k);
    if (k < 3 || !q.finite)
      std::printf("  pair %d: %d feature points, %d in contact, inside %d, max strain %.1f %%, mean %.2f %%%s\n", k,
                  counts[k].feature_points, counts[k].contacts, q.inside, 100 * q.max_strain, 100 * q.mean_strain,
                  q.finite ? "" : ", NaN");
    bad += q.finite ? 0 : 1;
  }
  return bad == 0 ? 0 : 1;
}

// The CPU batch, with the accessors of tryon::cuda::BatchSimulator.
struct CpuBatch {
  BatchSimulator<CpuBackend, Verlet, Lbvh> batch;
  int size() const { return batch.size(); }
  int garment_tables() const { return batch.garment_tables(); }
  void step(const std::vector<MatrixX3f>& poses) { batch.step(poses); }
  const std::vector<FrameCounts>& counts() { return batch.counts(); }
  QualityMetrics measure(int k) { return batch[k].measure(); }
};
}  // namespace

int main(int argc, char** argv) {
  // Whole numbers only: "3x" or "x" is a usage error, not 3 or 0.
  const auto count = [&](int i, long fallback) {
    if (argc <= i) return fallback;
    char* end = nullptr;
    const long v = std::strtol(argv[i], &end, 10);
    return *end == '\0' && end != argv[i] && v >= 1 && v <= 1000000 ? v : 0L;  // in range before the int cast
  };
  const int pairs = static_cast<int>(count(1, 8)), frames = static_cast<int>(count(2, 40));
  if (argc > 3 || pairs < 1 || frames < 1) {
    std::fprintf(stderr, "usage: example_drape_batch [pairs, 1 to 10^6] [frames, 1 to 10^6]\n");
    return 2;
  }
  const TriMesh sphere = make_sphere({0, 0, 0}, 0.3f, 48, 24);
  const TriMesh cloth = make_grid(60, 60, 1.0f, 1.0f, 0.35f);
  Garment garment;
  garment.positions = to_matrix(cloth.vertices);
  garment.triangles = to_matrix(cloth.triangles);
  const Body body{to_matrix(sphere.vertices), to_matrix(sphere.triangles)};
  const std::vector<Garment> garments(pairs, garment);
  const std::vector<Body> bodies(pairs, body);
  try {
#ifdef TRYON_HAVE_CUDA
    std::string why;
    if (cuda::available(&why)) {
      cuda::BatchSimulator<Verlet> gpu(garments, bodies, SimParams{});
      return run(gpu, sphere, frames, gpu.fused() ? "GPU, fused" : "GPU, pair by pair");
    }
    std::printf("no CUDA device (%s): the CPU backend runs the batch\n", why.c_str());
#endif
    CpuBatch cpu{BatchSimulator<CpuBackend, Verlet, Lbvh>(garments, bodies, SimParams{})};
    return run(cpu, sphere, frames, "CPU");
  } catch (const Error& e) {
    std::fprintf(stderr, "example_drape_batch: %s\n", e.what());
    return 1;
  }
}
