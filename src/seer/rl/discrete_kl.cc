#include "seer/rl/discrete_kl.h"

#include <cmath>
#include <limits>
#include <vector>

#include "seer/core/error.h"

namespace seer {
namespace {

using torch::autograd::AutogradContext;
using torch::autograd::tensor_list;

// The mean KL over the valid rows (0 when none) and its gradient in the logits, [B, A] (scaled
// for the mean and the temperature), into *grad. Inputs are read, never differentiated.
struct KlPass {
  static float Run(const torch::Tensor& logits, const torch::Tensor& q_hat,
                   const torch::Tensor& mask, const torch::Tensor& valid, bool reverse,
                   double temperature, torch::Tensor* grad) {
    const int64_t B = logits.size(0), A = logits.size(1);
    const auto x = logits.contiguous(), y = q_hat.contiguous();
    const auto m = mask.contiguous(), v = valid.contiguous();
    const float* px = x.data_ptr<float>();
    const float* py = y.data_ptr<float>();
    const bool* pm = m.data_ptr<bool>();
    const bool* pv = v.data_ptr<bool>();
    const float inv_t = static_cast<float>(1.0 / temperature);

    // Shifted logits z' = z − max z and ẑ' = ẑ − max ẑ over ∂A(s) of each valid row (−∞
    // elsewhere, so that their exponentials are 0), then all exponentials in one vectorised
    // torch call. Both buffers are the thread's own and reused across calls.
    thread_local std::vector<float> shifted_buf, exp_buf;
    shifted_buf.resize(2 * B * A);
    exp_buf.resize(2 * B * A);
    float* sz = shifted_buf.data();
    float* sh = sz + B * A;
    constexpr float kNegInf = -std::numeric_limits<float>::infinity();
    const float kOff[2] = {kNegInf, 0.0f};  // indexed by "a ∈ ∂A(s)"
    thread_local std::vector<float> row_shift;  // max z − max ẑ per row
    row_shift.assign(B, 0.0f);
    int64_t n_valid = 0;
    for (int64_t b = 0; b < B; ++b) {
      const float *xr = px + b * A, *yr = py + b * A;
      const bool* mr = pm + b * A;
      float *zr = sz + b * A, *hr = sh + b * A;
      if (!pv[b]) {
        std::fill(zr, zr + A, kNegInf);
        std::fill(hr, hr + A, kNegInf);
        continue;
      }
      ++n_valid;
      // Branch-free (∂A(s) is irregular, branches on it mispredict): off-∂A entries get −∞
      // added.
      float mz = kNegInf, mh = kNegInf;
#pragma omp simd reduction(max : mz, mh)
      for (int64_t a = 0; a < A; ++a) {
        mz = std::max(mz, xr[a] * inv_t + kOff[mr[a]]);
        mh = std::max(mh, yr[a] * inv_t + kOff[mr[a]]);
      }
#pragma omp simd
      for (int64_t a = 0; a < A; ++a) {
        zr[a] = xr[a] * inv_t - mz + kOff[mr[a]];
        hr[a] = yr[a] * inv_t - mh + kOff[mr[a]];
      }
      if (mz == kNegInf) {  // ∂A(s) empty: KL 0, no gradient (below)
        std::fill(zr, zr + A, kNegInf);
        std::fill(hr, hr + A, kNegInf);
        continue;
      }
      row_shift[b] = mz - mh;
    }
    *grad = torch::empty({B, A});
    float* g = grad->data_ptr<float>();
    if (n_valid == 0) {
      grad->zero_();
      return 0.0f;
    }
    {
      const auto in = torch::from_blob(sz, {2 * B * A});
      auto out = torch::from_blob(exp_buf.data(), {2 * B * A});
      torch::exp_out(out, in);
    }
    const float* ez = exp_buf.data();
    const float* eh = ez + B * A;

    // Per row, with p = e^{z'} / Σ e^{z'}, q likewise and ℓ = log p − log q on ∂A(s) (0 off
    // it, where p = q = 0): the KL and its gradient (header), scaled by 1 / (n_valid · T) for
    // the mean over rows and the temperature.
    double kl_sum = 0.0;
    const float scale = static_cast<float>(1.0 / (static_cast<double>(n_valid) * temperature));
    for (int64_t b = 0; b < B; ++b) {
      float* gr = g + b * A;
      if (!pv[b]) {
        std::fill(gr, gr + A, 0.0f);
        continue;
      }
      const bool* mr = pm + b * A;
      const float *ezr = ez + b * A, *ehr = eh + b * A;
      float s_z = 0.0f, s_h = 0.0f;
#pragma omp simd reduction(+ : s_z, s_h)
      for (int64_t a = 0; a < A; ++a) {
        s_z += ezr[a];
        s_h += ehr[a];
      }
      if (s_z == 0.0f) {  // ∂A(s) empty: KL 0, no gradient
        std::fill(gr, gr + A, 0.0f);
        continue;
      }
      // ℓ = (x − y)/T − (max z − max ẑ) − (log Σ e^{z'} − log Σ e^{ẑ'}) from finite values,
      // times the membership 0/1.
      const float c = row_shift[b] + (std::log(s_z) - std::log(s_h));
      const float inv_sz = 1.0f / s_z, inv_sh = 1.0f / s_h;
      const float *xr = px + b * A, *yr = py + b * A;
      float kl = 0.0f;
#pragma omp simd reduction(+ : kl)
      for (int64_t a = 0; a < A; ++a) {
        const float l = static_cast<float>(mr[a]) * ((xr[a] - yr[a]) * inv_t - c);
        kl += (reverse ? -ehr[a] * inv_sh : ezr[a] * inv_sz) * l;
      }
#pragma omp simd
      for (int64_t a = 0; a < A; ++a) {
        const float p = ezr[a] * inv_sz;
        const float l = static_cast<float>(mr[a]) * ((xr[a] - yr[a]) * inv_t - c);
        gr[a] = scale * (reverse ? p - ehr[a] * inv_sh : p * (l - kl));
      }
      kl_sum += kl;
    }
    return static_cast<float>(kl_sum / static_cast<double>(n_valid));
  }

};

// One autograd node: the forward computes every valid row's KL and its gradient with respect to
// the logits; the backward scales that saved gradient by the incoming one.
class DiscreteKlFunction : public torch::autograd::Function<DiscreteKlFunction> {
 public:
  static torch::Tensor forward(AutogradContext* ctx, const torch::Tensor& logits,
                               const torch::Tensor& q_hat, const torch::Tensor& mask,
                               const torch::Tensor& valid, bool reverse, double temperature) {
    torch::Tensor grad;
    const float kl = KlPass::Run(logits, q_hat, mask, valid, reverse, temperature, &grad);
    ctx->save_for_backward({grad});
    return torch::full({}, kl);
  }

  // First-order only: the saved gradient is a constant, so a double backward through the KL
  // would be zero (nothing takes one: MRN's virtual step differentiates the critic's TD loss).
  static tensor_list backward(AutogradContext* ctx, tensor_list grad_out) {
    const auto grad = ctx->get_saved_variables()[0];
    return {grad * grad_out[0], torch::Tensor(), torch::Tensor(), torch::Tensor(),
            torch::Tensor(), torch::Tensor()};
  }
};

// td + η · KL as one autograd node (DiscreteKlPenalty): the same float operations, in the same
// order, as `td + eta * DiscreteKl(...)` forward, and as their Add, Mul and KL backward nodes.
class KlPenaltyFunction : public torch::autograd::Function<KlPenaltyFunction> {
 public:
  static torch::Tensor forward(AutogradContext* ctx, const torch::Tensor& td,
                               const torch::Tensor& logits, const torch::Tensor& q_hat,
                               const torch::Tensor& mask, const torch::Tensor& valid, bool reverse,
                               double temperature, double eta, float* kl_out) {
    torch::Tensor grad;
    const float kl = KlPass::Run(logits, q_hat, mask, valid, reverse, temperature, &grad);
    if (kl_out) *kl_out = kl;
    // fl(td + fl(kl · fl(η))): torch's float ops on a 0-dim tensor and a Scalar.
    const float weighted = kl * static_cast<float>(eta);
    ctx->save_for_backward({grad});
    ctx->saved_data["eta"] = eta;
    return torch::full({}, td.item<float>() + weighted);
  }

  static tensor_list backward(AutogradContext* ctx, tensor_list grad_out) {
    const auto grad = ctx->get_saved_variables()[0];
    const double eta = ctx->saved_data["eta"].toDouble();
    // Add's backward passes the gradient to td; Mul's scales it by η for the KL, whose node
    // scales its saved gradient by that.
    return {grad_out[0], grad * (grad_out[0] * eta), torch::Tensor(), torch::Tensor(),
            torch::Tensor(), torch::Tensor(), torch::Tensor(), torch::Tensor(), torch::Tensor()};
  }
};

}  // namespace

namespace {

void CheckKlInputs(const torch::Tensor& logits, const torch::Tensor& q_hat,
                   const torch::Tensor& mask, const torch::Tensor& valid, double temperature) {
  SEER_CHECK(logits.dim() == 2 && q_hat.sizes() == logits.sizes() &&
             mask.sizes() == logits.sizes() && valid.dim() == 1 &&
             valid.size(0) == logits.size(0))
      << "DiscreteKl: logits, q_hat and mask must be [B, A] and valid [B]";
  SEER_CHECK(logits.scalar_type() == torch::kFloat32 && q_hat.scalar_type() == torch::kFloat32 &&
             mask.scalar_type() == torch::kBool && valid.scalar_type() == torch::kBool)
      << "DiscreteKl: float32 logits and q_hat, bool mask and valid";
  SEER_CHECK(temperature > 0) << "DiscreteKl: temperature must be > 0";
}

}  // namespace

torch::Tensor DiscreteKl(const torch::Tensor& logits, const torch::Tensor& q_hat,
                         const torch::Tensor& mask, const torch::Tensor& valid, bool reverse,
                         double temperature) {
  CheckKlInputs(logits, q_hat, mask, valid, temperature);
  return DiscreteKlFunction::apply(logits, q_hat, mask, valid, reverse, temperature);
}

torch::Tensor DiscreteKlPenalty(const torch::Tensor& td, const torch::Tensor& logits,
                               const torch::Tensor& q_hat, const torch::Tensor& mask,
                               const torch::Tensor& valid, bool reverse, double temperature,
                               double eta, double* kl) {
  SEER_CHECK(td.dim() == 0 && td.scalar_type() == torch::kFloat32)
      << "DiscreteKlPenalty: td must be a float scalar";
  CheckKlInputs(logits, q_hat, mask, valid, temperature);
  float value = 0.0f;
  auto out = KlPenaltyFunction::apply(td, logits, q_hat, mask, valid, reverse, temperature, eta,
                                      &value);
  if (kl) *kl = value;
  return out;
}

torch::Tensor DiscreteKlReference(const torch::Tensor& logits, const torch::Tensor& q_hat,
                                  const torch::Tensor& mask, const torch::Tensor& valid,
                                  bool reverse, double temperature) {
  const auto rows = valid.nonzero().squeeze(1);
  if (rows.numel() == 0) return logits.sum() * 0.0;
  const auto m = mask.index_select(0, rows);
  const double neg = -1e9;  // masked logits: probability 0, finite to keep gradients clean
  const auto z = (logits / temperature).index_select(0, rows).masked_fill(~m, neg);
  const auto zh = (q_hat / temperature).index_select(0, rows).masked_fill(~m, neg);
  const auto logp = torch::log_softmax(z, 1), logq = torch::log_softmax(zh, 1);
  const auto mf = m.to(torch::kFloat32);
  const auto kl = reverse ? (logq.exp() * (logq - logp) * mf).sum(1)
                          : (logp.exp() * (logp - logq) * mf).sum(1);
  return kl.mean();
}

}  // namespace seer
