// One ReLU-MLP layer over many rows with the weights as LibTorch holds them, for
// the learner's narrow output layer (rl::MlpPass). Policies fly rl::DenseMlp.
#pragma once

#include <cstddef>

namespace wingman::rl {

/// One layer over `rows` inputs (row-major, rows x in) with the weights as
/// LibTorch holds them: y = x Wᵀ + bias, then ReLU when `relu` (W row-major,
/// out x in). The weights are read once per four rows, so it is quick where they
/// stay in L1 (a narrow layer); the learner's passes use it for the 15-wide
/// output layer. AVX2 + FMA when the CPU has them.
void DenseLayer(const float* weight, const float* bias, std::size_t in, std::size_t out, const float* x,
                std::size_t rows, float* y, bool relu);

}  // namespace wingman::rl
