// The one-pass Adam update of FusedAdam (adam.h), torch-free: compiled for AVX2 + FMA
// (adam_kernel.cc), called only where the CPU has both and the start-up self-check passed.
#pragma once

#include <cstdint>

namespace seer {

// Scalars of one Adam step, as libtorch 1.13's Adam::step rounds them to float.
struct AdamScalars {
  float beta1;           // β₁
  float one_m_beta1;     // 1 − β₁
  float beta2;           // β₂
  float one_m_beta2;     // 1 − β₂
  float sqrt_bc2;        // √(1 − β₂^t)
  float eps;             // ε
  float neg_step_size;   // −lr / (1 − β₁^t)
};

// For i < n, in the order and roundings of torch's ops (exp_avg.mul_(β₁).add_(g, 1 − β₁);
// exp_avg_sq.mul_(β₂).addcmul_(g, g, 1 − β₂); denom = √v / √bc2 + ε; p.addcdiv_(m, denom,
// −step)), with FMA where torch's AVX2 kernels use one (add with alpha, addcmul):
//   m ← fma(g, 1 − β₁, m·β₁);  v ← fma((1 − β₂)·g, g, v·β₂);  p ← p + (−step·m) / (√v / √bc2 + ε).
bool CpuHasAvx2Fma();
void AdamUpdateAvx2(float* p, const float* g, float* m, float* v, int64_t n, const AdamScalars& s);

// The Polyak average of a target network, in the roundings of torch's
// target.mul_(1 − τ).add_(source, τ) (the same pair of ops as Adam's first moment):
//   target ← fma(source, τ, target · (1 − τ)), for i < n.
void SoftUpdateAvx2(float* target, const float* source, int64_t n, float keep, float tau);

}  // namespace seer
