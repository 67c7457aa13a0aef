#include "seer/qhat/conservative_critic.h"

#include <cmath>

#include "seer/core/error.h"
#include "seer/nn/adam.h"
#include "seer/nn/init.h"

namespace seer {

namespace {

using torch::autograd::AutogradContext;
using torch::autograd::variable_list;

// The loss as one autograd node, in double precision over the batch (the composition is seven
// tensor ops forward and as many backward on [B]): L = (1/B) Σ exp(z) − z − 1 and
// ∂L/∂v = −(exp(z) − 1) / (β B) where (q − v)/β ≤ max_z, 0 where the clip holds (as clamp_max's
// backward). Also counts the clipped rows (z_clipped).
struct GumbelFunction : public torch::autograd::Function<GumbelFunction> {
  static torch::Tensor forward(AutogradContext* ctx, torch::Tensor q, torch::Tensor v,
                               double beta, double max_z, int64_t* clipped) {
    SEER_CHECK(q.dim() == 1 && v.dim() == 1 && q.size(0) == v.size(0) &&
               q.scalar_type() == torch::kFloat32 && v.scalar_type() == torch::kFloat32)
        << "GumbelRegressionLoss: q and v must be float [B] of one size";
    const auto qc = q.contiguous(), vc = v.contiguous();
    const int64_t B = qc.size(0);
    auto dv = torch::empty({B}, vc.options());  // ∂L/∂v, for the backward
    const float* pq = qc.data_ptr<float>();
    const float* pv = vc.data_ptr<float>();
    float* pd = dv.data_ptr<float>();
    double sum = 0;
    int64_t n_clipped = 0;
    for (int64_t i = 0; i < B; ++i) {
      const double x = (static_cast<double>(pq[i]) - pv[i]) / beta;
      const bool clip = x > max_z;
      const double z = clip ? max_z : x;
      const double ez = std::exp(z);
      sum += ez - z - 1.0;
      pd[i] = clip ? 0.0f : static_cast<float>(-(ez - 1.0) / (beta * static_cast<double>(B)));
      n_clipped += x >= max_z;
    }
    if (clipped) *clipped = n_clipped;
    ctx->save_for_backward({dv});
    return torch::full({}, static_cast<float>(sum / static_cast<double>(B)), vc.options());
  }

  static variable_list backward(AutogradContext* ctx, variable_list grad_output) {
    const auto dv = ctx->get_saved_variables()[0];
    return {torch::Tensor(), dv * grad_output[0], torch::Tensor(), torch::Tensor(),
            torch::Tensor()};
  }
};

torch::Tensor Gumbel(const torch::Tensor& q, const torch::Tensor& v, double beta, double max_z,
                     int64_t* clipped) {
  return GumbelFunction::apply(q.detach(), v, beta, max_z, clipped);
}

double Mean(const torch::Tensor& t) {
  const auto c = t.contiguous();
  const float* p = c.data_ptr<float>();
  double s = 0;
  for (int64_t i = 0; i < c.numel(); ++i) s += p[i];
  return c.numel() > 0 ? s / static_cast<double>(c.numel()) : 0.0;
}

}  // namespace

torch::Tensor GumbelRegressionLoss(const torch::Tensor& q, const torch::Tensor& v, double beta,
                                   double max_z) {
  return Gumbel(q, v, beta, max_z, nullptr);
}

torch::Tensor LogMeanExp(const torch::Tensor& q, double beta) {
  return beta * (torch::logsumexp(q / beta, 0) - std::log(static_cast<double>(q.size(0))));
}

ConservativeCritic::ConservativeCritic(int64_t obs_size, int64_t act_size,
                                       ConservativeCriticConfig config, Rng& rng,
                                       const ModuleInit& init)
    : config_(config) {
  SEER_CHECK(config_.beta > 0) << "ConservativeCritic: β must be positive";
  q_ = Mlp(MlpOptions{.input = obs_size + act_size, .output = 1, .hidden = config_.hidden,
                      .depth = config_.depth, .vector_output = true});
  const MlpOptions vo{.input = obs_size, .output = 1, .hidden = config_.hidden,
                      .depth = config_.depth, .vector_output = true};
  v_ = Mlp(vo);
  v_target_ = Mlp(vo);
  const ModuleInit& draw = init ? init : ModuleInit(InitFanInUniform);
  draw(*q_, rng);
  draw(*v_, rng);
  HardUpdate(*v_target_, *v_);
  for (auto& p : v_target_->parameters()) p.requires_grad_(false);
  q_opt_ = std::make_unique<FusedAdam>(q_->parameters(), torch::optim::AdamOptions(config_.q_lr));
  v_opt_ = std::make_unique<FusedAdam>(v_->parameters(), torch::optim::AdamOptions(config_.v_lr));
  SetTrainable(false);
}

void ConservativeCritic::SetTrainable(bool on) {
  for (auto& p : q_->parameters()) p.requires_grad_(on);
  for (auto& p : v_->parameters()) p.requires_grad_(on);
}

std::map<std::string, double> ConservativeCritic::Update(const ReplayBatch& b) {
  std::map<std::string, double> s;
  SetTrainable(true);
  try {
    const auto x = torch::cat({b.obs, b.action}, 1);
    // Q_ξ(s, a) once, with its graph: the V step reads it detached, and the Q step's loss is
    // taken on it after the V step, which leaves Q_ξ's parameters as they were (the same values
    // as a second forward pass, without its cost).
    const auto q = q_->forward(x).squeeze(1);
    const auto q_sa_fixed = q.detach();
    // V_ξ: Gumbel regression towards T^β Q_ξ on the stored (s, a).
    const auto v = v_->forward(b.obs).squeeze(1);
    int64_t clipped = 0;
    const auto v_loss = Gumbel(q_sa_fixed, v, config_.beta, config_.max_z, &clipped);
    DropGradients(*v_opt_);  // V_ξ's and Q_ξ's losses reach every parameter
    v_loss.backward();
    v_opt_->step();
    // Q_ξ: regression to r̂ + γ · not_done · V̄_ξ(s′).
    torch::Tensor target;
    {
      torch::NoGradGuard ng;
      target = b.reward + config_.gamma * b.not_done * v_target_->forward(b.next_obs).squeeze(1);
    }
    const auto q_loss = torch::mse_loss(q, target);
    DropGradients(*q_opt_);
    q_loss.backward();
    q_opt_->step();
    SoftUpdate(*v_target_, *v_, config_.tau);
    s["v_loss"] = v_loss.item<double>();
    s["q_loss"] = q_loss.item<double>();
    s["q_mean"] = Mean(q_sa_fixed);
    s["v_mean"] = Mean(v.detach());
    s["z_clipped"] = static_cast<double>(clipped) / static_cast<double>(q_sa_fixed.size(0));
  } catch (...) {
    SetTrainable(false);
    throw;
  }
  SetTrainable(false);
  return s;
}

torch::Tensor ConservativeCritic::Q(const torch::Tensor& obs, const torch::Tensor& act) {
  return q_->forward(torch::cat({obs, act}, 1)).squeeze(1);
}

torch::Tensor ConservativeCritic::V(const torch::Tensor& obs) {
  torch::NoGradGuard ng;
  return v_->forward(obs).squeeze(1);
}

void ConservativeCritic::Save(ArchiveWriter& ar, const std::string& prefix) const {
  ar.Put(prefix + "nets", SaveModules({{"q", q_.ptr().get()}, {"v", v_.ptr().get()},
                                       {"v_target", v_target_.ptr().get()}},
                                      {{"q_opt", q_opt_.get()}, {"v_opt", v_opt_.get()}}));
}

void ConservativeCritic::Load(const ArchiveReader& ar, const std::string& prefix) {
  LoadModules(ar.Get(prefix + "nets"), "conservative critic",
              {{"q", q_.ptr().get()}, {"v", v_.ptr().get()}, {"v_target", v_target_.ptr().get()}},
              {{"q_opt", q_opt_.get()}, {"v_opt", v_opt_.get()}});
  for (auto& g : q_opt_->param_groups()) static_cast<torch::optim::AdamOptions&>(g.options()).lr(config_.q_lr);
  for (auto& g : v_opt_->param_groups()) static_cast<torch::optim::AdamOptions&>(g.options()).lr(config_.v_lr);
  SetTrainable(false);
  for (auto& p : v_target_->parameters()) p.requires_grad_(false);
}

}  // namespace seer
