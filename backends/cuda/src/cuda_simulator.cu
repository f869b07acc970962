// Instantiates the simulator with the CUDA backend for the supported policies.
#include "tryon/backends/cuda.cuh"
#include "tryon/cuda.hpp"

namespace tryon {
namespace cuda {

template <class Integrator, template <class> class BVH>
struct Simulator<Integrator, BVH>::Impl {
  tryon::Simulator<CudaBackend, Integrator, BVH> sim;
  Impl(const Garment& g, const Body& b, const SimParams& p) : sim(g, b, p) {}
};

template <class I, template <class> class B>
Simulator<I, B>::Simulator(const Garment& garment, const Body& body, const SimParams& params)
    : impl_(new Impl(garment, body, params)) {}
template <class I, template <class> class B>
Simulator<I, B>::~Simulator() = default;
template <class I, template <class> class B>
void Simulator<I, B>::step(const MatrixX3f& body_k) {
  impl_->sim.step(body_k);
}
template <class I, template <class> class B>
void Simulator<I, B>::step_skinned(const std::vector<JointTransform>& joints) {
  impl_->sim.step_skinned(joints);
}
template <class I, template <class> class B>
MatrixX3f Simulator<I, B>::body_positions() const {
  return impl_->sim.body_positions();
}
template <class I, template <class> class B>
const MeshReport& Simulator<I, B>::garment_report() const {
  return impl_->sim.garment_report();
}
template <class I, template <class> class B>
const FrameStats& Simulator<I, B>::stats() {
  return impl_->sim.stats();
}
template <class I, template <class> class B>
MatrixX3f Simulator<I, B>::positions() const {
  return impl_->sim.positions();
}
template <class I, template <class> class B>
const float* Simulator<I, B>::positions_view() const {
  return impl_->sim.positions_view();
}
template <class I, template <class> class B>
int Simulator<I, B>::num_vertices() const {
  return impl_->sim.num_vertices();
}
template <class I, template <class> class B>
int Simulator<I, B>::frame() const {
  return impl_->sim.frame();
}
template <class I, template <class> class B>
std::vector<int> Simulator<I, B>::feature_point_triangles() const {
  return impl_->sim.feature_point_triangles();
}
template <class I, template <class> class B>
std::vector<int> Simulator<I, B>::contact_triangles() const {
  return impl_->sim.contact_triangles();
}
template <class I, template <class> class B>
std::vector<float> Simulator<I, B>::signed_distances() {
  return impl_->sim.signed_distances();
}
template <class I, template <class> class B>
QualityMetrics Simulator<I, B>::measure() {
  return impl_->sim.measure();
}
template <class I, template <class> class B>
void Simulator<I, B>::synchronize() {
  impl_->sim.backend().synchronize();
}

template class Simulator<Verlet, tryon::Lbvh>;
template class Simulator<Xpbd, tryon::Lbvh>;
template class Simulator<Verlet, tryon::BruteForce>;
template class Simulator<Xpbd, tryon::BruteForce>;

}  // namespace cuda
}  // namespace tryon
