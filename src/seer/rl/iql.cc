#include "seer/rl/iql.h"

#include <algorithm>
#include <cmath>

#include "seer/core/bytes.h"
#include "seer/core/error.h"
#include "seer/nn/adam.h"
#include "seer/nn/init.h"
#include "seer/rl/dqn.h"

namespace seer {

torch::Tensor ExpectileLoss(const torch::Tensor& diff, double expectile) {
  // |τ − 1(u < 0)|: τ where Q̄ lies above V, 1 − τ where below.
  const auto weight = torch::where(diff < 0, torch::full_like(diff, 1.0 - expectile),
                                   torch::full_like(diff, expectile));
  return (weight * diff.pow(2)).mean();
}

torch::Tensor AwrWeights(const torch::Tensor& adv, double temperature, double max_weight) {
  torch::NoGradGuard no_grad;
  return torch::exp(adv * temperature).clamp_max(max_weight);
}

torch::Tensor AwrActorLoss(const torch::Tensor& log_prob, const torch::Tensor& weights) {
  return -(weights * log_prob).mean();
}

torch::Tensor DiagonalGaussianLogProb(const torch::Tensor& a, const torch::Tensor& mean,
                                      const torch::Tensor& log_std) {
  static const double kHalfLog2Pi = 0.5 * std::log(2.0 * M_PI);
  const auto z = (a - mean) * torch::exp(-log_std);
  return (-0.5 * z.pow(2) - log_std - kHalfLog2Pi).sum(1);
}

double CosineLearningRate(double lr, int64_t t, int64_t total) {
  if (total <= 0) return lr;
  const double progress = static_cast<double>(std::min(t, total)) / static_cast<double>(total);
  return lr * 0.5 * (1.0 + std::cos(M_PI * progress));
}

IqlActorImpl::IqlActorImpl(int64_t obs, int64_t act, int64_t hidden, int depth) {
  net_ = register_module("net", Mlp(MlpOptions{.input = obs, .output = act, .hidden = hidden,
                                               .depth = depth,
                                               .output_activation = Activation::kTanh}));
  log_std_ = register_parameter("log_std", torch::zeros({act}));
}

torch::Tensor IqlActorImpl::Mean(const torch::Tensor& obs) { return net_->forward(obs); }

torch::Tensor IqlActorImpl::LogStd(double lo, double hi) const { return log_std_.clamp(lo, hi); }

IqlAgent::IqlAgent(const StepLayout& layout, IqlConfig config, Rng& rng)
    : layout_(layout), config_(config), act_buf_(layout.act_size) {
  SEER_CHECK(layout.num_actions == 0 && layout.act_size > 0) << "IQL needs a continuous action space";
  SEER_CHECK(config_.expectile > 0 && config_.expectile < 1) << "IQL: expectile must lie in (0, 1)";
  // Networks in a fixed order, each from the same stream: π, V, then the twin critic and Q̄.
  actor_ = IqlActor(layout_.obs_size, layout_.act_size, config_.hidden, config_.depth);
  InitOrthogonal(*actor_, rng);
  value_ = Mlp(MlpOptions{.input = layout_.obs_size, .output = 1, .hidden = config_.hidden,
                          .depth = config_.depth});
  InitOrthogonal(*value_, rng);
  auto twin = MakeTwinCritic(layout_, config_.hidden, config_.depth, config_.critic_lr, 0.9, 0.999,
                             OptimizerKind::kAdam, 0.0, rng);
  critic_ = twin.critic;
  critic_target_ = twin.target;
  critic_opt_ = std::move(twin.optimizer);
  actor_opt_ = MakeOptimizer(actor_->parameters(), config_.actor_lr, 0.9, 0.999,
                             OptimizerKind::kAdam, 0.0);
  value_opt_ = MakeOptimizer(value_->parameters(), config_.value_lr, 0.9, 0.999,
                             OptimizerKind::kAdam, 0.0);
}

Action IqlAgent::Act(const ObsView& obs, ActMode mode, Rng& rng) {
  torch::InferenceMode guard;
  ObservationToTensor(obs, layout_, obs_buf_);
  const auto mean = actor_->Mean(obs_buf_).contiguous();
  const float* m = mean.data_ptr<float>();
  for (int64_t i = 0; i < layout_.act_size; ++i) act_buf_[i] = std::clamp(m[i], -1.0f, 1.0f);
  return Action::Continuous(act_buf_);
}

UpdateStats IqlAgent::Update(const ReplayBatch& b, const IqlActorTerm& extra) {
  UpdateStats s;
  // min_j Q̄_j(s, a) at the dataset action: the target of V and the advantage's first term.
  torch::Tensor q_bar;
  {
    torch::NoGradGuard ng;
    const auto [t1, t2] = critic_target_->forward(b.obs, b.action);
    q_bar = torch::min(t1, t2);
  }

  // V: the τ-expectile of Q̄ over the dataset's actions (eq. 5).
  const auto v = value_->forward(b.obs).squeeze(1);
  const auto value_loss = ExpectileLoss(q_bar - v, config_.expectile);
  DropGradients(*value_opt_);
  value_loss.backward();
  value_opt_->step();

  // π: advantage-weighted regression onto the dataset actions with the new V (eq. 7).
  torch::Tensor adv, weights;
  {
    torch::NoGradGuard ng;
    adv = q_bar - value_->forward(b.obs).squeeze(1);
    weights = AwrWeights(adv, config_.temperature, config_.max_weight);
  }
  const double actor_lr = config_.cosine_schedule
                              ? CosineLearningRate(config_.actor_lr, updates_,
                                                   config_.schedule_steps)
                              : config_.actor_lr;
  SetLearningRate(*actor_opt_, actor_lr, OptimizerKind::kAdam);
  const auto log_std = actor_->LogStd(config_.log_std_min, config_.log_std_max);
  const auto mean = actor_->Mean(b.obs);
  const auto log_prob = DiagonalGaussianLogProb(b.action, mean, log_std);
  const auto actor_loss = AwrActorLoss(log_prob, weights);
  DropGradients(*actor_opt_);
  if (extra) {
    (actor_loss + extra(b, mean, log_std, log_prob, s)).backward();
  } else {
    actor_loss.backward();
  }
  actor_opt_->step();

  // Q_1, Q_2: one-step TD toward r + γ V(s′) with the new V (eq. 6); then Q̄.
  torch::Tensor target;
  {
    torch::NoGradGuard ng;
    target = b.reward + config_.gamma * b.not_done * value_->forward(b.next_obs).squeeze(1);
  }
  const auto [q1, q2] = critic_->forward(b.obs, b.action);
  const auto critic_loss = (q1 - target).pow(2).mean() + (q2 - target).pow(2).mean();
  DropGradients(*critic_opt_);
  critic_loss.backward();
  critic_opt_->step();
  SoftUpdate(*critic_target_, *critic_, config_.tau);
  ++updates_;

  s["value_loss"] = value_loss.item<double>();
  s["critic_loss"] = critic_loss.item<double>();
  s["actor_loss"] = actor_loss.item<double>();
  s["q"] = q_bar.mean().item<double>();
  s["v"] = v.mean().item<double>();
  s["adv"] = adv.mean().item<double>();
  s["weight"] = weights.mean().item<double>();
  s["log_std"] = log_std.mean().item<double>();
  s["actor_lr"] = actor_lr;
  return s;
}

torch::Tensor IqlAgent::log_std() const {
  torch::NoGradGuard ng;
  return actor_->LogStd(config_.log_std_min, config_.log_std_max).clone();
}

torch::Tensor IqlAgent::Q(const torch::Tensor& obs, const torch::Tensor& act) {
  torch::NoGradGuard ng;
  const auto [q1, q2] = critic_->forward(obs, act);
  return torch::min(q1, q2);
}

void IqlAgent::Save(ArchiveWriter& ar, const std::string& prefix) const {
  ar.Put(prefix + "nets",
         SaveModules({{"actor", actor_.ptr().get()}, {"value", value_.ptr().get()},
                      {"critic", critic_.ptr().get()}, {"critic_target", critic_target_.ptr().get()}},
                     {{"actor_opt", actor_opt_.get()}, {"value_opt", value_opt_.get()},
                      {"critic_opt", critic_opt_.get()}}));
  ByteWriter w;
  w.Put(updates_);
  ar.Put(prefix + "counters", w.Take());
}

void IqlAgent::Load(const ArchiveReader& ar, const std::string& prefix) {
  LoadModules(ar.Get(prefix + "nets"), "IQL agent",
              {{"actor", actor_.ptr().get()}, {"value", value_.ptr().get()},
               {"critic", critic_.ptr().get()}, {"critic_target", critic_target_.ptr().get()}},
              {{"actor_opt", actor_opt_.get()}, {"value_opt", value_opt_.get()},
               {"critic_opt", critic_opt_.get()}});
  ByteReader r(ar.Get(prefix + "counters"), "IQL counters");
  updates_ = r.Get<int64_t>();
  r.ExpectEnd();
  // libtorch 1.13 does not restore learning rates: set them from the config (and the schedule).
  SetLearningRate(*critic_opt_, config_.critic_lr, OptimizerKind::kAdam);
  SetLearningRate(*value_opt_, config_.value_lr, OptimizerKind::kAdam);
  SetLearningRate(*actor_opt_,
                  config_.cosine_schedule
                      ? CosineLearningRate(config_.actor_lr, updates_, config_.schedule_steps)
                      : config_.actor_lr,
                  OptimizerKind::kAdam);
  for (auto& p : critic_target_->parameters()) p.requires_grad_(false);
}

}  // namespace seer
