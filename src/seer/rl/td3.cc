#include "seer/rl/td3.h"

#include <algorithm>
#include <cmath>

#include "seer/core/bytes.h"
#include "seer/core/error.h"
#include "seer/nn/adam.h"
#include "seer/nn/init.h"
#include "seer/rl/dqn.h"

namespace seer {

torch::Tensor Td3SmoothedAction(const torch::Tensor& mu_next, const torch::Tensor& eps,
                                double policy_noise, double noise_clip) {
  return (mu_next + (policy_noise * eps).clamp(-noise_clip, noise_clip)).clamp(-1.0, 1.0);
}

torch::Tensor Td3CriticTarget(const torch::Tensor& reward, const torch::Tensor& not_done,
                              const torch::Tensor& min_q_next, double gamma) {
  return reward + gamma * not_done * min_q_next;
}

Td3CriticStepResult Td3CriticStep(const ReplayBatch& b, Mlp& actor_target, DoubleQCritic& critic,
                                  DoubleQCritic& critic_target, torch::optim::Optimizer& critic_opt,
                                  at::Generator& gen, double gamma, double policy_noise,
                                  double noise_clip) {
  torch::Tensor target;
  {
    torch::NoGradGuard ng;
    const auto mu_next = actor_target->forward(b.next_obs);
    const auto eps = torch::empty_like(mu_next).normal_(0.0, 1.0, gen);
    const auto a_next = Td3SmoothedAction(mu_next, eps, policy_noise, noise_clip);
    const auto [tq1, tq2] = critic_target->forward(b.next_obs, a_next);
    target = Td3CriticTarget(b.reward, b.not_done, torch::min(tq1, tq2), gamma);
  }
  const auto [q1, q2] = critic->forward(b.obs, b.action);
  auto loss = torch::mse_loss(q1, target) + torch::mse_loss(q2, target);
  // Both heads reach every critic parameter, so their gradients are dropped, not zeroed.
  DropGradients(critic_opt);
  loss.backward();
  critic_opt.step();
  return {loss, q1};
}

torch::Tensor Td3RegularizerTerm(const torch::Tensor& q_xi, double eta, double tau_reg) {
  return -(eta / tau_reg) * q_xi.mean();
}

Td3Agent::Td3Agent(const StepLayout& layout, Td3Config config, Rng& rng)
    : layout_(layout), config_(config), act_buf_(layout.act_size) {
  SEER_CHECK(layout.num_actions == 0 && layout.act_size > 0)
      << "TD3 needs a continuous action space";
  SEER_CHECK(config_.policy_delay > 0) << "TD3: policy_delay must be positive";
  const MlpOptions o{.input = layout_.obs_size,
                     .output = layout_.act_size,
                     .hidden = config_.hidden,
                     .depth = config_.depth,
                     .output_activation = Activation::kTanh};
  actor_ = Mlp(o);
  actor_target_ = Mlp(o);
  InitOrthogonal(*actor_, rng);
  HardUpdate(*actor_target_, *actor_);
  for (auto& p : actor_target_->parameters()) p.requires_grad_(false);
  actor_opt_ = MakeOptimizer(actor_->parameters(), config_.actor_lr, config_.beta1, config_.beta2,
                             config_.optimizer, config_.weight_decay);
  noise_rng_ = Rng(rng.Next());
  BuildCritic(rng);
}

void Td3Agent::BuildCritic(Rng& rng) {
  auto t = MakeTwinCritic(layout_, config_.hidden, config_.depth, config_.critic_lr, config_.beta1,
                          config_.beta2, config_.optimizer, config_.weight_decay, rng);
  critic_ = t.critic;
  critic_target_ = t.target;
  critic_opt_ = std::move(t.optimizer);
}

void Td3Agent::SetRegularizer(ContinuousQ q_xi, double eta, double tau_reg) {
  reg_ = MakeContinuousRegularizer(std::move(q_xi), eta, tau_reg);
}

Action Td3Agent::Act(const ObsView& obs, ActMode mode, Rng& rng) {
  torch::InferenceMode guard;
  ObservationToTensor(obs, layout_, obs_buf_);
  const auto mu = actor_->forward(obs_buf_).contiguous();
  const float* pm = mu.data_ptr<float>();
  for (int64_t i = 0; i < layout_.act_size; ++i) {
    double a = pm[i];
    if (mode == ActMode::kExplore)
      a = std::clamp(a + config_.exploration_noise * rng.Normal(), -1.0, 1.0);
    act_buf_[i] = static_cast<float>(a);
  }
  return Action::Continuous(act_buf_);
}

UpdateStats Td3Agent::Update(const ReplayBatch& b, const DiscreteRegularizer* reg,
                             int64_t env_step) {
  SEER_CHECK(reg == nullptr) << "TD3: the discrete regularizer does not apply; use SetRegularizer";
  UpdateStats s;
  ++updates_;
  auto gen = at::detail::createCPUGenerator(noise_rng_.Next());
  const auto critic = Td3CriticStep(b, actor_target_, critic_, critic_target_, *critic_opt_, gen,
                                    config_.gamma, config_.policy_noise, config_.noise_clip);
  s["critic_loss"] = critic.loss.item<double>();
  if (updates_ % config_.policy_delay == 0) {
    auto critic_params = critic_->parameters();
    for (auto& p : critic_params) p.requires_grad_(false);
    const auto mu = actor_->forward(b.obs);
    auto actor_loss = -critic_->forward(b.obs, mu).first.mean();
    if (reg_.active()) {
      const auto eps = torch::empty_like(mu).normal_(0.0, 1.0, gen);
      const auto a = (mu + config_.exploration_noise * eps).clamp(-1.0, 1.0);
      const auto r = Td3RegularizerTerm(reg_.q_xi(b.obs, a), reg_.eta, reg_.tau_reg);
      actor_loss = actor_loss + r;
      s[kRegularizerStat] = r.item<double>();
    }
    actor_opt_->zero_grad();
    actor_loss.backward();
    actor_opt_->step();
    for (auto& p : critic_params) p.requires_grad_(true);
    s["actor_loss"] = actor_loss.item<double>();
    SoftUpdate(*critic_target_, *critic_, config_.tau);
    SoftUpdate(*actor_target_, *actor_, config_.tau);
  }
  return s;
}

void Td3Agent::ResetCritic(Rng& rng) { BuildCritic(rng); }

torch::Tensor Td3Agent::QValues(const torch::Tensor& obs) {
  torch::InferenceMode guard;
  const auto [q1, q2] = critic_->forward(obs, actor_->forward(obs));
  return torch::min(q1, q2).unsqueeze(1);
}

void Td3Agent::Save(ArchiveWriter& ar, const std::string& prefix) const {
  ar.Put(prefix + "nets",
         SaveModules({{"actor", actor_.ptr().get()},
                      {"actor_target", actor_target_.ptr().get()},
                      {"critic", critic_.ptr().get()},
                      {"critic_target", critic_target_.ptr().get()}},
                     {{"actor_opt", actor_opt_.get()}, {"critic_opt", critic_opt_.get()}}));
  ByteWriter w;
  w.Put(updates_);
  for (uint64_t x : noise_rng_.state()) w.Put(x);
  ar.Put(prefix + "counters", w.Take());
}

void Td3Agent::Load(const ArchiveReader& ar, const std::string& prefix) {
  LoadModules(ar.Get(prefix + "nets"), "TD3 agent",
              {{"actor", actor_.ptr().get()},
               {"actor_target", actor_target_.ptr().get()},
               {"critic", critic_.ptr().get()},
               {"critic_target", critic_target_.ptr().get()}},
              {{"actor_opt", actor_opt_.get()}, {"critic_opt", critic_opt_.get()}});
  SetLearningRate(*actor_opt_, config_.actor_lr, config_.optimizer);
  SetLearningRate(*critic_opt_, config_.critic_lr, config_.optimizer);
  ByteReader r(ar.Get(prefix + "counters"), "TD3 counters");
  updates_ = r.Get<int64_t>();
  Rng::State st;
  for (auto& x : st) x = r.Get<uint64_t>();
  r.ExpectEnd();
  noise_rng_.set_state(st);
  for (auto& p : actor_target_->parameters()) p.requires_grad_(false);
  for (auto& p : critic_target_->parameters()) p.requires_grad_(false);
}

}  // namespace seer
