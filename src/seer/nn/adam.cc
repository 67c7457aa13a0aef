#include "seer/nn/adam.h"

#include <cmath>

#include "seer/nn/adam_kernel.h"

namespace seer {

namespace {

using torch::optim::AdamOptions;
using torch::optim::AdamParamState;

AdamScalars Scalars(const AdamOptions& o, int64_t step) {
  const double beta1 = std::get<0>(o.betas()), beta2 = std::get<1>(o.betas());
  const double bc1 = 1 - std::pow(beta1, step), bc2 = 1 - std::pow(beta2, step);
  return AdamScalars{static_cast<float>(beta1),       static_cast<float>(1 - beta1),
                     static_cast<float>(beta2),       static_cast<float>(1 - beta2),
                     static_cast<float>(std::sqrt(bc2)), static_cast<float>(o.eps()),
                     static_cast<float>(-(o.lr() / bc1))};
}

// torch::optim::Adam::step's update of one parameter, op for op (libtorch 1.13, adam.cpp).
void TorchUpdate(torch::Tensor& p, torch::Tensor grad, AdamParamState& st, const AdamOptions& o) {
  const double beta1 = std::get<0>(o.betas()), beta2 = std::get<1>(o.betas());
  const double bc1 = 1 - std::pow(beta1, st.step()), bc2 = 1 - std::pow(beta2, st.step());
  if (o.weight_decay() != 0) grad = grad.add(p, o.weight_decay());
  st.exp_avg().mul_(beta1).add_(grad, 1 - beta1);
  st.exp_avg_sq().mul_(beta2).addcmul_(grad, grad, 1 - beta2);
  torch::Tensor denom;
  if (o.amsgrad()) {
    torch::max_out(st.max_exp_avg_sq(), st.exp_avg_sq(), st.max_exp_avg_sq());
    denom = (st.max_exp_avg_sq().sqrt() / std::sqrt(bc2)).add_(o.eps());
  } else {
    denom = (st.exp_avg_sq().sqrt() / std::sqrt(bc2)).add_(o.eps());
  }
  p.addcdiv_(st.exp_avg(), denom, -(o.lr() / bc1));
}

bool Fusable(const torch::Tensor& p, const torch::Tensor& g, const AdamParamState& st,
             const AdamOptions& o) {
  auto ok = [](const torch::Tensor& t) {
    return t.scalar_type() == torch::kFloat32 && t.is_contiguous() && t.device().is_cpu();
  };
  return o.weight_decay() == 0 && !o.amsgrad() && ok(p) && ok(g) && ok(st.exp_avg()) &&
         ok(st.exp_avg_sq()) && g.numel() == p.numel();
}

// The one-pass update against torch's ops on this CPU: sizes that exercise the vector loop and
// its tail, three steps, every bit compared.
bool SelfCheck() {
  if (!CpuHasAvx2Fma()) return false;
  torch::NoGradGuard no_grad;
  const auto gen = at::detail::createCPUGenerator(12345);
  const AdamOptions o = AdamOptions(3e-4).betas({0.9, 0.999});
  for (const int64_t n : {1, 7, 13, 64, 1000}) {
    auto p1 = torch::randn({n}, gen), p2 = p1.clone();
    AdamParamState s1, s2;
    s1.exp_avg(torch::zeros({n})), s1.exp_avg_sq(torch::zeros({n}));
    s2.exp_avg(torch::zeros({n})), s2.exp_avg_sq(torch::zeros({n}));
    for (int64_t t = 1; t <= 3; ++t) {
      const auto g = torch::randn({n}, gen) * (0.1 * t);
      s1.step(t), s2.step(t);
      TorchUpdate(p1, g, s1, o);
      AdamUpdateAvx2(p2.data_ptr<float>(), g.data_ptr<float>(), s2.exp_avg().data_ptr<float>(),
                     s2.exp_avg_sq().data_ptr<float>(), n, Scalars(o, t));
    }
    if (!torch::equal(p1, p2) || !torch::equal(s1.exp_avg(), s2.exp_avg()) ||
        !torch::equal(s1.exp_avg_sq(), s2.exp_avg_sq())) {
      return false;
    }
  }
  return true;
}

}  // namespace

void DropGradients(torch::optim::Optimizer& optimizer) {
  for (auto& group : optimizer.param_groups()) {
    for (auto& p : group.params()) p.mutable_grad().reset();
  }
}

bool FusedAdamActive() {
  static const bool active = SelfCheck();
  return active;
}

torch::Tensor FusedAdam::step(LossClosure closure) {
  torch::NoGradGuard no_grad;
  torch::Tensor loss = {};
  if (closure != nullptr) {
    at::AutoGradMode enable_grad(true);
    loss = closure();
  }
  const bool fused = FusedAdamActive();
  for (auto& group : param_groups_) {
    const auto& o = static_cast<const AdamOptions&>(group.options());
    for (auto& p : group.params()) {
      if (!p.grad().defined()) continue;
      const auto& grad = p.grad();
      TORCH_CHECK(!grad.is_sparse(), "Adam does not support sparse gradients");
      // The state, created as torch::optim::Adam creates it (same key, so save and load agree).
      const std::string key = c10::guts::to_string(p.unsafeGetTensorImpl());
      auto it = state_.find(key);
      if (it == state_.end()) {
        auto st = std::make_unique<AdamParamState>();
        st->step(0);
        st->exp_avg(torch::zeros_like(p, torch::MemoryFormat::Preserve));
        st->exp_avg_sq(torch::zeros_like(p, torch::MemoryFormat::Preserve));
        if (o.amsgrad()) st->max_exp_avg_sq(torch::zeros_like(p, torch::MemoryFormat::Preserve));
        it = state_.emplace(key, std::move(st)).first;
      }
      auto& st = static_cast<AdamParamState&>(*it->second);
      st.step(st.step() + 1);
      if (fused && Fusable(p, grad, st, o)) {
        AdamUpdateAvx2(p.data_ptr<float>(), grad.data_ptr<float>(), st.exp_avg().data_ptr<float>(),
                       st.exp_avg_sq().data_ptr<float>(), p.numel(), Scalars(o, st.step()));
      } else {
        TorchUpdate(p, grad, st, o);
      }
    }
  }
  return loss;
}

}  // namespace seer
