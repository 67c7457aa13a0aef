#include "seer/rl/td3bc.h"

#include <algorithm>
#include <cmath>

#include "seer/core/bytes.h"
#include "seer/core/error.h"
#include "seer/nn/adam.h"
#include "seer/nn/init.h"
#include "seer/rl/dqn.h"
#include "seer/rl/td3.h"

namespace seer {

double Td3BcLambda(const torch::Tensor& q, double alpha) {
  torch::NoGradGuard no_grad;
  return alpha / q.abs().mean().item<double>();
}

torch::Tensor Td3BcActorLoss(const torch::Tensor& q, const torch::Tensor& pi,
                             const torch::Tensor& a, double alpha) {
  const double lambda = Td3BcLambda(q, alpha);
  return -lambda * q.mean() + (pi - a).pow(2).mean();
}

void StateMoments(const float* rows, int64_t n, int dim, int64_t stride, double eps,
                  std::vector<float>* mean, std::vector<float>* denom) {
  std::vector<double> sum(dim, 0.0), sq(dim, 0.0);
  for (int64_t i = 0; i < n; ++i) {
    const float* x = rows + i * stride;
    for (int d = 0; d < dim; ++d) sum[d] += x[d];
  }
  mean->assign(dim, 0.0f);
  denom->assign(dim, 1.0f);
  for (int d = 0; d < dim; ++d) sum[d] /= std::max<int64_t>(n, 1);
  // The second pass about the mean (a one-pass Σx² loses digits on large offsets).
  for (int64_t i = 0; i < n; ++i) {
    const float* x = rows + i * stride;
    for (int d = 0; d < dim; ++d) sq[d] += (x[d] - sum[d]) * (x[d] - sum[d]);
  }
  for (int d = 0; d < dim; ++d) {
    (*mean)[d] = static_cast<float>(sum[d]);
    (*denom)[d] = static_cast<float>(std::sqrt(sq[d] / std::max<int64_t>(n, 1)) + eps);
  }
}

void NormalizeState(float* x, int dim, const std::vector<float>& mean,
                    const std::vector<float>& denom) {
  for (int d = 0; d < dim; ++d) x[d] = (x[d] - mean[d]) / denom[d];
}

Td3BcAgent::Td3BcAgent(const StepLayout& layout, Td3BcConfig config, Rng& rng)
    : layout_(layout), config_(config), act_buf_(layout.act_size) {
  SEER_CHECK(layout.num_actions == 0 && layout.act_size > 0)
      << "TD3+BC needs a continuous action space";
  SEER_CHECK(config_.policy_delay > 0) << "TD3+BC: policy_delay must be positive";
  // PyTorch's default initialisation, as the reference code has (π, then Q_1 and Q_2).
  const MlpOptions o{.input = layout_.obs_size,
                     .output = layout_.act_size,
                     .hidden = config_.hidden,
                     .depth = config_.depth,
                     .output_activation = Activation::kTanh};
  actor_ = Mlp(o);
  actor_target_ = Mlp(o);
  InitFanInUniform(*actor_, rng);
  HardUpdate(*actor_target_, *actor_);
  critic_ = DoubleQCritic(layout_.obs_size, layout_.act_size, config_.hidden, config_.depth);
  critic_target_ = DoubleQCritic(layout_.obs_size, layout_.act_size, config_.hidden, config_.depth);
  InitFanInUniform(*critic_, rng);
  HardUpdate(*critic_target_, *critic_);
  for (auto& p : actor_target_->parameters()) p.requires_grad_(false);
  for (auto& p : critic_target_->parameters()) p.requires_grad_(false);
  actor_opt_ =
      MakeOptimizer(actor_->parameters(), config_.actor_lr, 0.9, 0.999, OptimizerKind::kAdam, 0.0);
  critic_opt_ = MakeOptimizer(critic_->parameters(), config_.critic_lr, 0.9, 0.999,
                              OptimizerKind::kAdam, 0.0);
  noise_rng_ = Rng(rng.Next());
}

void Td3BcAgent::SetStateNormalization(std::vector<float> mean, std::vector<float> denom) {
  SEER_CHECK(static_cast<int64_t>(mean.size()) == layout_.obs_size &&
             static_cast<int64_t>(denom.size()) == layout_.obs_size)
      << "TD3+BC: state normalisation of size " << mean.size() << ", observations of "
      << layout_.obs_size;
  state_mean_ = std::move(mean);
  state_denom_ = std::move(denom);
}

Action Td3BcAgent::Act(const ObsView& obs, ActMode mode, Rng& rng) {
  torch::InferenceMode guard;
  ObservationToTensor(obs, layout_, obs_buf_);
  if (!state_mean_.empty()) {
    NormalizeState(obs_buf_.data_ptr<float>(), static_cast<int>(layout_.obs_size), state_mean_,
                   state_denom_);
  }
  const auto pi = actor_->forward(obs_buf_).contiguous();
  const float* p = pi.data_ptr<float>();
  for (int64_t i = 0; i < layout_.act_size; ++i) act_buf_[i] = p[i];
  return Action::Continuous(act_buf_);
}

torch::Tensor Td3BcAgent::Q(const torch::Tensor& obs, const torch::Tensor& act) {
  torch::NoGradGuard ng;
  torch::Tensor s = obs.to(torch::kFloat32).clone(at::MemoryFormat::Contiguous);
  if (!state_mean_.empty()) {
    float* x = s.data_ptr<float>();
    const int dim = static_cast<int>(layout_.obs_size);
    for (int64_t i = 0; i < s.size(0); ++i)
      NormalizeState(x + i * dim, dim, state_mean_, state_denom_);
  }
  const auto [q1, q2] = critic_->forward(s, act);
  return torch::min(q1, q2);
}

UpdateStats Td3BcAgent::Update(const ReplayBatch& b) {
  UpdateStats s;
  ++updates_;
  auto gen = at::detail::createCPUGenerator(noise_rng_.Next());
  // The critic toward the smoothed target (TD3).
  const auto critic = Td3CriticStep(b, actor_target_, critic_, critic_target_, *critic_opt_, gen,
                                    config_.gamma, config_.policy_noise, config_.noise_clip);
  s["critic_loss"] = critic.loss.item<double>();
  s["q"] = critic.q1.mean().item<double>();

  // Every d-th update: the actor on −λ Q_1 + BC, then both targets.
  if (updates_ % config_.policy_delay == 0) {
    auto critic_params = critic_->parameters();
    for (auto& p : critic_params) p.requires_grad_(false);
    const auto pi = actor_->forward(b.obs);
    const auto q = critic_->forward(b.obs, pi).first;
    const double lambda = Td3BcLambda(q, config_.alpha);
    const auto actor_loss = Td3BcActorLoss(q, pi, b.action, config_.alpha);
    DropGradients(*actor_opt_);
    actor_loss.backward();
    actor_opt_->step();
    for (auto& p : critic_params) p.requires_grad_(true);
    s["actor_loss"] = actor_loss.item<double>();
    s["lambda"] = lambda;
    s["bc_mse"] = (pi.detach() - b.action).pow(2).mean().item<double>();
    SoftUpdate(*critic_target_, *critic_, config_.tau);
    SoftUpdate(*actor_target_, *actor_, config_.tau);
  }
  return s;
}

void Td3BcAgent::Save(ArchiveWriter& ar, const std::string& prefix) const {
  ar.Put(prefix + "nets",
         SaveModules({{"actor", actor_.ptr().get()},
                      {"actor_target", actor_target_.ptr().get()},
                      {"critic", critic_.ptr().get()},
                      {"critic_target", critic_target_.ptr().get()}},
                     {{"actor_opt", actor_opt_.get()}, {"critic_opt", critic_opt_.get()}}));
  ByteWriter w;
  w.Put(updates_);
  w.Put(noise_rng_.state());
  w.PutVector(state_mean_);
  w.PutVector(state_denom_);
  ar.Put(prefix + "counters", w.Take());
}

void Td3BcAgent::Load(const ArchiveReader& ar, const std::string& prefix) {
  LoadModules(ar.Get(prefix + "nets"), "TD3+BC agent",
              {{"actor", actor_.ptr().get()},
               {"actor_target", actor_target_.ptr().get()},
               {"critic", critic_.ptr().get()},
               {"critic_target", critic_target_.ptr().get()}},
              {{"actor_opt", actor_opt_.get()}, {"critic_opt", critic_opt_.get()}});
  // libtorch 1.13 does not restore learning rates.
  SetLearningRate(*actor_opt_, config_.actor_lr, OptimizerKind::kAdam);
  SetLearningRate(*critic_opt_, config_.critic_lr, OptimizerKind::kAdam);
  ByteReader r(ar.Get(prefix + "counters"), "TD3+BC counters");
  updates_ = r.Get<int64_t>();
  noise_rng_.set_state(r.Get<Rng::State>());
  state_mean_ = r.GetVector<float>();
  state_denom_ = r.GetVector<float>();
  r.ExpectEnd();
  SEER_CHECK(state_mean_.empty() || static_cast<int64_t>(state_mean_.size()) == layout_.obs_size)
      << "TD3+BC checkpoint: state normalisation of size " << state_mean_.size();
  for (auto& p : actor_target_->parameters()) p.requires_grad_(false);
  for (auto& p : critic_target_->parameters()) p.requires_grad_(false);
}

}  // namespace seer
