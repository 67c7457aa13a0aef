#include "seer/rl/ipl.h"

#include <cmath>

#include "seer/core/error.h"
#include "seer/nn/adam.h"
#include "seer/rl/dqn.h"

namespace seer {

torch::Tensor IplImpliedReward(const torch::Tensor& q, const torch::Tensor& v_next,
                               const torch::Tensor& not_done, double gamma) {
  return q - gamma * not_done * v_next;
}

torch::Tensor IplPreferenceLoss(const torch::Tensor& r1, const torch::Tensor& r2,
                                const torch::Tensor& label) {
  const auto logit = r2.sum(1) - r1.sum(1);
  return torch::binary_cross_entropy_with_logits(logit, label);
}

torch::Tensor MixedMean(const torch::Tensor& a, const torch::Tensor& b, double w) {
  if (w <= 0) return a.mean();
  if (w >= 1) return b.mean();
  return (1.0 - w) * a.mean() + w * b.mean();
}

torch::Tensor Chi2Regularizer(const torch::Tensor& r_fb, const torch::Tensor& r_data, double c,
                              double w) {
  return c * MixedMean(r_fb.pow(2), r_data.pow(2), w);
}

double IplAccuracy(const torch::Tensor& logit, const torch::Tensor& label) {
  const auto decisive = (label - 0.5).abs() > 0.25;
  const int64_t n_decisive = decisive.sum().item<int64_t>();
  if (n_decisive == 0) return NAN;
  const auto right = (logit > 0) == (label > 0.5);
  return (right & decisive).sum().item<double>() / static_cast<double>(n_decisive);
}

double IplValueBound(double c, double gamma) { return 1.0 / (c * (1.0 - gamma)); }

namespace {
// A pair batch's labelled steps as one batch of rows: σ1's P·T rows, then σ2's.
struct FeedbackRows {
  torch::Tensor obs, act, next_obs, not_done;
};
FeedbackRows Flatten(const PreferenceBatch& pref) {
  const auto flat = [](const torch::Tensor& x) { return x.reshape({-1, x.size(-1)}); };
  return {torch::cat({flat(pref.obs1), flat(pref.obs2)}),
          torch::cat({flat(pref.act1), flat(pref.act2)}),
          torch::cat({flat(pref.next_obs1), flat(pref.next_obs2)}),
          torch::cat({pref.not_done1.reshape({-1}), pref.not_done2.reshape({-1})})};
}
}  // namespace

IplAgent::IplAgent(const StepLayout& layout, IqlConfig iql, IplConfig ipl, Rng& rng)
    : IqlAgent(layout, iql, rng), ipl_(ipl) {
  SEER_CHECK(ipl_.chi2_coeff > 0) << "IPL: the χ² coefficient must be positive";
  SEER_CHECK(ipl_.replay_weight >= 0 && ipl_.replay_weight <= 1)
      << "IPL: the replay weight must lie in [0, 1]";
}

std::pair<torch::Tensor, torch::Tensor> IplAgent::Rewards(const torch::Tensor& obs,
                                                          const torch::Tensor& act,
                                                          const torch::Tensor& next_obs,
                                                          const torch::Tensor& not_done) {
  torch::Tensor v_next;
  {
    torch::NoGradGuard ng;
    v_next = value_->forward(next_obs).squeeze(1);
    if (ipl_.target_clipping) {
      const double bound = IplValueBound(ipl_.chi2_coeff, config_.gamma);
      v_next = v_next.clamp(-bound, bound);
    }
  }
  const auto [q1, q2] = critic_->forward(obs, act);
  return {IplImpliedReward(q1, v_next, not_done, config_.gamma),
          IplImpliedReward(q2, v_next, not_done, config_.gamma)};
}

UpdateStats IplAgent::Update(const PreferenceBatch& pref, const ReplayBatch& data) {
  SEER_CHECK(pref.obs1.dim() == 3 && pref.obs1.sizes() == pref.obs2.sizes())
      << "IPL: the pair's segments must be [P, T, obs] of one shape";
  const int64_t P = pref.obs1.size(0), T = pref.obs1.size(1);
  const double w = ipl_.replay_weight;
  UpdateStats s;
  const auto [fb_obs, fb_act, fb_next, fb_not_done] = Flatten(pref);

  // min_j Q̄_j at the labelled and the dataset actions: V's target and the advantage.
  torch::Tensor q_fb, q_data;
  {
    torch::NoGradGuard ng;
    auto [a1, a2] = critic_target_->forward(fb_obs, fb_act);
    q_fb = torch::min(a1, a2);
    auto [b1, b2] = critic_target_->forward(data.obs, data.action);
    q_data = torch::min(b1, b2);
  }

  // V: the τ-expectile of Q̄ on the (1 − w, w) mixture.
  const auto v_fb = value_->forward(fb_obs).squeeze(1);
  const auto v_data = value_->forward(data.obs).squeeze(1);
  const auto value_loss = (1.0 - w) * ExpectileLoss(q_fb - v_fb, config_.expectile) +
                          w * ExpectileLoss(q_data - v_data, config_.expectile);
  DropGradients(*value_opt_);
  value_loss.backward();
  value_opt_->step();

  // π: AWR with the new V on the same mixture.
  torch::Tensor adv_fb, adv_data, w_fb, w_data;
  {
    torch::NoGradGuard ng;
    adv_fb = q_fb - value_->forward(fb_obs).squeeze(1);
    adv_data = q_data - value_->forward(data.obs).squeeze(1);
    w_fb = AwrWeights(adv_fb, config_.temperature, config_.max_weight);
    w_data = AwrWeights(adv_data, config_.temperature, config_.max_weight);
  }
  const double actor_lr =
      config_.cosine_schedule ? CosineLearningRate(config_.actor_lr, updates_, config_.schedule_steps)
                           : config_.actor_lr;
  SetLearningRate(*actor_opt_, actor_lr, OptimizerKind::kAdam);
  const auto log_std = actor_->LogStd(config_.log_std_min, config_.log_std_max);
  const auto lp_fb = DiagonalGaussianLogProb(fb_act, actor_->Mean(fb_obs), log_std);
  const auto lp_data = DiagonalGaussianLogProb(data.action, actor_->Mean(data.obs), log_std);
  const auto actor_loss =
      (1.0 - w) * AwrActorLoss(lp_fb, w_fb) + w * AwrActorLoss(lp_data, w_data);
  DropGradients(*actor_opt_);
  actor_loss.backward();
  actor_opt_->step();

  // Q_1, Q_2: the preference loss on each member's implied reward, and its χ² penalty.
  const auto [r_fb1, r_fb2] = Rewards(fb_obs, fb_act, fb_next, fb_not_done);
  const auto [r_d1, r_d2] = Rewards(data.obs, data.action, data.next_obs, data.not_done);
  torch::Tensor pref_loss = torch::zeros({}), chi2 = torch::zeros({}), logit_sum;
  int member = 0;
  for (const auto* r : {&r_fb1, &r_fb2}) {
    const auto by_pair = r->reshape({2, P, T});
    pref_loss = pref_loss + IplPreferenceLoss(by_pair[0], by_pair[1], pref.label);
    const auto logit = (by_pair[1].sum(1) - by_pair[0].sum(1)).detach();
    logit_sum = member++ == 0 ? logit : logit_sum + logit;
  }
  chi2 = Chi2Regularizer(r_fb1, r_d1, ipl_.chi2_coeff, w) +
         Chi2Regularizer(r_fb2, r_d2, ipl_.chi2_coeff, w);
  const auto critic_loss = pref_loss + chi2;
  DropGradients(*critic_opt_);
  critic_loss.backward();
  critic_opt_->step();
  SoftUpdate(*critic_target_, *critic_, config_.tau);
  ++updates_;

  // Accuracy of the members' mean logit on the decisive labels.
  const double accuracy = IplAccuracy(logit_sum, pref.label);
  s["pref_loss"] = pref_loss.item<double>();
  s["chi2"] = chi2.item<double>();
  s["critic_loss"] = critic_loss.item<double>();
  // A batch of equal labels only has no accuracy: the statistic is left out of that update.
  if (!std::isnan(accuracy)) s["pref_accuracy"] = accuracy;
  s["r_fb"] = torch::min(r_fb1, r_fb2).mean().item<double>();
  s["r_data"] = torch::min(r_d1, r_d2).mean().item<double>();
  s["value_loss"] = value_loss.item<double>();
  s["actor_loss"] = actor_loss.item<double>();
  s["q"] = q_data.mean().item<double>();
  s["v"] = v_data.mean().item<double>();
  s["adv"] = adv_data.mean().item<double>();
  s["weight"] = w_data.mean().item<double>();
  s["log_std"] = log_std.mean().item<double>();
  s["actor_lr"] = actor_lr;
  return s;
}

torch::Tensor IplAgent::ImpliedReward(const torch::Tensor& obs, const torch::Tensor& act,
                                      const torch::Tensor& next_obs,
                                      const torch::Tensor& not_done) {
  torch::NoGradGuard ng;
  const auto [r1, r2] = Rewards(obs, act, next_obs, not_done);
  return torch::min(r1, r2);
}

torch::Tensor IplAgent::PairLogits(const PreferenceBatch& pref) {
  torch::NoGradGuard ng;
  const int64_t P = pref.obs1.size(0), T = pref.obs1.size(1);
  const FeedbackRows fb = Flatten(pref);
  const auto [r1, r2] = Rewards(fb.obs, fb.act, fb.next_obs, fb.not_done);
  const auto r = (0.5 * (r1 + r2)).reshape({2, P, T});
  return r[1].sum(1) - r[0].sum(1);
}

}  // namespace seer
