#include "rl/mlp_pass.h"

#include <algorithm>

#include <ATen/Parallel.h>

#include "rl/dense_layer.h"
#include "rl/onednn_matmul.h"

namespace wingman::rl {

namespace {

// `buffer` as a rows x cols float tensor, reallocated only when the shape changes.
torch::Tensor& Shaped(torch::Tensor& buffer, std::int64_t rows, std::int64_t cols) {
  if (!buffer.defined() || buffer.size(0) != rows || buffer.size(1) != cols) buffer = torch::empty({rows, cols});
  return buffer;
}

// out += bias (per column), then ReLU when `relu`: one pass over the product
// (addmm would first copy the broadcast bias into it, and ReLU make a second).
void AddBias(torch::Tensor& out, const torch::Tensor& bias, bool relu) {
  float* o = out.data_ptr<float>();
  const float* b = bias.data_ptr<float>();
  const std::int64_t cols = out.size(1);
  at::parallel_for(0, out.size(0), std::max<std::int64_t>(1, (1 << 16) / cols),
                   [&](std::int64_t begin, std::int64_t end) {
                     for (std::int64_t r = begin; r < end; ++r) {
                       float* row = o + r * cols;
                       if (relu) {
                         for (std::int64_t c = 0; c < cols; ++c) row[c] = std::max(row[c] + b[c], 0.0f);
                       } else {
                         for (std::int64_t c = 0; c < cols; ++c) row[c] += b[c];
                       }
                     }
                   });
}

// out = op(a) op(b) on the chosen GEMM; every operand dense and row-major.
void Multiply(config::Gemm gemm, bool bf16, const torch::Tensor& a, bool transpose_a, const torch::Tensor& b,
              bool transpose_b, torch::Tensor& out) {
  if (gemm == config::Gemm::kBlas) {
    TORCH_CHECK(!bf16, "MlpPass: bf16 products run on oneDNN only");
    at::mm_out(out, transpose_a ? a.t() : a, transpose_b ? b.t() : b);
    return;
  }
  TORCH_CHECK(a.is_contiguous() && b.is_contiguous() && out.is_contiguous(), "MlpPass: oneDNN needs dense operands");
  const std::int64_t k = transpose_a ? a.size(0) : a.size(1);
  OneDnnMatmul(a.data_ptr<float>(), transpose_a, b.data_ptr<float>(), transpose_b, out.data_ptr<float>(), out.size(0),
               out.size(1), k, at::get_num_threads(), bf16);
}

// A layer this narrow (the 15 action values) runs rl::DenseLayer, which reads
// its weights from L1 once per four rows, where OpenBLAS packs the whole wide
// input for it. The other narrow products (the 13-wide input layer, the backward
// pass's) stay on the GEMM: our own AVX2 kernels for them were no quicker in a trial
// outside the repository.
constexpr std::int64_t kNarrow = 32;

// out = in Wᵀ + b, then ReLU when `relu`.
void LayerForward(config::Gemm gemm, bool bf16, const torch::Tensor& weight, const torch::Tensor& bias,
                  const torch::Tensor& in, torch::Tensor& out, bool relu) {
  if (weight.size(0) > kNarrow) {
    Multiply(gemm, bf16, in, false, weight, true, out);  // torch::nn::Linear's product, into the kept buffer
    AddBias(out, bias, relu);
    return;
  }
  TORCH_CHECK(weight.is_contiguous() && in.is_contiguous(), "MlpPass: the narrow layer's kernel needs contiguous rows");
  const auto width = static_cast<std::size_t>(weight.size(0)), inputs = static_cast<std::size_t>(weight.size(1));
  const float* x = in.data_ptr<float>();
  float* y = out.data_ptr<float>();
  at::parallel_for(0, in.size(0), 64, [&](std::int64_t begin, std::int64_t end) {
    const auto first = static_cast<std::size_t>(begin);
    DenseLayer(weight.data_ptr<float>(), bias.data_ptr<float>(), inputs, width, x + first * inputs,
               static_cast<std::size_t>(end - begin), y + first * width, relu);
  });
}

// ReLU's backward in place: the gradient is zero where the layer's output was
// (the same rule as LibTorch's threshold_backward on the ReLU's result).
void MaskWhereOff(torch::Tensor& delta, const torch::Tensor& activation) {
  float* d = delta.data_ptr<float>();
  const float* a = activation.data_ptr<float>();
  at::parallel_for(0, delta.numel(), 1 << 16, [&](std::int64_t begin, std::int64_t end) {
    for (std::int64_t i = begin; i < end; ++i) d[i] = a[i] > 0.0f ? d[i] : 0.0f;
  });
}

// The parameter's gradient tensor (a handle shares the parameter's), made on first use.
torch::Tensor GradientOf(torch::Tensor parameter) {
  if (!parameter.grad().defined()) parameter.mutable_grad() = torch::empty_like(parameter);
  return parameter.grad();
}

}  // namespace

void MlpPass::RunLayers(QNetworkImpl& net, const torch::Tensor& observations, std::vector<torch::Tensor>& outputs) {
  torch::NoGradGuard no_grad;
  const auto& layers = net.layers();
  outputs.resize(layers.size());
  const torch::Tensor* in = &observations;
  for (std::size_t i = 0; i < layers.size(); ++i) {
    const torch::Tensor& weight = layers[i]->weight;
    torch::Tensor& out = Shaped(outputs[i], observations.size(0), weight.size(0));
    LayerForward(gemm_, bf16_, weight, layers[i]->bias, *in, out, /*relu=*/i + 1 < layers.size());
    in = &out;
  }
}

const torch::Tensor& MlpPass::Evaluate(QNetworkImpl& net, const torch::Tensor& observations, int slot) {
  TORCH_CHECK(slot == 0 || slot == 1, "MlpPass::Evaluate: slot ", slot, " (expected 0 or 1)");
  RunLayers(net, observations.contiguous(), scratch_[slot]);
  return scratch_[slot].back();
}

const torch::Tensor& MlpPass::Forward(QNetworkImpl& net, const torch::Tensor& observations) {
  input_ = observations.contiguous();  // the kernels read raw rows
  RunLayers(net, input_, activations_);
  return activations_.back();
}

void MlpPass::Backward(QNetworkImpl& net, const torch::Tensor& grad_q) {
  torch::NoGradGuard no_grad;
  const auto& layers = net.layers();
  const std::int64_t rows = input_.size(0);
  deltas_.resize(layers.size());
  torch::Tensor delta = grad_q.contiguous();
  for (std::size_t i = layers.size(); i-- > 0;) {
    const torch::Tensor& in = i == 0 ? input_ : activations_[i - 1];
    torch::Tensor weight_grad = GradientOf(layers[i]->weight), bias_grad = GradientOf(layers[i]->bias);
    Multiply(gemm_, bf16_, delta, true, in, false, weight_grad);
    at::sum_out(bias_grad, delta, {0});
    if (i == 0) break;
    torch::Tensor& next = Shaped(deltas_[i], rows, in.size(1));
    Multiply(gemm_, bf16_, delta, false, layers[i]->weight, false, next);
    MaskWhereOff(next, in);
    delta = next;
  }
}

}  // namespace wingman::rl
