#include "seer/qhat/conservative_critic.h"

#include <cmath>

#include "seer/core/error.h"
#include "seer/nn/adam.h"
#include "seer/nn/init.h"

namespace seer {

namespace {

double Mean(const torch::Tensor& t) {
  const auto c = t.contiguous();
  const float* p = c.data_ptr<float>();
  double s = 0;
  for (int64_t i = 0; i < c.numel(); ++i) s += p[i];
  return c.numel() > 0 ? s / static_cast<double>(c.numel()) : 0.0;
}

}  // namespace

// The float composition, op by op. ad4105e's single autograd node in double precision (other
// last bits) was undone with Q_ξ/V_ξ's vector outputs: results/learning-unchanged PLAN change 5.
torch::Tensor GumbelRegressionLoss(const torch::Tensor& q, const torch::Tensor& v, double beta,
                                   double max_z) {
  const auto z = ((q.detach() - v) / beta).clamp_max(max_z);
  return (torch::exp(z) - z - 1.0).mean();
}

torch::Tensor LogMeanExp(const torch::Tensor& q, double beta) {
  return beta * (torch::logsumexp(q / beta, 0) - std::log(static_cast<double>(q.size(0))));
}

ConservativeCritic::ConservativeCritic(int64_t obs_size, int64_t act_size,
                                       ConservativeCriticConfig config, Rng& rng,
                                       const ModuleInit& init)
    : config_(config) {
  SEER_CHECK(config_.beta > 0) << "ConservativeCritic: β must be positive";
  // One-output layers as GEMMs (not MlpOptions::vector_output, which SAC's critics use):
  // results/learning-unchanged PLAN change 5.
  q_ = Mlp(MlpOptions{
      .input = obs_size + act_size, .output = 1, .hidden = config_.hidden, .depth = config_.depth});
  const MlpOptions vo{
      .input = obs_size, .output = 1, .hidden = config_.hidden, .depth = config_.depth};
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
    const auto v_loss = GumbelRegressionLoss(q_sa_fixed, v, config_.beta, config_.max_z);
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
    s["z_clipped"] = ((q_sa_fixed - v.detach()) / config_.beta >= config_.max_z)
                         .to(torch::kFloat)
                         .mean()
                         .item<double>();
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
  ar.Put(prefix + "nets",
         SaveModules(
             {{"q", q_.ptr().get()}, {"v", v_.ptr().get()}, {"v_target", v_target_.ptr().get()}},
             {{"q_opt", q_opt_.get()}, {"v_opt", v_opt_.get()}}));
}

void ConservativeCritic::Load(const ArchiveReader& ar, const std::string& prefix) {
  LoadModules(ar.Get(prefix + "nets"), "conservative critic",
              {{"q", q_.ptr().get()}, {"v", v_.ptr().get()}, {"v_target", v_target_.ptr().get()}},
              {{"q_opt", q_opt_.get()}, {"v_opt", v_opt_.get()}});
  for (auto& g : q_opt_->param_groups())
    static_cast<torch::optim::AdamOptions&>(g.options()).lr(config_.q_lr);
  for (auto& g : v_opt_->param_groups())
    static_cast<torch::optim::AdamOptions&>(g.options()).lr(config_.v_lr);
  SetTrainable(false);
  for (auto& p : v_target_->parameters()) p.requires_grad_(false);
}

}  // namespace seer
