// Compiled with -mavx2 -mfma -ffp-contract=off (src/seer/nn/CMakeLists.txt): the only FMAs are
// the explicit std::fma calls, so the vectorised loop rounds exactly as the scalar one.
#include "seer/nn/adam_kernel.h"

#include <cmath>

namespace seer {

bool CpuHasAvx2Fma() { return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma"); }

void AdamUpdateAvx2(float* __restrict p, const float* __restrict g, float* __restrict m,
                    float* __restrict v, int64_t n, const AdamScalars& s) {
  const AdamScalars c = s;
  for (int64_t i = 0; i < n; ++i) {
    const float gi = g[i];
    const float mi = std::fma(gi, c.one_m_beta1, m[i] * c.beta1);
    const float vi = std::fma(c.one_m_beta2 * gi, gi, v[i] * c.beta2);
    const float denom = std::sqrt(vi) / c.sqrt_bc2 + c.eps;
    p[i] = p[i] + (c.neg_step_size * mi) / denom;
    m[i] = mi;
    v[i] = vi;
  }
}

void SoftUpdateAvx2(float* __restrict target, const float* __restrict source, int64_t n,
                    float keep, float tau) {
  for (int64_t i = 0; i < n; ++i) target[i] = std::fma(source[i], tau, target[i] * keep);
}

}  // namespace seer
