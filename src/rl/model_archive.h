// The container of a model or checkpoint file, checked before LibTorch reads it.
// A .pt file is a zip archive (PyTorch's format: a pickle, tensor records and
// TorchScript); LibTorch trusts its sizes and offsets. This walks the zip's
// directory on the bytes alone — no LibTorch — and refuses anything out of
// bounds, compressed beyond what PyTorch writes, or without a pickle, so that a
// cut, padded or hand-made file gets one clear ModelError. (It does not make a
// .pt file safe: the TorchScript inside is code. Fly only files you trust;
// the shipped ones are checked against models/SHA256SUMS.)
#pragma once

#include <string>
#include <string_view>

namespace wingman::rl {

/// Throws ModelError naming `origin` unless `bytes` is a well-formed zip archive
/// within Wingman's limits that holds a data.pkl record.
void CheckModelArchive(std::string_view bytes, const std::string& origin);

}  // namespace wingman::rl
