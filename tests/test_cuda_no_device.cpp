// The CUDA backend where no device is usable (label cpu): CTest runs this
// with CUDA_VISIBLE_DEVICES=-1, which hides every GPU from the CUDA runtime,
// so the path is checked on every machine, with or without a GPU. Every
// entry point must throw tryon::BackendError saying so, never crash, and
// leave nothing allocated.
#include <catch2/catch.hpp>
#include <cstdlib>
#include <string>
#include <vector>

#include "tryon/cuda.hpp"
#include "tryon/procedural.hpp"

using namespace tryon;

namespace {
// Runs make(), which must throw BackendError naming the missing device.
template <class F>
void require_no_device_error(F make) {
  try {
    make();
    FAIL("no error without a device");
  } catch (const BackendError& e) {
    CHECK_THAT(e.what(), Catch::Contains("no usable CUDA device"));
  }
}

Garment small_garment() {
  const TriMesh cloth = make_grid(4, 4, 1.f, 1.f, 0.35f);
  return Garment{to_matrix(cloth.vertices), to_matrix(cloth.triangles), {}, {}, {}, {}};
}
Body small_body() {
  const TriMesh sphere = make_sphere({0, 0, 0}, 0.3f, 12, 6);
  return Body{to_matrix(sphere.vertices), to_matrix(sphere.triangles), {}};
}
}  // namespace

TEST_CASE("cuda without a device: every entry point throws BackendError", "[cpu]") {
  const char* hidden = std::getenv("CUDA_VISIBLE_DEVICES");
  INFO("CUDA_VISIBLE_DEVICES=" << (hidden ? hidden : "(unset)") << ": CTest sets it to -1 for this test");
  std::string why;
  REQUIRE_FALSE(cuda::available(&why));
  CHECK_FALSE(why.empty());

  require_no_device_error([] { return cuda::device_name(); });
  require_no_device_error([] { cuda::Lbvh tree; });
  require_no_device_error([] { cuda::Simulator<Verlet> sim(small_garment(), small_body(), SimParams{}); });
  require_no_device_error([] { cuda::Simulator<Xpbd> sim(small_garment(), small_body(), SimParams{}); });
  require_no_device_error([] {
    cuda::BatchSimulator<Verlet> batch(std::vector<Garment>(2, small_garment()), std::vector<Body>(2, small_body()),
                                       SimParams{});
  });

  // Nothing was allocated, and the failed probes left no error behind.
  CHECK(cuda::memory_in_use() == 0);
  std::string again;
  CHECK_FALSE(cuda::available(&again));
  CHECK(again == why);
}

TEST_CASE("cuda without a device: the settings need none", "[cpu]") {
  // They only record a choice for later launches, so a program may set them
  // before it knows whether a GPU is there.
  cuda::set_threads_per_block(128);
  CHECK(cuda::threads_per_block() == 128);
  cuda::set_threads_per_block(0);
  CHECK_THROWS_AS(cuda::set_threads_per_block(100), InputError);
  cuda::set_memory_limit(1 << 20);
  cuda::set_memory_limit(0);
  CHECK(cuda::memory_in_use() == 0);
}
