#include "rl/onednn_matmul.h"

#include <map>
#include <stdexcept>
#include <tuple>

#include <omp.h>
#include <dnnl.hpp>

namespace wingman::rl {

namespace {

// m, n, k, the transposes and the thread count (a primitive splits its work for
// the threads it was made for)
using Shape = std::tuple<std::int64_t, std::int64_t, std::int64_t, bool, bool, int>;

struct Primitive {
  dnnl::memory::desc a, b, c;
  dnnl::matmul matmul;
};

dnnl::matmul::primitive_desc Describe(const dnnl::engine& engine, const Shape& shape, Primitive& out) {
  using dnnl::memory;
  const auto [m, n, k, transpose_a, transpose_b, threads] = shape;
  // a transposed is stored k x m: the m x k view's strides are (1, m); likewise b.
  out.a = memory::desc({m, k}, memory::data_type::f32, transpose_a ? memory::dims{1, m} : memory::dims{k, 1});
  out.b = memory::desc({k, n}, memory::data_type::f32, transpose_b ? memory::dims{1, k} : memory::dims{n, 1});
  out.c = memory::desc({m, n}, memory::data_type::f32, memory::dims{n, 1});
  return dnnl::matmul::primitive_desc(dnnl::matmul::desc(out.a, out.b, out.c), engine);
}

struct Context {
  dnnl::engine engine{dnnl::engine::kind::cpu, 0};
  dnnl::stream stream{engine};
  std::map<Shape, Primitive> primitives;

  Primitive& For(const Shape& shape) {
    auto it = primitives.find(shape);
    if (it != primitives.end()) return it->second;
    Primitive p;
    p.matmul = dnnl::matmul(Describe(engine, shape, p));
    return primitives.emplace(shape, std::move(p)).first->second;
  }
};

// One per thread: a oneDNN stream is not for two threads at once, and the
// learner's thread is the only one that multiplies.
Context& ThisThread() {
  thread_local Context context;
  return context;
}

}  // namespace

void OneDnnMatmul(const float* a, bool transpose_a, const float* b, bool transpose_b, float* c, std::int64_t m,
                  std::int64_t n, std::int64_t k, int threads) {
  // oneDNN runs on OpenMP's count for this thread, which LibTorch's
  // at::init_num_threads sets to 1 (its own pool runs its operators)
  if (omp_get_max_threads() != threads) omp_set_num_threads(threads);
  try {
    Context& context = ThisThread();
    Primitive& p = context.For({m, n, k, transpose_a, transpose_b, threads});
    dnnl::memory am(p.a, context.engine, const_cast<float*>(a));
    dnnl::memory bm(p.b, context.engine, const_cast<float*>(b));
    dnnl::memory cm(p.c, context.engine, c);
    p.matmul.execute(context.stream, {{DNNL_ARG_SRC, am}, {DNNL_ARG_WEIGHTS, bm}, {DNNL_ARG_DST, cm}});
    context.stream.wait();
  } catch (const dnnl::error& e) {
    throw std::runtime_error(std::string("oneDNN matmul failed: ") + e.what());
  }
}

std::string OneDnnMatmulKernel() {
  try {
    const dnnl::engine engine(dnnl::engine::kind::cpu, 0);
    Primitive p;
    return Describe(engine, {1024, 1024, 512, false, true, 1}, p).impl_info_str();
  } catch (const dnnl::error&) {
    return "unavailable";
  }
}

}  // namespace wingman::rl
