// The optimizer's step: Adam fused into one pass per parameter, and the gradient
// norm that clipping scales by.
#pragma once

#include <torch/torch.h>

#include "rl/q_network.h"

namespace wingman::rl {

/// One step of `adam` (no AMSGrad, no weight decay) with LibTorch's arithmetic and
/// its state tensors (so checkpoints are unchanged), in one pass over each
/// parameter instead of LibTorch's six: the same result to float rounding.
/// With `grad_scale`, every gradient is scaled by it first (gradient clipping in
/// the same pass); the gradient tensors themselves are left as they are.
void FusedAdamStep(torch::optim::Adam& adam, float grad_scale = 1.0f);

/// The Euclidean norm of all the network's gradients together (as clip_grad_norm_ takes it).
double GradientNorm(const QNetwork& network);

}  // namespace wingman::rl
