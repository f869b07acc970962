// tryon-drape: drape a garment (OBJ) on a body sequence (a folder of OBJ
// frames with fixed topology), write the cloth per frame as OBJ and report
// per-stage times and quality.
#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <type_traits>

#include "io/gltf_io.hpp"
#include "io/obj_io.hpp"
#ifdef TRYON_HAVE_OSMESA
#include "io/render.hpp"
#endif
#include "tryon/attach.hpp"
#include "tryon/backends/cpu.hpp"
#include "tryon/simulator.hpp"
#ifdef TRYON_HAVE_CUDA
#include "tryon/cuda.hpp"
#endif

using namespace tryon;

namespace {

struct Options {
  std::string body_sequence, garment, out = "out", backend = "auto", integrator = "verlet", material = "cotton";
  std::string metrics_csv, stitches, gltf;
  std::vector<int> png_frames;
  int png_width = 640, png_height = 800;
  std::vector<float> garment_offset{0.f, 0.f, 0.f};
  int garment_vertices = 0, frames = 0, iterations = 25;
  float fps = 25.f, thickness = 0.004f, weld = 0.0002f, attach_within = 0.f, attach_above = -1e30f;
  // Quality checks (negative: not checked); --require-quality sets the bar.
  int check_inside = -1;
  float check_mean_strain = -1.f, check_max_strain = -1.f, check_seam_gap = -1.f, check_depth = -1.f;
  bool write_body = false, require_quality = false, resolve_initial = false, no_feature_points = false;
};

struct Totals {
  int frames = 0, worst_inside = 0;
  double dbvh = 0, fp = 0, sbvh = 0, iter = 0, total = 0, wall = 0;
  double max_depth = 0, mean_depth_max = 0, max_strain = 0, mean_strain_max = 0, seam_gap = 0, max_speed = 0;
  long feature_points = 0;
  bool finite = true, in_bounds = true;
};

template <class Sim>
Totals run(Sim& sim, const Options& o, const std::vector<std::string>& frames, const TriMesh& garment,
           const TriMesh& body0) {
  Totals t;
  // The animation for --gltf: frame 0 is the start, as given.
  std::vector<io::AnimatedMesh> animation;
  if (!o.gltf.empty())
    animation = {{"cloth", garment.triangles, {garment.vertices}}, {"body", body0.triangles, {body0.vertices}}};
  std::ofstream csv;
  if (!o.metrics_csv.empty()) {
    csv.open(o.metrics_csv);
    if (!csv) throw Error(o.metrics_csv + ": cannot write");
    csv << "frame,total_ms,dbvh_ms,feature_points_ms,sbvh_ms,iterations_ms,feature_points,contacts,inside,max_depth_m,"
           "mean_depth_m,max_strain,mean_strain,max_seam_gap_m,max_speed_m_s,finite\n";
  }
  Aabb bounds = empty_aabb();
  const int count = static_cast<int>(frames.size());
  for (int k = 1; k < count; ++k) {
    const TriMesh body = io::read_obj(frames[k]);
    if (body.vertices.size() != body0.vertices.size() || body.triangles.size() != body0.triangles.size())
      throw InputError(frames[k] + ": the body has " + std::to_string(body.vertices.size()) + " vertices and " +
                       std::to_string(body.triangles.size()) + " triangles, frame 0 has " +
                       std::to_string(body0.vertices.size()) + " and " + std::to_string(body0.triangles.size()));
    bounds = empty_aabb();
    for (const Vec3& v : body.vertices) bounds = merge(bounds, v);
    const auto w0 = std::chrono::steady_clock::now();
    sim.step(to_matrix(body.vertices));
    const FrameStats s = sim.stats();  // synchronizes
    t.wall += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - w0).count();
    const QualityMetrics q = sim.measure();
    ++t.frames;
    t.dbvh += s.dbvh_ms;
    t.fp += s.feature_points_ms;
    t.sbvh += s.sbvh_ms;
    t.iter += s.iterations_ms;
    t.total += s.total_ms;
    t.feature_points += s.feature_points;
    t.worst_inside = std::max(t.worst_inside, q.inside);
    t.max_depth = std::max(t.max_depth, q.max_depth);
    t.mean_depth_max = std::max(t.mean_depth_max, q.mean_depth);
    t.max_strain = std::max(t.max_strain, q.max_strain);
    t.mean_strain_max = std::max(t.mean_strain_max, q.mean_strain);
    t.seam_gap = std::max(t.seam_gap, q.max_seam_gap);
    t.finite = t.finite && q.finite;
    t.max_speed = std::max(t.max_speed, q.max_speed);
    const MatrixX3f x = sim.positions();
    const Aabb grown = inflate(bounds, 0.5f);
    for (Eigen::Index i = 0; i < x.rows(); ++i)
      if (!contains(grown, Aabb{{x(i, 0), x(i, 1), x(i, 2)}, {x(i, 0), x(i, 1), x(i, 2)}})) t.in_bounds = false;
    if (csv)
      csv << k << ',' << s.total_ms << ',' << s.dbvh_ms << ',' << s.feature_points_ms << ',' << s.sbvh_ms << ','
          << s.iterations_ms << ',' << s.feature_points << ',' << s.contacts << ',' << q.inside << ',' << q.max_depth
          << ',' << q.mean_depth << ',' << q.max_strain << ',' << q.mean_strain << ',' << q.max_seam_gap << ','
          << q.max_speed << ',' << q.finite << '\n';
    char name[64];
    std::snprintf(name, sizeof name, "/cloth_%04d.obj", k);
    std::vector<Vec3> xv(x.rows());
    for (Eigen::Index i = 0; i < x.rows(); ++i) xv[i] = {x(i, 0), x(i, 1), x(i, 2)};
    io::write_obj(o.out + name, xv, garment.triangles);
#ifdef TRYON_HAVE_OSMESA
    if (std::find(o.png_frames.begin(), o.png_frames.end(), k) != o.png_frames.end()) {
      std::snprintf(name, sizeof name, "/frame_%04d.png", k);
      io::render_png(o.out + name, o.png_width, o.png_width * 5 / 4,
                     {{&body.vertices, &body.triangles, 0.55f, 0.65f, 0.85f},
                      {&xv, &garment.triangles, 0.85f, 0.25f, 0.2f}});
    }
#endif
    if (!animation.empty()) {
      animation[0].frames.push_back(xv);
      animation[1].frames.push_back(body.vertices);
    }
    if (o.write_body) {
      std::snprintf(name, sizeof name, "/body_%04d.obj", k);
      io::write_obj(o.out + name, body.vertices, body.triangles);
    }
    const int bar = 30, filled = bar * k / (count - 1);
    std::fprintf(stderr, "\r[%.*s%*s] frame %d/%d  %.1f simulated frames/s  inside %d ", filled,
                 "##############################", bar - filled, "", k, count - 1, 1000.0 * t.frames / t.wall, q.inside);
  }
  std::fprintf(stderr, "\n");
  if (!animation.empty()) io::write_gltf_animation(o.gltf, animation, o.fps);
  return t;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  CLI::App app{"Drape a garment on an animated body with tryon"};
  app.add_option("--body-sequence", o.body_sequence, "Folder of body frames NAME<k>.obj (fixed topology)")->required();
  app.add_option("--garment", o.garment, "Garment OBJ, draped on frame 0")->required();
  app.add_option("--garment-vertices", o.garment_vertices,
                 "Keep only the first N vertices of the garment file (the rest is another mesh)");
  app.add_option("--garment-offset", o.garment_offset, "Translation x,y,z applied to the garment")->delimiter(',')->expected(3);
  app.add_option("--stitches", o.stitches, "OBJ with `stitch a b c ratio` lines (0-based) that sew the panels");
  app.add_option("--attach-within", o.attach_within,
                 "Attach garment vertices closer than this (m) to the body at frame 0 (0: none)");
  app.add_option("--attach-above", o.attach_above, "Only attach vertices at least this high (y, m)");
  app.add_option("--weld", o.weld, "Merge garment vertices closer than this (m); 0 keeps panels apart");
  app.add_option("--frames", o.frames, "Number of body frames to use (0: all)");
  app.add_option("--fps", o.fps, "Body frame rate");
  app.add_option("--iterations", o.iterations, "Iterations per frame");
  app.add_option("--thickness", o.thickness, "Cloth-body distance kept (m)");
  app.add_option("--material", o.material, "cotton, silk or denim");
  app.add_option("--integrator", o.integrator, "verlet or xpbd")->check(CLI::IsMember({"verlet", "xpbd"}));
  app.add_option("--backend", o.backend, "cpu, cuda or auto (cuda where a GPU is usable)")
      ->check(CLI::IsMember({"cpu", "cuda", "auto"}));
  app.add_option("--out", o.out, "Output folder");
  app.add_option("--gltf", o.gltf, "Write the cloth and body animation to this binary glTF (.glb) file");
  app.add_option("--png-frames", o.png_frames, "Render these frames to OUT/frame_NNNN.png (comma-separated)")
      ->delimiter(',');
  app.add_option("--png-size", o.png_width, "Width of the PNG previews (the height is 1.25 times it)");
  app.add_option("--metrics-csv", o.metrics_csv, "Write per-frame times and quality to this CSV file");
  app.add_flag("--write-body", o.write_body, "Also write the body per frame");
  app.add_flag("--resolve-initial", o.resolve_initial, "Push garment vertices that start inside the body out");
  app.add_flag("--no-feature-points", o.no_feature_points, "Switch the feature points off (to measure their effect)");
  app.add_flag("--require-quality", o.require_quality,
               "Exit with 1 unless: 0 vertices inside at every frame, max depth <= thickness/2, mean strain <= 2 %, "
               "max strain <= 10 %, stitch gap <= 2 x thickness; always checked: no NaN, no vertex faster than "
               "50 m/s, cloth within the body's box grown by 0.5 m");
  app.add_option("--check-inside", o.check_inside, "Fail if more vertices than this are inside at any frame");
  app.add_option("--check-depth", o.check_depth, "Fail if the penetration exceeds this (m)");
  app.add_option("--check-mean-strain", o.check_mean_strain, "Fail if a frame's mean edge strain exceeds this");
  app.add_option("--check-max-strain", o.check_max_strain, "Fail if any edge strain exceeds this");
  app.add_option("--check-seam-gap", o.check_seam_gap, "Fail if a stitch opens wider than this (m)");
  CLI11_PARSE(app, argc, argv);
  if (o.require_quality) {
    o.check_inside = 0;
    o.check_depth = 0.5f * o.thickness;
    o.check_mean_strain = 0.02f;
    o.check_max_strain = 0.10f;
    o.check_seam_gap = 2.f * o.thickness;
  }
  try {
#ifndef TRYON_HAVE_OSMESA
    if (!o.png_frames.empty()) throw Error("tryon-drape was built without PNG previews (OSMesa and stb not found)");
#endif
    std::vector<std::string> frames = io::sequence_files(o.body_sequence);
    if (o.frames > 0 && o.frames < static_cast<int>(frames.size())) frames.resize(o.frames);
    if (frames.size() < 2) throw InputError(o.body_sequence + ": need at least two frames");
    const TriMesh body0 = io::read_obj(frames[0]);
    TriMesh garment = io::read_obj(o.garment);
    if (o.garment_vertices > 0) garment = io::take_vertices(garment, o.garment_vertices);
    std::vector<Stitch> stitches;
    if (!o.stitches.empty()) {
      if (o.weld > 0.f) throw InputError("--stitches and --weld renumber differently: give --weld 0 with --stitches");
      stitches = io::read_stitches(o.stitches, static_cast<int>(garment.vertices.size()));
    }
    const int merged = io::weld(garment, o.weld);
    translate(garment, {o.garment_offset[0], o.garment_offset[1], o.garment_offset[2]});
    std::filesystem::create_directories(o.out);

    SimParams p;
    p.frame_dt = 1.f / o.fps;
    p.iterations = o.iterations;
    p.thickness = o.thickness;
    p.collision_radius = std::max(p.collision_radius, o.thickness);
    p.material = Material::by_name(o.material);
    p.resolve_initial_penetration = o.resolve_initial;
    p.feature_points = !o.no_feature_points;
    Garment g{to_matrix(garment.vertices), to_matrix(garment.triangles), {}, stitches, {}, {}};
    const Body b{to_matrix(body0.vertices), to_matrix(body0.triangles)};
    if (o.attach_within > 0.f)
      g.attachments = bind_to_body(g.positions, vertices_near_body(g.positions, b, o.attach_within, o.attach_above), b);

    std::string backend = o.backend;
#ifdef TRYON_HAVE_CUDA
    std::string why;
    if (backend == "auto") backend = cuda::available(&why) ? "cuda" : "cpu";
#else
    if (backend == "cuda") throw BackendError("tryon-drape was built without the CUDA backend");
    if (backend == "auto") backend = "cpu";
#endif
    std::string device = "CPU (OpenMP)";
    std::printf("tryon-drape: garment %zu vertices, %zu triangles (%d welded); body %zu vertices, %zu triangles; "
                "%zu stitches, %zu attached; %zu frames; backend %s, %s, %d iterations\n",
                garment.vertices.size(), garment.triangles.size(), merged, body0.vertices.size(),
                body0.triangles.size(), stitches.size(), g.attachments.size(), frames.size(), backend.c_str(), o.integrator.c_str(), o.iterations);
    Totals t;
    // Builds the simulator of the chosen policies and runs the sequence.
    auto simulate = [&](auto* policies) {
      using Sim = std::remove_pointer_t<decltype(policies)>;
      Sim sim(g, b, p);
      t = run(sim, o, frames, garment, body0);
    };
    const bool xpbd = o.integrator == "xpbd";
    if (backend == "cpu") {
      if (xpbd) simulate(static_cast<Simulator<CpuBackend, Xpbd, Lbvh>*>(nullptr));
      else simulate(static_cast<Simulator<CpuBackend, Verlet, Lbvh>*>(nullptr));
    } else {
#ifdef TRYON_HAVE_CUDA
      device = cuda::device_name();
      if (xpbd) simulate(static_cast<cuda::Simulator<Xpbd, Lbvh>*>(nullptr));
      else simulate(static_cast<cuda::Simulator<Verlet, Lbvh>*>(nullptr));
#endif
    }
    const double n = std::max(1, t.frames);
    char summary[2048];
    std::snprintf(summary, sizeof summary,
                  "device                      %s\n"
                  "frames simulated            %d\n"
                  "time per frame (ms)         %.3f  (wall, step + stats: %.3f)\n"
                  "  D-BVH                     %.3f\n"
                  "  feature points            %.3f  (%.1f vertices a frame)\n"
                  "  S-BVH + contacts          %.3f\n"
                  "  iterations                %.3f\n"
                  "vertices inside (worst)     %d\n"
                  "max penetration (mm)        %.3f\n"
                  "mean penetration (mm, worst frame) %.3f\n"
                  "edge strain max (%%)         %.2f\n"
                  "edge strain mean (%%, worst frame) %.3f\n"
                  "max stitch gap (mm)         %.3f\n"
                  "fastest vertex (m/s)        %.2f\n"
                  "NaN/Inf                     %s\n"
                  "within body box + 0.5 m     %s\n",
                  device.c_str(), t.frames, t.total / n, t.wall / n, t.dbvh / n, t.fp / n, t.feature_points / n,
                  t.sbvh / n, t.iter / n, t.worst_inside, 1e3 * t.max_depth, 1e3 * t.mean_depth_max,
                  100 * t.max_strain, 100 * t.mean_strain_max, 1e3 * t.seam_gap, t.max_speed, t.finite ? "none" : "FOUND",
                  t.in_bounds ? "yes" : "NO");
    std::printf("%s", summary);
    std::ofstream(o.out + "/summary.txt") << summary;
    bool ok = t.finite && t.in_bounds;
    auto check = [&](bool failed, const char* what) {
      if (failed) std::printf("check failed: %s\n", what);
      ok = ok && !failed;
    };
    check(!t.finite, "NaN or Inf in the cloth");
    check(!t.in_bounds, "cloth left the body's box grown by 0.5 m");
    // Explosion: a vertex crossing 2 m in a frame at 25 fps. (The dancer's
    // fastest point moves about 2 m/s; single cloth vertices pinched between
    // body parts briefly reach about 30 m/s in the Rumba scene.)
    check(t.max_speed > 50.0, "a vertex moved faster than 50 m/s");
    check(o.check_inside >= 0 && t.worst_inside > o.check_inside, "vertices inside the body");
    check(o.check_depth >= 0 && t.max_depth > o.check_depth, "penetration depth");
    check(o.check_mean_strain >= 0 && t.mean_strain_max > o.check_mean_strain, "mean edge strain");
    check(o.check_max_strain >= 0 && t.max_strain > o.check_max_strain, "max edge strain");
    check(o.check_seam_gap >= 0 && t.seam_gap > o.check_seam_gap, "stitch gap");
    std::printf("checks: %s\n", ok ? "passed" : "FAILED");
    return ok ? 0 : 1;
  } catch (const tryon::Error& e) {
    std::fprintf(stderr, "tryon-drape: error: %s\n", e.what());
    return 2;
  }
}
