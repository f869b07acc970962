// tryon-drape: drape garments on an animated body, from a scene file
// (--scene) or from flags, and write the cloth per frame (OBJ or PLY), a glTF
// of the animation, PNG previews, per-frame metrics and a summary.
#include <CLI/CLI.hpp>

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <type_traits>

#include "tryon/attach.hpp"
#include "tryon/backends/cpu.hpp"
#include "tryon/fit.hpp"
#include "tryon/io/gltf.hpp"
#include "tryon/io/mesh.hpp"
#include "tryon/io/scene.hpp"
#include "tryon/io/scene_setup.hpp"
#ifdef TRYON_HAVE_OSMESA
#include "tryon/io/render.hpp"
#endif
#include "tryon/simulator.hpp"
#ifdef TRYON_HAVE_CUDA
#include "tryon/cuda.hpp"
#endif

#ifndef TRYON_DATA_DIR
#define TRYON_DATA_DIR "data"
#endif

using namespace tryon;
using io::BodyFrames;
using io::ClothSetup;
using io::build_cloth;

namespace {

struct Options {
  std::string scene, data_dir = TRYON_DATA_DIR, out = "out", backend = "auto", cloth_format = "obj";
  std::string metrics_csv, inside_csv, gltf;
  std::vector<int> png_frames;
  int png_width = 640, loop = 0;
  // Quality checks (negative: not checked); --require-quality sets the bar.
  int check_inside = -1;
  float check_mean_strain = -1.f, check_max_strain = -1.f, check_seam_gap = -1.f, check_depth = -1.f;
  bool write_body = false, require_quality = false, write_frames = true;
};


struct Totals {
  int frames = 0, worst_inside = 0;
  double dbvh = 0, fp = 0, sbvh = 0, iter = 0, total = 0, wall = 0;
  double max_depth = 0, mean_depth_max = 0, max_strain = 0, mean_strain_max = 0, p50_max = 0, p99_max = 0;
  double seam_gap = 0, max_speed = 0;
  long feature_points = 0;
  bool finite = true, in_bounds = true;
};

// Resident memory of this process (MB), from /proc.
double resident_mb() {
  long pages_total = 0, pages_resident = 0;
  std::ifstream statm("/proc/self/statm");
  statm >> pages_total >> pages_resident;
  return static_cast<double>(pages_resident) * static_cast<double>(sysconf(_SC_PAGESIZE)) / (1024.0 * 1024.0);
}

// Per cloth vertex: "free", "pinned" or "attached" (for --inside-csv).
std::vector<const char*> vertex_kinds(const Garment& g) {
  std::vector<const char*> kind(static_cast<std::size_t>(g.positions.rows()), "free");
  for (int v : g.pinned) kind.at(static_cast<std::size_t>(v)) = "pinned";
  for (const Attachment& a : g.attachments) kind.at(static_cast<std::size_t>(a.vertex)) = "attached";
  return kind;
}

template <class Sim>
Totals run(Sim& sim, const Options& o, const BodyFrames& body, const TriMesh& cloth, const std::vector<Vec3>& pose0,
           const std::vector<const char*>& kinds, const std::function<double()>& device_mb) {
  Totals t;
  std::vector<io::AnimatedMesh> animation;  // for --gltf; frame 0 is the start, as given
  if (!o.gltf.empty()) animation = {{"cloth", cloth.triangles, {cloth.vertices}}, {"body", body.triangles(), {pose0}}};
  std::ofstream csv;
  if (!o.metrics_csv.empty()) {
    csv.open(o.metrics_csv);
    if (!csv) throw Error(o.metrics_csv + ": cannot write");
    csv << "frame,total_ms,dbvh_ms,feature_points_ms,sbvh_ms,iterations_ms,feature_points,contacts,inside,max_depth_m,"
           "mean_depth_m,max_strain,mean_strain,strain_p50,strain_p99,max_seam_gap_m,max_speed_m_s,finite,wall_ms,"
           "rss_mb,device_mb\n";
  }
  std::ofstream inside_csv;  // one row a vertex inside the body, a frame
  if (!o.inside_csv.empty()) {
    inside_csv.open(o.inside_csv);
    if (!inside_csv) throw Error(o.inside_csv + ": cannot write");
    inside_csv << "frame,vertex,kind,depth_m,x,y,z,contact_triangle,feature_point_triangle\n";
  }
  const int count = body.count();
  for (int k = 1; k < count; ++k) {
    // Host vertices of the body: for the bounds check and the outputs. A
    // skinned body is posed on the backend from its joints alone.
    const std::vector<Vec3> bv = body.vertices(k);
    Aabb bounds = empty_aabb();
    for (const Vec3& v : bv) bounds = merge(bounds, v);
    const auto w0 = std::chrono::steady_clock::now();
    if (body.skinned())
      sim.step_skinned(body.joints(k));
    else
      sim.step(to_matrix(bv));
    const FrameStats s = sim.stats();  // synchronizes
    const double wall = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - w0).count();
    t.wall += wall;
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
    t.p50_max = std::max(t.p50_max, q.strain_p50);
    t.p99_max = std::max(t.p99_max, q.strain_p99);
    t.seam_gap = std::max(t.seam_gap, q.max_seam_gap);
    t.finite = t.finite && q.finite;
    t.max_speed = std::max(t.max_speed, q.max_speed);
    const MatrixX3f x = sim.positions();
    const Aabb grown = inflate(bounds, 0.5f);
    std::vector<Vec3> xv(x.rows());
    for (Eigen::Index i = 0; i < x.rows(); ++i) {
      xv[i] = {x(i, 0), x(i, 1), x(i, 2)};
      if (!contains(grown, Aabb{xv[i], xv[i]})) t.in_bounds = false;
    }
    if (inside_csv && q.inside > 0) {
      // The contact triangle is where the last collision pushed the vertex
      // out; -1: none within the collision radius. The feature-point
      // triangle drove it this frame (-1: none).
      const std::vector<float> depth = sim.signed_distances();
      const std::vector<int> contact = sim.contact_triangles(), driver = sim.feature_point_triangles();
      for (std::size_t i = 0; i < depth.size(); ++i)
        if (depth[i] < 0.f)
          inside_csv << k << ',' << i << ',' << kinds[i] << ',' << -depth[i] << ',' << xv[i].x << ',' << xv[i].y
                     << ',' << xv[i].z << ',' << contact[i] << ',' << driver[i] << '\n';
    }
    if (csv)
      csv << k << ',' << s.total_ms << ',' << s.dbvh_ms << ',' << s.feature_points_ms << ',' << s.sbvh_ms << ','
          << s.iterations_ms << ',' << s.feature_points << ',' << s.contacts << ',' << q.inside << ',' << q.max_depth
          << ',' << q.mean_depth << ',' << q.max_strain << ',' << q.mean_strain << ',' << q.strain_p50 << ','
          << q.strain_p99 << ',' << q.max_seam_gap << ',' << q.max_speed << ',' << q.finite << ',' << wall << ','
          << resident_mb() << ',' << device_mb() << '\n';
    char name[64];
    if (o.write_frames) {
      std::snprintf(name, sizeof name, "/cloth_%04d.%s", k, o.cloth_format.c_str());
      io::write_mesh(o.out + name, xv, cloth.triangles);
      if (o.write_body) {
        std::snprintf(name, sizeof name, "/body_%04d.%s", k, o.cloth_format.c_str());
        io::write_mesh(o.out + name, bv, body.triangles());
      }
    }
#ifdef TRYON_HAVE_OSMESA
    if (std::find(o.png_frames.begin(), o.png_frames.end(), k) != o.png_frames.end()) {
      std::snprintf(name, sizeof name, "/frame_%04d.png", k);
      io::render_png(o.out + name, o.png_width, o.png_width * 5 / 4,
                     {{&bv, &body.triangles(), 0.55f, 0.65f, 0.85f}, {&xv, &cloth.triangles, 0.85f, 0.25f, 0.2f}});
    }
#endif
    if (!animation.empty()) {
      animation[0].frames.push_back(xv);
      animation[1].frames.push_back(bv);
    }
    // A progress bar on a terminal; a line every 100 frames into a log.
    const int bar = 30, filled = bar * k / (count - 1);
    if (isatty(2) || k % 100 == 0 || k == count - 1)
      std::fprintf(stderr, "%s[%.*s%*s] frame %d/%d  %.1f frames/s  inside %d %s", isatty(2) ? "\r" : "", filled,
                   "##############################", bar - filled, "", k, count - 1, 1000.0 * t.frames / t.wall,
                   q.inside, isatty(2) ? "" : "\n");
  }
  if (isatty(2)) std::fprintf(stderr, "\n");
  if (!animation.empty()) io::write_gltf_animation(o.gltf, animation, body.fps());
  return t;
}

// A number flag's sign, with a message that says what is wanted (CLI11's own
// range checks print the whole range of the type). Text that is no number is
// left to the conversion, which reports it.
CLI::Validator sign_check(bool zero_allowed) {
  const std::string want = zero_allowed ? ">= 0" : "> 0";
  return CLI::Validator(
      [=](std::string& text) {
        char* end = nullptr;
        const double v = std::strtod(text.c_str(), &end);
        if (end == text.c_str() || *end != '\0') return std::string();
        return (zero_allowed ? v >= 0 : v > 0) ? std::string() : "must be " + want + ", got " + text;
      },
      "NUMBER " + want);
}
const CLI::Validator non_negative = sign_check(true), positive = sign_check(false);

}  // namespace

int main(int argc, char** argv) {
  Options o;
  io::Scene scene;
  io::GarmentSource flag_garment;
  int frames = 0, iterations = 0, contact_refreshes = -1, refresh_lead = -1, first_query_lag = -1;
  float fps = 0.f, thickness = 0.f, relaxation = 0.f;
  std::string material, integrator, frame_path, solver;
  std::vector<float> garment_offset;
  bool resolve_initial = false, no_feature_points = false, face_collisions = false;
  CLI::App app{"Drape garments on an animated body with tryon"};
  app.add_option("--scene", o.scene, "Scene file (JSON; see docs/scenes.md); the flags below override it");
  app.add_option("--data-dir", o.data_dir, "Folder that ${data} in scene paths stands for");
  app.add_option("--body-sequence", scene.body_sequence,
                 "Folder of body frames NAME<k>.obj or .ply, or a pattern with one * (fixed topology)");
  app.add_option("--body-gltf", scene.body_gltf, "Skinned, animated glTF body (.gltf or .glb)");
  app.add_option("--garment", flag_garment.mesh, "Garment OBJ or PLY, draped on the body's first frame");
  app.add_option("--garment-vertices", flag_garment.vertices,
                 "Keep only the first N vertices of the garment file (the rest is another mesh)");
  app.add_option("--garment-offset", garment_offset, "Translation x,y,z applied to the garment")->delimiter(',')->expected(3);
  app.add_option("--stitches", flag_garment.stitches, "OBJ with `stitch a b c ratio` lines (0-based) that sew the panels");
  app.add_option("--rest-shape", flag_garment.rest_shape, "Mesh with the garment's rest (pattern) shape");
  app.add_option("--attach-within", flag_garment.attach_within,
                 "Attach garment vertices closer than this (m) to the body at frame 0 (0: none; with --scene, every garment)")
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--attach-above", flag_garment.attach_above, "Only attach vertices at least this high (y, m; with --scene, every garment)");
  app.add_option("--weld", flag_garment.weld, "Merge garment vertices closer than this (m); 0 keeps panels apart (with --scene, every garment)")
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--frames", frames, "Number of body frames to use (0: all)")->check(non_negative);
  app.add_option("--loop", o.loop, "Run this many frames, looping the body (a sequence back and forth)")
      ->check(non_negative);
  app.add_option("--fps", fps, "Body frame rate")->check(positive);
  app.add_option("--iterations", iterations, "Iterations per frame");
  app.add_option("--thickness", thickness, "Cloth-body distance kept (m)");
  app.add_option("--contact-refreshes", contact_refreshes, "Times the contact candidates are found again in a frame")
      ->check(non_negative);
  app.add_option("--refresh-lead", refresh_lead,
                 "Iterations before the one it is for that a contact refresh starts (SimParams::refresh_lead; "
                 "without it, the scene's, or the solver's)")
      ->check(non_negative);
  app.add_option("--first-query-lag", first_query_lag,
                 "A frame's first iterations that run beside its first contact query (SimParams::first_query_lag; "
                 "without it, the scene's, or the solver's)")
      ->check(non_negative);
  app.add_option("--frame-path", frame_path, "GPU frame path: automatic, multi_kernel or fused (SimParams::frame_path)")
      ->check(CLI::IsMember({"automatic", "multi_kernel", "fused"}));
  app.add_option("--solver", solver, "Constraint solver: gauss_seidel or jacobi (SimParams::solver)")
      ->check(CLI::IsMember({"gauss_seidel", "jacobi"}));
  app.add_option("--relaxation", relaxation, "Over-relaxation of the constraint steps, in (0, 2) (default: the solver's)");
  app.add_option("--material", material, "cotton, silk or denim");
  app.add_option("--integrator", integrator, "verlet or xpbd")->check(CLI::IsMember({"verlet", "xpbd"}));
  app.add_option("--backend", o.backend, "cpu, cuda or auto (cuda where a GPU is usable)")
      ->check(CLI::IsMember({"cpu", "cuda", "auto"}));
  app.add_option("--out", o.out, "Output folder");
  app.add_option("--cloth-format", o.cloth_format, "Per-frame mesh files: obj or ply")->check(CLI::IsMember({"obj", "ply"}));
  app.add_flag("--no-frames", [&](std::int64_t) { o.write_frames = false; }, "Do not write a mesh file per frame");
  app.add_option("--gltf", o.gltf, "Write the cloth and body animation to this binary glTF (.glb) file");
  app.add_option("--png-frames", o.png_frames, "Render these frames to OUT/frame_NNNN.png (comma-separated)")
      ->delimiter(',');
  app.add_option("--png-size", o.png_width, "Width of the PNG previews (the height is 1.25 times it)")
      ->check(CLI::Range(16, 8192));
  app.add_option("--metrics-csv", o.metrics_csv, "Write per-frame times and quality to this CSV file");
  app.add_option("--inside-csv", o.inside_csv,
                 "Write each cloth vertex inside the body, each frame, to this CSV file (depth, kind, triangles)");
  app.add_flag("--write-body", o.write_body, "Also write the body per frame");
  app.add_flag("--resolve-initial", resolve_initial, "Push garment vertices that start inside the body out");
  app.add_flag("--no-feature-points", no_feature_points, "Switch the feature points off (to measure their effect)");
  app.add_flag("--face-collisions", face_collisions,
               "Keep cloth triangles' centroids and edges' midpoints out of the body too (SimParams::face_collisions)");
  app.add_flag("--require-quality", o.require_quality,
               "Exit with 1 unless: 0 vertices inside at every frame, max depth <= thickness/2, mean strain <= 2 %, "
               "max strain <= 10 %, stitch gap <= 2 x thickness; always checked: no NaN, no vertex faster than "
               "50 m/s, cloth within the body's box grown by 0.5 m");
  app.add_option("--check-inside", o.check_inside, "Fail if more vertices than this are inside at any frame")
      ->check(non_negative);
  app.add_option("--check-depth", o.check_depth, "Fail if the penetration exceeds this (m)")->check(non_negative);
  app.add_option("--check-mean-strain", o.check_mean_strain, "Fail if a frame's mean edge strain exceeds this")
      ->check(non_negative);
  app.add_option("--check-max-strain", o.check_max_strain, "Fail if any edge strain exceeds this")->check(non_negative);
  app.add_option("--check-seam-gap", o.check_seam_gap, "Fail if a stitch opens wider than this (m)")->check(non_negative);
  CLI11_PARSE(app, argc, argv);
  try {
#ifndef TRYON_HAVE_OSMESA
    if (!o.png_frames.empty()) throw Error("tryon-drape was built without PNG previews (OSMesa and stb not found)");
#endif
    const bool flag_body = !scene.body_sequence.empty() || !scene.body_gltf.empty();
    if (!o.scene.empty()) {
      if (flag_body || !flag_garment.mesh.empty())
        throw InputError("give either --scene or --body-sequence/--body-gltf with --garment, not both");
      // These describe one garment file; a scene names its own files.
      for (const char* f : {"--garment-vertices", "--garment-offset", "--stitches", "--rest-shape"})
        if (app.count(f) > 0)
          throw InputError(std::string(f) + " describes a --garment file; with --scene, set it in the scene's garments");
      scene = io::load_scene(o.scene, o.data_dir);
      for (io::GarmentSource& g : scene.garments) {  // these apply to every garment of the scene
        if (app.count("--attach-within") > 0) g.attach_within = flag_garment.attach_within;
        if (app.count("--attach-above") > 0) g.attach_above = flag_garment.attach_above;
        if (app.count("--weld") > 0) g.weld = flag_garment.weld;
      }
    } else {
      if (!flag_body || flag_garment.mesh.empty())
        throw InputError("give --scene, or a body (--body-sequence or --body-gltf) and --garment");
      if (!scene.body_sequence.empty() && !scene.body_gltf.empty())
        throw InputError("give one of --body-sequence and --body-gltf");
      if (!garment_offset.empty()) flag_garment.offset = {garment_offset[0], garment_offset[1], garment_offset[2]};
      if (app.count("--weld") == 0) flag_garment.weld = 0.0002f;
      scene.path = "the command line";
      scene.garments = {flag_garment};
    }
    if (app.count("--frames") > 0 && o.loop > 0) throw InputError("give --frames or --loop, not both");
    if (app.count("--frames") > 0) scene.frame_count = frames;
    if (fps > 0.f) scene.fps = fps;
    // Given values go on to SimParams::validate, which names what is wrong.
    if (app.count("--iterations") > 0) scene.iterations = iterations;
    if (app.count("--thickness") > 0) scene.thickness = thickness;
    if (app.count("--relaxation") > 0) scene.relaxation = relaxation;
    if (app.count("--contact-refreshes") > 0) scene.contact_refreshes = contact_refreshes;
    if (app.count("--refresh-lead") > 0) scene.refresh_lead = refresh_lead;
    if (app.count("--first-query-lag") > 0) scene.first_query_lag = first_query_lag;
    if (!frame_path.empty()) scene.frame_path = frame_path;
    if (!solver.empty()) scene.solver = solver;
    if (!material.empty()) scene.material = material;
    if (!integrator.empty()) scene.integrator = integrator;
    if (resolve_initial) scene.resolve_initial = true;
    if (no_feature_points) scene.feature_points = false;
    if (face_collisions) scene.face_collisions = true;
    if (o.require_quality) {
      o.check_inside = 0;
      o.check_depth = 0.5f * scene.thickness;
      o.check_mean_strain = 0.02f;
      o.check_max_strain = 0.10f;
      o.check_seam_gap = 2.f * scene.thickness;
    }

    const BodyFrames body(scene, o.loop);
    for (int k : o.png_frames)  // frame 0 is the start pose; frames 1 to count - 1 are simulated
      if (k < 1 || k >= body.count())
        throw InputError("--png-frames: frame " + std::to_string(k) + " is not simulated (frames 1 to " +
                         std::to_string(body.count() - 1) + ")");
    const std::vector<Vec3> pose0 = body.vertices(0);
    const ClothSetup cloth = build_cloth(scene, pose0, body.triangles());
    std::filesystem::create_directories(o.out);

    const SimParams p = io::sim_params(scene, body.fps());
    Body b{to_matrix(pose0), to_matrix(body.triangles()), {}};
    if (body.skinned()) b.skin = body.gltf()->skin;

    std::string backend = o.backend;
#ifdef TRYON_HAVE_CUDA
    std::string why;
    if (backend == "auto") backend = cuda::available(&why) ? "cuda" : "cpu";
#else
    if (backend == "cuda") throw BackendError("tryon-drape was built without the CUDA backend");
    if (backend == "auto") backend = "cpu";
#endif
    std::string device = "CPU (OpenMP)";
    std::printf("tryon-drape: %s\n  garment %zu vertices, %zu triangles (%d welded, %d polygons triangulated%s); "
                "%zu stitches, %zu attached\n  body %zu vertices, %zu triangles (%s), %d frames at %g fps\n"
                "  backend %s, %s, %s solver, %d iterations, thickness %g m, refresh lead %d, first query lag %d%s\n",
                scene.path.c_str(), cloth.start.vertices.size(), cloth.start.triangles.size(), cloth.welded,
                cloth.triangulated, cloth.rest.empty() ? "" : ", rest shape given", cloth.garment.stitches.size(),
                cloth.garment.attachments.size(), pose0.size(), body.triangles().size(),
                body.skinned() ? "skinned glTF" : "mesh sequence", body.count(), body.fps(), backend.c_str(),
                scene.integrator.c_str(), scene.solver.c_str(), scene.iterations, scene.thickness,
                p.query_schedule_asked().refresh_lead, p.query_schedule_asked().first_query_lag,
                scene.face_collisions ? ", face collisions" : "");
    // Where the body's own surfaces cross, cloth between them is measured inside.
    const std::string crossings = find_crossings(pose0, body.triangles()).warnings("  body at frame 0");
    std::printf("%s", crossings.c_str());
    Totals t;
    std::string path_used;
    std::function<double()> device_mb = [] { return 0.0; };
#ifdef TRYON_HAVE_CUDA
    if (backend == "cuda") device_mb = [] { return static_cast<double>(cuda::memory_in_use()) / (1024.0 * 1024.0); };
#endif
    // Builds the simulator of the chosen policies and runs the animation.
    auto simulate = [&](auto* policies) {
      using Sim = std::remove_pointer_t<decltype(policies)>;
      Sim sim(cloth.garment, b, p);
      path_used = frame_path_name(sim.frame_path());
      const std::string warnings = sim.garment_report().warnings("garment") + sim.body_report().warnings("body");
      if (!warnings.empty()) std::printf("warning: %s", warnings.c_str());
      t = run(sim, o, body, cloth.start, pose0, vertex_kinds(cloth.garment), device_mb);
    };
    const bool xpbd = scene.integrator == "xpbd";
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
    char summary[2400];
    std::snprintf(summary, sizeof summary,
                  "device                             %s (frame path: %s)\n"
                  "frames simulated                   %d\n"
                  "time per frame (ms)                %.3f  (wall, step + stats: %.3f)\n"
                  "  D-BVH                            %.3f\n"
                  "  feature points                   %.3f  (%.1f vertices a frame)\n"
                  "  S-BVH                            %.3f\n"
                  "  contacts + iterations            %.3f\n"
                  "vertices inside (worst frame)      %d\n"
                  "max penetration (mm)               %.3f\n"
                  "mean penetration (mm, worst frame) %.3f\n"
                  "edge strain max (%%)                %.2f\n"
                  "edge strain mean (%%, worst frame)  %.3f\n"
                  "edge strain p50 / p99 (%%, worst)   %.3f / %.3f\n"
                  "max stitch gap (mm)                %.3f\n"
                  "fastest vertex (m/s)               %.2f\n"
                  "NaN/Inf                            %s\n"
                  "within body box + 0.5 m            %s\n",
                  device.c_str(), path_used.c_str(), t.frames, t.total / n, t.wall / n, t.dbvh / n, t.fp / n, t.feature_points / n,
                  t.sbvh / n, t.iter / n, t.worst_inside, 1e3 * t.max_depth, 1e3 * t.mean_depth_max,
                  100 * t.max_strain, 100 * t.mean_strain_max, 100 * t.p50_max, 100 * t.p99_max, 1e3 * t.seam_gap,
                  t.max_speed, t.finite ? "none" : "FOUND", t.in_bounds ? "yes" : "NO");
    std::printf("%s", summary);
    std::ofstream(o.out + "/summary.txt") << summary;
    bool ok = true;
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
