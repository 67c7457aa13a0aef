#include "seer/rl/dqn.h"

#include "seer/core/bytes.h"
#include "seer/core/error.h"
#include "seer/nn/adam.h"
#include "seer/nn/init.h"
#include "seer/rl/discrete_kl.h"

namespace seer {

torch::Tensor DqnTarget(const torch::Tensor& reward, const torch::Tensor& not_done,
                        const torch::Tensor& q_next, double gamma) {
  return reward + gamma * not_done * std::get<0>(q_next.max(1));
}

torch::Tensor TdLossValue(const torch::Tensor& q_sa, const torch::Tensor& target, TdLoss loss) {
  return loss == TdLoss::kSquared ? (q_sa - target).pow(2).mean()
                                  : torch::smooth_l1_loss(q_sa, target);
}

double EpsilonAt(const DqnConfig& c, int64_t step) {
  const double decay = std::max(1.0, c.eps_fraction * static_cast<double>(c.total_steps));
  const double f = std::min(1.0, static_cast<double>(step) / decay);
  return c.eps_start + f * (c.eps_end - c.eps_start);
}

void ObservationToTensor(const ObsView& obs, const StepLayout& layout, torch::Tensor& buf) {
  if (!buf.defined()) buf = torch::empty({1, layout.obs_size});
  float* out = buf.data_ptr<float>();
  if (obs.dtype == DType::kUint8) {
    for (int64_t i = 0; i < obs.size; ++i) out[i] = obs.u8[i] * (1.0f / 255.0f);
  } else {
    std::copy(obs.f32, obs.f32 + obs.size, out);
  }
}

DqnAgent::DqnAgent(const StepLayout& layout, std::vector<int64_t> obs_shape, DqnConfig config,
                   Rng& rng)
    : layout_(layout), shape_(std::move(obs_shape)), config_(config) {
  SEER_CHECK(layout.num_actions > 0) << "DQN needs a discrete action space";
  Build(rng);
}

void DqnAgent::Build(Rng& rng) {
  const QNetworkOptions o{shape_, layout_.num_actions, config_.conv_channels, config_.hidden};
  q_ = QNetwork(o);
  q_target_ = QNetwork(o);
  InitFanInUniform(*q_, rng);
  HardUpdate(*q_target_, *q_);
  opt_ = std::make_unique<FusedAdam>(q_->parameters(), torch::optim::AdamOptions(config_.lr));
}

Action DqnAgent::Act(const ObsView& obs, ActMode mode, Rng& rng) {
  if (mode == ActMode::kExplore && rng.Uniform() < EpsilonAt(config_, step_)) {
    return Action::Discrete(static_cast<int64_t>(rng.Below(layout_.num_actions)));
  }
  torch::InferenceMode guard;
  ObservationToTensor(obs, layout_, obs_buf_);
  return Action::Discrete(q_->forward(obs_buf_).argmax(1).item<int64_t>());
}

UpdateStats DqnAgent::Update(const ReplayBatch& b, const DiscreteRegularizer* reg,
                             int64_t env_step) {
  torch::Tensor target;
  {
    torch::NoGradGuard ng;
    target = DqnTarget(b.reward, b.not_done, q_target_->forward(b.next_obs), config_.gamma);
  }
  const auto q = q_->forward(b.obs);
  const auto q_sa = q.gather(1, b.action.unsqueeze(1)).squeeze(1);
  const auto td = TdLossValue(q_sa, target, config_.loss);
  auto loss = td;
  UpdateStats s;
  if (reg && reg->eta > 0) {
    // td + η · KL in one node (the bits of the composition, without its Mul and Add nodes).
    double kl = 0;
    loss = DiscreteKlPenalty(td, q, reg->q_hat, reg->mask, reg->valid, reg->reverse,
                             reg->temperature, reg->eta, &kl);
    s["kl"] = kl;
    s["graph_share"] = reg->valid_share;
  }
  DropGradients(*opt_);  // the TD loss reaches every parameter of Q
  loss.backward();
  opt_->step();
  // Hard target update every target_update_every environment steps.
  if (env_step / config_.target_update_every > last_target_update_) {
    last_target_update_ = env_step / config_.target_update_every;
    HardUpdate(*q_target_, *q_);
  }
  s["td_loss"] = td.item<double>();
  s["q_mean"] = q_sa.mean().item<double>();
  return s;
}

void DqnAgent::ResetCritic(Rng& rng) { Build(rng); }

torch::Tensor DqnAgent::QValues(const torch::Tensor& obs) {
  torch::InferenceMode guard;
  return q_->forward(obs);
}

void DqnAgent::Save(ArchiveWriter& a, const std::string& prefix) const {
  a.Put(prefix + "nets", SaveModules({{"q", q_.ptr().get()}, {"q_target", q_target_.ptr().get()}},
                                     {{"opt", opt_.get()}}));
  ByteWriter w;
  w.Put(step_);
  w.Put(last_target_update_);
  a.Put(prefix + "counters", w.Take());
}

void DqnAgent::Load(const ArchiveReader& a, const std::string& prefix) {
  LoadModules(a.Get(prefix + "nets"), "DQN agent",
              {{"q", q_.ptr().get()}, {"q_target", q_target_.ptr().get()}}, {{"opt", opt_.get()}});
  // libtorch 1.13 does not restore an optimizer's learning rate: set it from the config.
  for (auto& g : opt_->param_groups()) static_cast<torch::optim::AdamOptions&>(g.options()).lr(config_.lr);
  ByteReader r(a.Get(prefix + "counters"), "DQN counters");
  step_ = r.Get<int64_t>();
  last_target_update_ = r.Get<int64_t>();
  r.ExpectEnd();
}

}  // namespace seer
