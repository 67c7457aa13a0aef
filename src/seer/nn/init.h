// Parameter initialisation from the run's seer::Rng (never torch's global generator).
#pragma once

#include <torch/torch.h>

#include <span>
#include <string>
#include <utility>
#include <vector>

#include "seer/core/rng.h"

namespace seer {

// PyTorch's default initialisation of Linear and Conv2d layers — weights and biases uniform in
// ±1/sqrt(fan_in) — drawn from a generator seeded by `rng`, for every such layer in `module`.
void InitFanInUniform(torch::nn::Module& module, Rng& rng);

// Copies every parameter and buffer of `from` into `to` (hard target update).
void HardUpdate(torch::nn::Module& to, const torch::nn::Module& from);
// target ← (1 − τ) target + τ source, parameter by parameter (soft target update): one pass
// over each float tensor where that gives the bits of torch's target.mul_(1 − τ).add_(source, τ)
// on this CPU (FusedSoftUpdateActive: AVX2 + FMA and a start-up self-check), those two ops
// otherwise.
void SoftUpdate(torch::nn::Module& target, const torch::nn::Module& source, double tau);
bool FusedSoftUpdateActive();

// Orthogonal weights (gain 1) and zero biases for every Linear layer of `module` (B_Pref's
// weight_init), drawn from a torch generator seeded from `rng`: QR of a standard normal matrix,
// columns sign-corrected by diag(R) so the result is Haar-distributed.
void InitOrthogonal(torch::nn::Module& module, Rng& rng);

// Serializes a module's parameters, or modules + optimizers, to bytes (torch archives).
std::vector<uint8_t> SaveModules(const std::vector<std::pair<std::string, torch::nn::Module*>>& m,
                                 const std::vector<std::pair<std::string, torch::optim::Optimizer*>>& o);
// Loads what SaveModules wrote; throws seer::Error (naming `what`) on mismatch.
void LoadModules(std::span<const uint8_t> data, const std::string& what,
                 const std::vector<std::pair<std::string, torch::nn::Module*>>& m,
                 const std::vector<std::pair<std::string, torch::optim::Optimizer*>>& o);

}  // namespace seer
