#include "seer/rl/sac_discrete.h"

#include <cmath>

#include "seer/core/bytes.h"
#include "seer/core/error.h"
#include "seer/nn/adam.h"
#include "seer/nn/init.h"
#include "seer/rl/discrete_kl.h"
#include "seer/rl/dqn.h"
#include "seer/rl/mrn.h"

namespace seer {

torch::Tensor SoftValue(const torch::Tensor& logits, const torch::Tensor& min_q, double alpha) {
  const auto logp = torch::log_softmax(logits, 1);
  return (logp.exp() * (min_q - alpha * logp)).sum(1);
}

SacDiscreteAgent::SacDiscreteAgent(const StepLayout& layout, std::vector<int64_t> obs_shape,
                                   SacDiscreteConfig config, Rng& rng)
    : layout_(layout), shape_(std::move(obs_shape)), config_(config) {
  SEER_CHECK(layout.num_actions > 1) << "SAC-discrete needs at least two actions";
  const QNetworkOptions o{shape_, layout_.num_actions, config_.conv_channels, config_.hidden};
  actor_ = QNetwork(o);
  InitFanInUniform(*actor_, rng);
  actor_opt_ = std::make_unique<FusedAdam>(actor_->parameters(),
                                                    torch::optim::AdamOptions(config_.lr));
  log_alpha_ = torch::full({1}, std::log(config_.init_temperature)).requires_grad_(true);
  alpha_opt_ = std::make_unique<FusedAdam>(std::vector<torch::Tensor>{log_alpha_},
                                                    torch::optim::AdamOptions(config_.lr));
  target_entropy_ = config_.target_entropy_scale * std::log(static_cast<double>(layout_.num_actions));
  BuildCritics(rng);
}

std::pair<torch::Tensor, torch::Tensor> SacDiscreteAgent::MrnVirtualQ(
    const ReplayBatch& b, const torch::Tensor& r_hat, const torch::Tensor& outer_obs,
    const torch::Tensor& outer_act, Rng& /*rng*/) {
  // The target as the critic update's, with r̂'s graph kept and everything else detached.
  torch::Tensor next_value;
  {
    torch::NoGradGuard ng;
    const double alpha = log_alpha_.exp().item<double>();
    const auto min_q = torch::min(q1_target_->forward(b.next_obs), q2_target_->forward(b.next_obs));
    next_value = SoftValue(actor_->forward(b.next_obs), min_q, alpha);
  }
  const auto target = r_hat + config_.gamma * b.not_done * next_value;
  // The virtual critic: copies of Q_1's and Q_2's tensors, leaves of their own graph.
  std::vector<torch::Tensor> theta;
  for (const auto* q : {&q1_, &q2_}) {
    for (const auto& p : (*q)->parameters()) theta.push_back(p.detach().clone().requires_grad_(true));
  }
  const QNetworkOptions o{shape_, layout_.num_actions, config_.conv_channels, config_.hidden};
  const auto act_outer = outer_act.reshape({-1}).to(torch::kLong);
  return MrnVirtualQDiscrete(o, theta, b.obs, b.action, target, outer_obs, act_outer, config_.lr);
}

void SacDiscreteAgent::BuildCritics(Rng& rng) {
  const QNetworkOptions o{shape_, layout_.num_actions, config_.conv_channels, config_.hidden};
  q1_ = QNetwork(o);
  q2_ = QNetwork(o);
  q1_target_ = QNetwork(o);
  q2_target_ = QNetwork(o);
  InitFanInUniform(*q1_, rng);
  InitFanInUniform(*q2_, rng);
  HardUpdate(*q1_target_, *q1_);
  HardUpdate(*q2_target_, *q2_);
  auto params = q1_->parameters();
  for (const auto& p : q2_->parameters()) params.push_back(p);
  critic_opt_ = std::make_unique<FusedAdam>(params, torch::optim::AdamOptions(config_.lr));
}

Action SacDiscreteAgent::Act(const ObsView& obs, ActMode mode, Rng& rng) {
  torch::InferenceMode guard;
  ObservationToTensor(obs, layout_, obs_buf_);
  const auto logits = actor_->forward(obs_buf_).squeeze(0);
  if (mode == ActMode::kEvaluate) return Action::Discrete(logits.argmax().item<int64_t>());
  // Sample from softmax(logits) with the run's Rng.
  const auto p = torch::softmax(logits, 0).contiguous();
  const float* pp = p.data_ptr<float>();
  double u = rng.Uniform(), c = 0;
  for (int64_t a = 0; a < layout_.num_actions; ++a) {
    c += pp[a];
    if (u < c) return Action::Discrete(a);
  }
  return Action::Discrete(layout_.num_actions - 1);
}

UpdateStats SacDiscreteAgent::Update(const ReplayBatch& b, const DiscreteRegularizer* reg,
                                     int64_t env_step) {
  UpdateStats s;
  const double alpha = log_alpha_.exp().item<double>();
  // Critic.
  torch::Tensor target;
  {
    torch::NoGradGuard ng;
    const auto min_q = torch::min(q1_target_->forward(b.next_obs), q2_target_->forward(b.next_obs));
    target = b.reward + config_.gamma * b.not_done *
                            SoftValue(actor_->forward(b.next_obs), min_q, alpha);
  }
  const auto a = b.action.unsqueeze(1);
  const auto q1 = q1_->forward(b.obs), q2 = q2_->forward(b.obs);
  const auto critic_loss = (q1.gather(1, a).squeeze(1) - target).pow(2).mean() +
                           (q2.gather(1, a).squeeze(1) - target).pow(2).mean();
  DropGradients(*critic_opt_);  // both critics' losses reach all their parameters
  critic_loss.backward();
  critic_opt_->step();
  // Actor (critics fixed).
  const auto min_q = torch::min(q1, q2).detach();
  const auto logits = actor_->forward(b.obs);
  const auto logp = torch::log_softmax(logits, 1);
  const auto p = logp.exp();
  auto actor_loss = (p * (alpha * logp - min_q)).sum(1).mean();
  if (reg && reg->eta > 0) {
    const auto kl = DiscreteKl(logits, reg->q_hat, reg->mask, reg->valid, reg->reverse,
                               reg->temperature);
    actor_loss = actor_loss + reg->eta * kl;
    s["kl"] = kl.item<double>();
  }
  DropGradients(*actor_opt_);  // the actor loss reaches every actor parameter
  actor_loss.backward();
  actor_opt_->step();
  // Temperature.
  const auto entropy_gap = (p.detach() * (logp.detach() + target_entropy_)).sum(1);
  const auto alpha_loss = -(log_alpha_ * entropy_gap).mean();
  alpha_opt_->zero_grad();
  alpha_loss.backward();
  alpha_opt_->step();
  if (env_step / config_.target_update_every > last_target_update_) {
    last_target_update_ = env_step / config_.target_update_every;
    HardUpdate(*q1_target_, *q1_);
    HardUpdate(*q2_target_, *q2_);
  }
  s["critic_loss"] = critic_loss.item<double>();
  s["actor_loss"] = actor_loss.item<double>();
  s["alpha"] = alpha;
  s["entropy"] = -(p * logp).sum(1).mean().item<double>();
  return s;
}

void SacDiscreteAgent::ResetCritic(Rng& rng) { BuildCritics(rng); }

torch::Tensor SacDiscreteAgent::QValues(const torch::Tensor& obs) {
  torch::InferenceMode guard;
  return torch::min(q1_->forward(obs), q2_->forward(obs));
}

void SacDiscreteAgent::SetLearningRates() {
  for (auto* o : {actor_opt_.get(), critic_opt_.get(), alpha_opt_.get()}) {
    for (auto& g : o->param_groups()) static_cast<torch::optim::AdamOptions&>(g.options()).lr(config_.lr);
  }
}

void SacDiscreteAgent::Save(ArchiveWriter& ar, const std::string& prefix) const {
  ar.Put(prefix + "nets",
         SaveModules({{"actor", actor_.ptr().get()}, {"q1", q1_.ptr().get()}, {"q2", q2_.ptr().get()},
                      {"q1_target", q1_target_.ptr().get()}, {"q2_target", q2_target_.ptr().get()}},
                     {{"actor_opt", actor_opt_.get()}, {"critic_opt", critic_opt_.get()},
                      {"alpha_opt", alpha_opt_.get()}}));
  ByteWriter w;
  w.Put(log_alpha_.item<float>());
  w.Put(last_target_update_);
  ar.Put(prefix + "counters", w.Take());
}

void SacDiscreteAgent::Load(const ArchiveReader& ar, const std::string& prefix) {
  LoadModules(ar.Get(prefix + "nets"), "SAC-discrete agent",
              {{"actor", actor_.ptr().get()}, {"q1", q1_.ptr().get()}, {"q2", q2_.ptr().get()},
               {"q1_target", q1_target_.ptr().get()}, {"q2_target", q2_target_.ptr().get()}},
              {{"actor_opt", actor_opt_.get()}, {"critic_opt", critic_opt_.get()},
               {"alpha_opt", alpha_opt_.get()}});
  SetLearningRates();
  ByteReader r(ar.Get(prefix + "counters"), "SAC-discrete counters");
  const float log_alpha = r.Get<float>();
  last_target_update_ = r.Get<int64_t>();
  r.ExpectEnd();
  torch::NoGradGuard ng;
  log_alpha_.fill_(log_alpha);
}

}  // namespace seer
