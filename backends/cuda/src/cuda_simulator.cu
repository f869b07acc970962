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
const MeshReport& Simulator<I, B>::body_report() const {
  return impl_->sim.body_report();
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

template <class I, template <class> class B>
FramePath Simulator<I, B>::frame_path() const {
  return impl_->sim.frame_path();
}

template <class I, template <class> class B>
int Simulator<I, B>::cluster_blocks() const {
  return impl_->sim.cluster_blocks();
}

template <class Integrator>
struct BatchSimulator<Integrator>::Impl {
  tryon::BatchSimulator<CudaBackend, Integrator, tryon::Lbvh> batch;
  Impl(const std::vector<Garment>& g, const std::vector<Body>& b, const SimParams& p) : batch(g, b, p) {}
};
template <class I>
BatchSimulator<I>::BatchSimulator(const std::vector<Garment>& garments, const std::vector<Body>& bodies,
                                  const SimParams& params)
    : impl_(new Impl(garments, bodies, params)) {}
template <class I>
BatchSimulator<I>::~BatchSimulator() = default;
template <class I>
int BatchSimulator<I>::size() const {
  return impl_->batch.size();
}
template <class I>
int BatchSimulator<I>::garment_tables() const {
  return impl_->batch.garment_tables();
}
template <class I>
int BatchSimulator<I>::body_tables() const {
  return impl_->batch.body_tables();
}
template <class I>
bool BatchSimulator<I>::fused() const {
  return impl_->batch.fused();
}
template <class I>
int BatchSimulator<I>::set_blocks_per_sm(int blocks) {
  return impl_->batch.set_blocks_per_sm(blocks);
}
template <class I>
void BatchSimulator<I>::step(const std::vector<MatrixX3f>& bodies_k) {
  impl_->batch.step(bodies_k);
}
template <class I>
void BatchSimulator<I>::step_skinned(const std::vector<std::vector<JointTransform>>& joints) {
  impl_->batch.step_skinned(joints);
}
template <class I>
MatrixX3f BatchSimulator<I>::positions(int i) const {
  return impl_->batch[i].positions();
}
template <class I>
std::vector<int> BatchSimulator<I>::feature_point_triangles(int i) const {
  return impl_->batch[i].feature_point_triangles();
}
template <class I>
std::vector<int> BatchSimulator<I>::contact_triangles(int i) const {
  return impl_->batch[i].contact_triangles();
}
template <class I>
const FrameStats& BatchSimulator<I>::stats(int i) {
  return impl_->batch[i].stats();
}
template <class I>
const std::vector<FrameCounts>& BatchSimulator<I>::counts() {
  return impl_->batch.counts();
}
template <class I>
QualityMetrics BatchSimulator<I>::measure(int i) {
  return impl_->batch[i].measure();
}
template <class I>
double BatchSimulator<I>::last_frame_ms() {
  return impl_->batch.last_frame_ms();
}
template <class I>
void BatchSimulator<I>::synchronize() {
  impl_->batch.backend().synchronize();
}

template class BatchSimulator<Verlet>;
template class BatchSimulator<Xpbd>;
template class Simulator<Verlet, tryon::Lbvh>;
template class Simulator<Xpbd, tryon::Lbvh>;
template class Simulator<Verlet, tryon::BruteForce>;
template class Simulator<Xpbd, tryon::BruteForce>;

}  // namespace cuda
}  // namespace tryon
