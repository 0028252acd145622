#include "rl/onednn_matmul.h"

#include <map>
#include <stdexcept>
#include <tuple>

#include <omp.h>
#include <dnnl.hpp>

namespace wingman::rl {

namespace {

// m, n, k, the transposes, the thread count (a primitive splits its work for
// the threads it was made for) and bf16
using Shape = std::tuple<std::int64_t, std::int64_t, std::int64_t, bool, bool, int, bool>;

struct Primitive {
  dnnl::memory::desc a, b, c;  // the caller's fp32 operands
  dnnl::matmul matmul;
  // bf16: the operands' bf16 copies (same layout) and the reorders that round into them
  dnnl::memory a16, b16;
  dnnl::reorder round_a, round_b;
};

dnnl::matmul::primitive_desc Describe(const dnnl::engine& engine, const Shape& shape, Primitive& out) {
  using dnnl::memory;
  const auto [m, n, k, transpose_a, transpose_b, threads, bf16] = shape;
  // a transposed is stored k x m: the m x k view's strides are (1, m); likewise b.
  const memory::dims a_strides = transpose_a ? memory::dims{1, m} : memory::dims{k, 1};
  const memory::dims b_strides = transpose_b ? memory::dims{1, k} : memory::dims{n, 1};
  out.a = memory::desc({m, k}, memory::data_type::f32, a_strides);
  out.b = memory::desc({k, n}, memory::data_type::f32, b_strides);
  out.c = memory::desc({m, n}, memory::data_type::f32, memory::dims{n, 1});
  if (!bf16) return dnnl::matmul::primitive_desc(dnnl::matmul::desc(out.a, out.b, out.c), engine);
  const memory::desc a16({m, k}, memory::data_type::bf16, a_strides), b16({k, n}, memory::data_type::bf16, b_strides);
  return dnnl::matmul::primitive_desc(dnnl::matmul::desc(a16, b16, out.c), engine);
}

struct Context {
  dnnl::engine engine{dnnl::engine::kind::cpu, 0};
  dnnl::stream stream{engine};
  std::map<Shape, Primitive> primitives;

  Primitive& For(const Shape& shape) {
    auto it = primitives.find(shape);
    if (it != primitives.end()) return it->second;
    Primitive p;
    const dnnl::matmul::primitive_desc described = Describe(engine, shape, p);
    p.matmul = dnnl::matmul(described);
    if (std::get<6>(shape)) {
      p.a16 = dnnl::memory(described.src_desc(), engine);
      p.b16 = dnnl::memory(described.weights_desc(), engine);
      p.round_a = dnnl::reorder(dnnl::reorder::primitive_desc(engine, p.a, engine, described.src_desc()));
      p.round_b = dnnl::reorder(dnnl::reorder::primitive_desc(engine, p.b, engine, described.weights_desc()));
    }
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
                  std::int64_t n, std::int64_t k, int threads, bool bf16) {
  // oneDNN runs on OpenMP's count for this thread, which LibTorch's
  // at::init_num_threads sets to 1 (its own pool runs its operators)
  if (omp_get_max_threads() != threads) omp_set_num_threads(threads);
  try {
    Context& context = ThisThread();
    Primitive& p = context.For({m, n, k, transpose_a, transpose_b, threads, bf16});
    dnnl::memory am(p.a, context.engine, const_cast<float*>(a));
    dnnl::memory bm(p.b, context.engine, const_cast<float*>(b));
    dnnl::memory cm(p.c, context.engine, c);
    if (bf16) {
      p.round_a.execute(context.stream, am, p.a16);
      p.round_b.execute(context.stream, bm, p.b16);
      am = p.a16;
      bm = p.b16;
    }
    p.matmul.execute(context.stream, {{DNNL_ARG_SRC, am}, {DNNL_ARG_WEIGHTS, bm}, {DNNL_ARG_DST, cm}});
    context.stream.wait();
  } catch (const dnnl::error& e) {
    throw std::runtime_error(std::string("oneDNN matmul failed: ") + e.what());
  }
}

std::string OneDnnMatmulKernel(bool bf16) {
  try {
    const dnnl::engine engine(dnnl::engine::kind::cpu, 0);
    Primitive p;
    return Describe(engine, {1024, 1024, 512, false, true, 1, bf16}, p).impl_info_str();
  } catch (const dnnl::error&) {
    return "unavailable";
  }
}

}  // namespace wingman::rl
