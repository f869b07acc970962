// File formats (OBJ, PLY, glTF skins, scene files), mesh validation and the
// fitted skirt.
#include <catch2/catch.hpp>
#include <chrono>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "tryon/attach.hpp"
#include "tryon/backends/cpu.hpp"
#include "tryon/fit.hpp"
#include "tryon/io/gltf.hpp"
#include "tryon/io/mesh.hpp"
#include "tryon/io/scene.hpp"
#include "tryon/io/scene_setup.hpp"
#include "tryon/simulator.hpp"

using namespace tryon;

namespace {
const std::string kData = TRYON_TEST_DATA;  // tests/data
const std::string kCesium = TRYON_CESIUM_GLTF;

std::string slurp(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
}
}  // namespace

TEST_CASE("obj: polygons are triangulated and counted", "[io]") {
  int split = -1;
  const TriMesh m = io::parse_obj("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\nf 1 2 3 4\nf 2 5 3\n", "quad.obj", &split);
  REQUIRE(m.vertices.size() == 5);
  REQUIRE(m.triangles.size() == 3);
  REQUIRE(split == 1);
  REQUIRE(m.triangles[0].a == 0);
  REQUIRE(m.triangles[1].c == 3);
}

TEST_CASE("obj: skin-weight lines are ignored safely", "[io]") {
  // tinyobjloader would convert this joint id to int unchecked (fuzz_obj's
  // first finding); the sanitizer build of this test would report it.
  const TriMesh m =
      io::parse_obj("v 0 0 0\nv 1 0 0\nv 0 1 0\n  vw 0 88888888888888888888 1\nvw 1 2 0.5\nf 1 2 3\n", "vw.obj");
  REQUIRE(m.triangles.size() == 1);
}

TEST_CASE("obj: bad files name the file and the problem", "[io]") {
  REQUIRE_THROWS_WITH(io::read_obj("/nonexistent/x.obj"), Catch::Contains("/nonexistent/x.obj: no such file"));
  REQUIRE_THROWS_WITH(io::parse_obj("v 0 0 0\nv 1 0 0\nf 1 2 7\n", "a.obj"),
                      Catch::Contains("a.obj: face 0 refers to vertex 7 but the file has 2"));
  REQUIRE_THROWS_WITH(io::parse_obj("v 0 0 0\nv 1 0 0\nv 0 1 0\n", "b.obj"), Catch::Contains("b.obj: the OBJ has no faces"));
  REQUIRE_THROWS_WITH(io::parse_obj("v 0 0 0\nv 1 0 1e40\nv 0 1 0\nf 1 2 3\n", "c.obj"),
                      Catch::Contains("c.obj: vertex 2 is NaN or Inf"));
  REQUIRE_THROWS_WITH(io::parse_obj("hello world\n", "d.obj"), Catch::Contains("d.obj: the OBJ has no vertices"));
}

TEST_CASE("ply: ascii and binary files read the same mesh", "[io]") {
  const std::string ascii =
      "ply\nformat ascii 1.0\ncomment a quad and a triangle\nelement vertex 5\nproperty float x\nproperty float y\n"
      "property float z\nproperty uchar red\nelement face 2\nproperty list uchar int vertex_indices\nend_header\n"
      "0 0 0 1\n1 0 0 2\n1 1 0 3\n0 1 0 4\n2 0 0 5\n4 0 1 2 3\n3 1 4 2\n";
  int split = -1;
  const TriMesh a = io::parse_ply(ascii, "a.ply", &split);
  REQUIRE(a.vertices.size() == 5);
  REQUIRE(a.triangles.size() == 3);
  REQUIRE(split == 1);
  // Written as binary and read back.
  const std::string path = (std::filesystem::temp_directory_path() / "tryon_test_rt.ply").string();
  io::write_ply(path, a.vertices, a.triangles);
  const TriMesh b = io::read_ply(path);
  REQUIRE(b.vertices.size() == a.vertices.size());
  for (std::size_t i = 0; i < a.vertices.size(); ++i) REQUIRE(b.vertices[i] == a.vertices[i]);
  for (std::size_t t = 0; t < a.triangles.size(); ++t) REQUIRE(b.triangles[t].b == a.triangles[t].b);
  // Big-endian doubles with a ushort list length.
  std::string be = "ply\nformat binary_big_endian 1.0\nelement vertex 3\nproperty double x\nproperty double y\n"
                   "property double z\nelement face 1\nproperty list ushort uint vertex_indices\nend_header\n";
  auto put = [&](const void* p, int n) {
    for (int i = n - 1; i >= 0; --i) be.push_back(static_cast<const char*>(p)[i]);
  };
  for (double v : {0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 2.5, 0.0}) put(&v, 8);
  const std::uint16_t three = 3;
  put(&three, 2);
  for (std::uint32_t k : {0u, 1u, 2u}) put(&k, 4);
  const TriMesh c = io::parse_ply(be, "be.ply");
  REQUIRE(c.vertices[2].y == 2.5f);
  REQUIRE(c.triangles[0].c == 2);
}

TEST_CASE("ply: malformed files give clear errors", "[io]") {
  const std::string head = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                           "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
  REQUIRE_THROWS_WITH(io::parse_ply("solid x\n", "s.ply"), Catch::Contains("s.ply: not a PLY file"));
  REQUIRE_THROWS_WITH(io::parse_ply("ply\nformat ascii 1.0\n", "h.ply"), Catch::Contains("no end_header"));
  // An element with no properties holds no data, whatever its count (a fuzz
  // finding: a count of 7.7e17 made the reader loop for ever).
  const auto t0 = std::chrono::steady_clock::now();
  REQUIRE_THROWS_WITH(io::parse_ply("ply\nformat ascii 1.0\nelement junk 777777777777777777\nend_header\n", "e.ply"),
                      Catch::Contains("e.ply: the PLY has no vertices"));
  REQUIRE(std::chrono::steady_clock::now() - t0 < std::chrono::seconds(5));
  REQUIRE_THROWS_WITH(io::parse_ply(head + "0 0 0\n1 0 0\n0 1 0\n3 0 1 9\n", "i.ply"),
                      Catch::Contains("i.ply: face 0 refers to vertex 9 but the file has 3"));
  REQUIRE_THROWS_WITH(io::parse_ply(head + "0 0 0\n1 0 0\n", "t.ply"), Catch::Contains("t.ply: the file ends inside the data"));
  REQUIRE_THROWS_WITH(io::parse_ply(head + "0 0 0\n1 0 nan\n0 1 0\n3 0 1 2\n", "n.ply"),
                      Catch::Contains("n.ply: vertex 1 is NaN or Inf"));
  REQUIRE_THROWS_WITH(io::parse_ply("ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\nproperty float x\n"
                                    "property float y\nproperty float z\nend_header\n\x01\x02",
                                    "big.ply"),
                      Catch::Contains("claims 4000000000 entries, more than the file holds"));
  REQUIRE_THROWS_WITH(io::parse_ply("ply\nformat ascii 1.0\nelement vertex 1\nproperty quux x\nend_header\n", "q.ply"),
                      Catch::Contains("unknown property type 'quux'"));
}

TEST_CASE("sequence: folders and patterns in numeric order, fixed topology checked", "[io]") {
  const std::string dir = kData + "/changing";
  const std::vector<std::string> files = io::sequence_files(dir);
  REQUIRE(files.size() == 2);
  REQUIRE(std::filesystem::path(files[0]).filename() == "body0.obj");
  REQUIRE(io::sequence_files(dir + "/body*.obj").size() == 2);
  REQUIRE_THROWS_WITH(io::sequence_files(dir + "/nothing*.ply"), Catch::Contains("no .obj or .ply frames"));
  const TriMesh first = io::read_mesh(files[0]);
  REQUIRE_THROWS_WITH(io::read_sequence_frame(files[1], first),
                      Catch::Contains("body1.obj: the body has 3 vertices and 1 triangles, frame 0 has 4 and 4"));
  REQUIRE_THROWS_WITH(io::read_mesh("x.stl"), Catch::Contains("unknown mesh format '.stl'"));
}

TEST_CASE("validate_mesh: refuses bad indices and reports degenerate and non-manifold parts", "[io]") {
  std::vector<Vec3> v = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {2, 0, 0}};
  REQUIRE_THROWS_WITH(validate_mesh(v, {{0, 1, -1}}, "m"), Catch::Contains("m: triangle 0 has index -1 out of range"));
  REQUIRE_THROWS_WITH(validate_mesh(v, {{0, 1, 2}, {0, 1, 5}}, "m"), Catch::Contains("triangle 1 has index 5"));
  REQUIRE_THROWS_WITH(validate_mesh(v, {{0, 2, 2}}, "m"), Catch::Contains("triangle 0 repeats a vertex index"));
  REQUIRE_THROWS_WITH(validate_mesh({}, {}, "m"), Catch::Contains("m: the mesh has no vertices"));
  // Three triangles on edge (0, 1): one non-manifold edge; (0, 1, 4) is flat.
  const MeshReport r = validate_mesh(v, {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}}, "m");
  REQUIRE(r.non_manifold_edges == 1);
  REQUIRE(r.zero_area_triangles == 1);
  REQUIRE(r.first_zero_area == 2);
  REQUIRE_THAT(r.warnings("garment"), Catch::Contains("garment: 1 zero-area triangles (first: triangle 2)"));
  const MeshReport clean = validate_mesh(v, {{0, 1, 2}}, "m");
  REQUIRE(clean.warnings("m").empty());
}

TEST_CASE("find_crossings: pairs of triangles that pass through each other", "[io]") {
  // Two triangles in an X: an edge of each crosses the other.
  const std::vector<Vec3> x = {{-1, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0.5f, -1}, {0, 0.5f, 1}, {0, -0.5f, 0}};
  const MeshReport cross = find_crossings(x, {{0, 1, 2}, {3, 4, 5}});
  REQUIRE(cross.crossing_pairs == 1);
  REQUIRE(cross.first_crossing[0] == 0);
  REQUIRE(cross.first_crossing[1] == 1);
  REQUIRE_THAT(cross.warnings("body"), Catch::Contains("body: 1 pairs of triangles pass through each other (first: 0 and 1)"));
  // Moved apart along x, they do not touch.
  std::vector<Vec3> apart = x;
  for (int i = 3; i < 6; ++i) apart[i].x += 2.f;
  REQUIRE(find_crossings(apart, {{0, 1, 2}, {3, 4, 5}}).crossing_pairs == 0);
  REQUIRE(find_crossings(apart, {{0, 1, 2}, {3, 4, 5}}).warnings("body").empty());

  // A closed sphere has none, also with every triangle's corners copied
  // apart (as at texture seams): neighbours are known by position.
  TriMesh sphere = make_sphere({0, 0, 0}, 1.f, 24, 12);
  REQUIRE(find_crossings(sphere.vertices, sphere.triangles).crossing_pairs == 0);
  TriMesh split;
  for (const Tri& t : sphere.triangles) {
    const int n = static_cast<int>(split.vertices.size());
    for (int v : {t.a, t.b, t.c}) split.vertices.push_back(sphere.vertices[v]);
    split.triangles.push_back({n, n + 1, n + 2});
  }
  REQUIRE(find_crossings(split.vertices, split.triangles).crossing_pairs == 0);

  // Two spheres that overlap: each crossing pair has one triangle of each.
  TriMesh two = sphere;
  const int first_second = static_cast<int>(two.triangles.size());
  TriMesh other = make_sphere({1.2f, 0.1f, 0}, 1.f, 24, 12);
  const int offset = static_cast<int>(two.vertices.size());
  two.vertices.insert(two.vertices.end(), other.vertices.begin(), other.vertices.end());
  for (const Tri& t : other.triangles) two.triangles.push_back({t.a + offset, t.b + offset, t.c + offset});
  const MeshReport overlap = find_crossings(two.vertices, two.triangles);
  REQUIRE(overlap.crossing_pairs > 24);  // the circle where they meet crosses at least a ring of each
  REQUIRE(overlap.first_crossing[0] < first_second);
  REQUIRE(overlap.first_crossing[1] >= first_second);
  // Apart, none.
  for (int i = offset; i < static_cast<int>(two.vertices.size()); ++i) two.vertices[i].x += 1.f;
  REQUIRE(find_crossings(two.vertices, two.triangles).crossing_pairs == 0);
}

TEST_CASE("gltf: CesiumMan's skin and walk", "[io]") {
  const io::GltfBody body = io::GltfBody::read(kCesium);
  REQUIRE(body.skin.bind_vertices.size() == 3273);
  REQUIRE(body.triangles.size() == 4672);
  REQUIRE(body.skin.num_joints == 19);
  REQUIRE(body.duration == Approx(2.0).epsilon(1e-3));
  REQUIRE(body.frame_rate == Approx(24.0).epsilon(1e-3));
  // Y-up after the root node's turn, about 1.5 m tall, feet near y = 0.
  for (double t : {0.0, 0.7, 1.3}) {
    const std::vector<Vec3> v = body.vertices_at(t);
    Aabb box = empty_aabb();
    for (const Vec3& p : v) box = merge(box, p);
    REQUIRE(box.hi.y - box.lo.y > 1.4f);
    REQUIRE(box.hi.y - box.lo.y < 1.6f);
    REQUIRE(std::fabs(box.lo.y) < 0.05f);
  }
  // The pose moves between keyframes, and time is clamped to the animation.
  const std::vector<Vec3> a = body.vertices_at(0.0), b = body.vertices_at(0.5), c = body.vertices_at(-1.0);
  double moved = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    moved = std::max(moved, static_cast<double>(length(a[i] - b[i])));
    REQUIRE(c[i] == a[i]);
  }
  REQUIRE(moved > 0.1);
  // The explicit transform: a scale and an offset, and the Z-up turn (x, y, z) -> (x, z, -y).
  io::BodyTransform tf;
  tf.scale = 2.f;
  tf.offset = {0.f, 1.f, 0.f};
  tf.z_up_to_y_up = true;
  const io::GltfBody scaled = io::GltfBody::read(kCesium, tf);
  const std::vector<Vec3> s = scaled.vertices_at(0.5);
  for (std::size_t i = 0; i < s.size(); i += 97) {
    REQUIRE(s[i].x == Approx(2 * b[i].x).margin(1e-5));
    REQUIRE(s[i].y == Approx(2 * b[i].z + 1).margin(1e-5));
    REQUIRE(s[i].z == Approx(-2 * b[i].y).margin(1e-5));
  }
}

TEST_CASE("gltf: skinning on the backend equals skinning on the host", "[io]") {
  const io::GltfBody g = io::GltfBody::read(kCesium);
  const std::vector<Vec3> pose0 = g.vertices_at(0.0);
  Body body{to_matrix(pose0), to_matrix(g.triangles), g.skin};
  const TriMesh cloth = make_grid(4, 4, 0.1f, 0.1f, 3.0f);  // far above: falls freely
  Garment garment{to_matrix(cloth.vertices), to_matrix(cloth.triangles), {}, {}, {}, {}};
  Simulator<CpuBackend, Verlet, Lbvh> sim(garment, body, SimParams{});
  for (int k = 1; k <= 3; ++k) {
    sim.step_skinned(g.joint_transforms(k / 24.0));
    const std::vector<Vec3> expect = g.vertices_at(k / 24.0);
    const MatrixX3f got = sim.body_positions();
    for (int i = 0; i < got.rows(); ++i) REQUIRE(Vec3{got(i, 0), got(i, 1), got(i, 2)} == expect[i]);
  }
}

TEST_CASE("gltf: files without a skin or an animation, and malformed ones", "[io]") {
  using nlohmann::json;
  const json cesium = json::parse(slurp(kCesium));
  json no_anim = cesium;
  no_anim.erase("animations");
  REQUIRE_THROWS_WITH(io::GltfBody::parse(no_anim.dump(), "na.gltf"), Catch::Contains("na.gltf: no animation"));
  json no_skin = cesium;
  no_skin.erase("skins");
  for (auto& n : no_skin["nodes"]) n.erase("skin");
  REQUIRE_THROWS_WITH(io::GltfBody::parse(no_skin.dump(), "ns.gltf"), Catch::Contains("ns.gltf: no skinned mesh"));
  json bad_weights = cesium;
  const int acc = bad_weights["meshes"][0]["primitives"][0]["attributes"]["WEIGHTS_0"];
  bad_weights["accessors"][acc]["count"] = 100000000;  // runs past its buffer
  REQUIRE_THROWS_WITH(io::GltfBody::parse(bad_weights.dump(), "bw.gltf"), Catch::Contains("bw.gltf: WEIGHTS_0"));
  REQUIRE_THROWS_WITH(io::GltfBody::parse("{ not json", "bad.gltf"), Catch::Contains("bad.gltf: not a readable glTF file"));
  REQUIRE_THROWS_WITH(io::GltfBody::read("/nonexistent.glb"), Catch::Contains("/nonexistent.glb: no such file"));
}

TEST_CASE("scene: keys are checked and paths resolved", "[io]") {
  const std::string good = R"({"body": {"sequence": "${data}/rumba", "fps": 30},
    "garments": [{"mesh": "dress.obj", "vertices": 10, "offset": [0, 0.75, 0], "attach": {"within": 0.01}}],
    "frames": {"first": 2, "count": 5}, "iterations": 20, "thickness": 0.003})";
  const io::Scene s = io::parse_scene(good, "/scenes/a.json", "/data");
  REQUIRE(s.body_sequence == "/data/rumba");
  REQUIRE(s.garments.at(0).mesh == "/scenes/dress.obj");
  REQUIRE(s.garments[0].offset.y == 0.75f);
  REQUIRE(s.garments[0].attach_within == 0.01f);
  REQUIRE(s.fps == 30.f);
  REQUIRE(s.first_frame == 2);
  REQUIRE(s.frame_count == 5);
  REQUIRE(s.iterations == 20);
  REQUIRE_THROWS_WITH(io::parse_scene(R"({"body": {"sequence": "x"}, "garments": [{"mesh": "a.obj"}], "iteratons": 3})",
                                      "typo.json", "/d"),
                      Catch::Contains("typo.json: unknown key 'iteratons' in the scene"));
  REQUIRE_THROWS_WITH(io::parse_scene(R"({"body": {"sequence": "x"}, "garments": [{"mesh": "a.obj", "weld": "no"}]})",
                                      "t.json", "/d"),
                      Catch::Contains("t.json: 'weld' in garments[0] must be a number (\"no\")"));
  REQUIRE_THROWS_WITH(io::parse_scene(R"({"body": {"sequence": "x", "gltf": "y"}, "garments": [{"mesh": "a.obj"}]})",
                                      "b.json", "/d"),
                      Catch::Contains("exactly one of 'sequence' and 'gltf'"));
  REQUIRE_THROWS_WITH(io::parse_scene(R"({"body": {"gltf": "y", "transform": {"scael": 2}}, "garments": [{"mesh": "a"}]})",
                                      "c.json", "/d"),
                      Catch::Contains("unknown key 'scael' in body.transform"));
  REQUIRE_THROWS_WITH(io::parse_scene("[1, 2", "j.json", "/d"), Catch::Contains("j.json: not valid JSON"));
  REQUIRE(s.frame_path == "automatic");
  REQUIRE(io::parse_scene(R"({"body": {"sequence": "x"}, "garments": [{"mesh": "a.obj"}], "frame_path": "fused"})",
                          "f.json", "/d").frame_path == "fused");
  REQUIRE_THROWS_WITH(io::parse_scene(R"({"body": {"sequence": "x"}, "garments": [{"mesh": "a.obj"}], "frame_path": "fast"})",
                                      "p.json", "/d"),
                      Catch::Contains("p.json: tryon: unknown frame path 'fast'"));
  REQUIRE(s.solver == "gauss_seidel");
  REQUIRE(io::sim_params(s, 25.f).solver == Solver::gauss_seidel);
  const io::Scene jacobi = io::parse_scene(
      R"({"body": {"sequence": "x"}, "garments": [{"mesh": "a.obj"}], "solver": "jacobi", "relaxation": 1.2})", "s.json", "/d");
  REQUIRE(io::sim_params(jacobi, 25.f).solver == Solver::jacobi);
  REQUIRE(io::sim_params(jacobi, 25.f).relaxation_in_effect() == 1.2f);
  REQUIRE(io::sim_params(s, 25.f).refresh_lead == -1);
  REQUIRE(io::sim_params(io::parse_scene(R"({"body": {"sequence": "x"}, "garments": [{"mesh": "a.obj"}], "refresh_lead": 3})",
                                         "l.json", "/d"),
                         25.f)
              .refresh_lead == 3);
  REQUIRE(io::sim_params(s, 25.f).first_query_lag == -1);
  REQUIRE(io::sim_params(io::parse_scene(R"({"body": {"sequence": "x"}, "garments": [{"mesh": "a.obj"}], "first_query_lag": 2})",
                                         "g.json", "/d"),
                         25.f)
              .first_query_lag == 2);
  REQUIRE_THROWS_WITH(io::parse_scene(R"({"body": {"sequence": "x"}, "garments": [{"mesh": "a.obj"}], "solver": "sor"})",
                                      "q.json", "/d"),
                      Catch::Contains("q.json: tryon: unknown solver 'sor'"));
  REQUIRE_FALSE(io::sim_params(s, 25.f).face_collisions);
  REQUIRE(io::sim_params(io::parse_scene(R"({"body": {"sequence": "x"}, "garments": [{"mesh": "a.obj"}],
                                              "face_collisions": true})",
                                         "fc.json", "/d"),
                         25.f)
              .face_collisions);
  REQUIRE_THROWS_WITH(io::parse_scene(R"({"body": {"sequence": "x"}, "garments": [{"mesh": "a.obj"}],
                                          "face_collisions": "yes"})",
                                      "fc.json", "/d"),
                      Catch::Contains("fc.json: 'face_collisions' in the scene has the wrong type"));
  REQUIRE_THROWS_WITH(io::load_scene("/nonexistent.json", "/d"), Catch::Contains("/nonexistent.json: no such file"));
  // Numbers a key's type cannot hold are errors, not truncated or undefined
  // (the scene fuzzer found 1.5e39 vertices).
  auto with = [](const std::string& garment_key, const std::string& top_key) {
    return R"({"body": {"sequence": "x"}, "garments": [{"mesh": "a.obj")" + garment_key + "}]" + top_key + "}";
  };
  REQUIRE_THROWS_WITH(io::parse_scene(with(R"(, "vertices": 1565777777777777777777777777777777777776)", ""), "n.json", "/d"),
                      Catch::Contains("n.json: 'vertices' in garments[0] must be an integer"));
  REQUIRE_THROWS_WITH(io::parse_scene(with("", R"(, "iterations": 2.5)"), "n.json", "/d"),
                      Catch::Contains("n.json: 'iterations' in the scene must be an integer (2.5)"));
  REQUIRE_THROWS_WITH(io::parse_scene(with("", R"(, "iterations": 3000000000)"), "n.json", "/d"),
                      Catch::Contains("n.json: 'iterations' in the scene is out of range (3000000000)"));
  REQUIRE_THROWS_WITH(io::parse_scene(with("", R"(, "thickness": 1e39)"), "n.json", "/d"),
                      Catch::Contains("n.json: 'thickness' in the scene is out of range"));
  REQUIRE_THROWS_WITH(io::parse_scene(with(R"(, "offset": [0, 1e40, 0])", ""), "n.json", "/d"),
                      Catch::Contains("n.json: 'offset' in garments[0] is out of range"));
  REQUIRE_THROWS_WITH(io::parse_scene(with(R"(, "offset": [0, "up", 0])", ""), "n.json", "/d"),
                      Catch::Contains("n.json: 'offset' in garments[0] must be a number"));
}

TEST_CASE("fit_skirt: the skirt clears the body by about its clearance", "[io]") {
  const io::GltfBody g = io::GltfBody::read(kCesium);
  const std::vector<Vec3> pose0 = g.vertices_at(0.0);
  SkirtSpec spec;  // around the hips and thighs, below the hands' reach on the sides
  spec.top = 0.8f;
  spec.bottom = 0.52f;
  spec.clearance = 0.02f;
  spec.max_radius = 0.2f;
  const TriMesh skirt = fit_skirt(pose0, spec);
  REQUIRE(skirt.vertices.size() == static_cast<std::size_t>(spec.rings * spec.segments));
  REQUIRE(skirt.triangles.size() == static_cast<std::size_t>(2 * (spec.rings - 1) * spec.segments));
  REQUIRE(validate_mesh(skirt.vertices, skirt.triangles, "skirt").warnings("skirt").empty());
  // The top ring sits at `top` and the bottom ring at `bottom`.
  REQUIRE(skirt.vertices.front().y == Approx(spec.top));
  REQUIRE(skirt.vertices.back().y == Approx(spec.bottom));
  // No vertex is inside the body's torso and legs; every vertex is at least
  // half the clearance away from the body vertices within max_radius of the axis.
  Garment garment{to_matrix(skirt.vertices), to_matrix(skirt.triangles), {}, {}, {}, {}};
  Body body{to_matrix(pose0), to_matrix(g.triangles), {}};
  Simulator<CpuBackend, Verlet, Lbvh> sim(garment, body, SimParams{});  // throws if a vertex starts inside
  const std::vector<float> d = sim.signed_distances();
  REQUIRE(*std::min_element(d.begin(), d.end()) > 0.5f * spec.clearance);
  // Radii never shrink going down: each vertex lies on its angle's ray at
  // least as far out as the one above it.
  const float pi = 3.14159265358979f;
  for (int i = 1; i < spec.rings; ++i)
    for (int j = 0; j < spec.segments; ++j) {
      const Vec3 a = skirt.vertices[(i - 1) * spec.segments + j], b = skirt.vertices[i * spec.segments + j];
      const float phi = j * 2.f * pi / spec.segments - pi;
      const Vec3 out{std::cos(phi), 0.f, std::sin(phi)}, step{b.x - a.x, 0.f, b.z - a.z};
      REQUIRE(dot(step, out) >= -1e-5f);
      REQUIRE(length(step - dot(step, out) * out) <= 1e-5f);
    }
  // The waistband binds only to the triangles the skirt was fitted to.
  const std::vector<char> mask = skirt_body_triangles(pose0, g.triangles, spec);
  REQUIRE(std::count(mask.begin(), mask.end(), 1) > 0);
  REQUIRE(std::count(mask.begin(), mask.end(), 0) > 0);  // the head, the hands, ...
  std::vector<int> ring;
  for (int v = 0; v < spec.segments; ++v) ring.push_back(v);
  for (const Attachment& a : bind_to_body(garment.positions, ring, body, &mask)) REQUIRE(mask[a.triangle]);
  std::vector<char> none(mask.size(), 0);
  REQUIRE_THROWS_WITH(bind_to_body(garment.positions, ring, body, &none), Catch::Contains("no allowed body triangle"));
  SkirtSpec bad = spec;
  bad.top = bad.bottom;
  REQUIRE_THROWS_WITH(fit_skirt(pose0, bad), Catch::Contains("top must be above bottom"));
  bad = spec;
  bad.top = 5.f;
  bad.bottom = 4.f;
  REQUIRE_THROWS_WITH(fit_skirt(pose0, bad), Catch::Contains("no body vertex between the heights"));
}
