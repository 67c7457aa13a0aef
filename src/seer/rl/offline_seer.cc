#include "seer/rl/offline_seer.h"

#include <cmath>

#include "seer/core/bytes.h"
#include "seer/core/error.h"
#include "seer/rl/sac.h"

namespace seer {

torch::Tensor OfflineSeerReverseKlLoss(const torch::Tensor& log_prob, const torch::Tensor& q_xi,
                                       double eta, double tau_reg) {
  // The online regularizer's KL term less log Z (rl/sac.h), weighted by η.
  return eta * ContinuousKlTerm(log_prob, q_xi, tau_reg);
}

torch::Tensor OfflineSeerAwrLoss(const torch::Tensor& log_prob, const torch::Tensor& q_xi,
                                 const torch::Tensor& v_xi, double eta, double tau_reg,
                                 double max_weight, torch::Tensor* weights) {
  // IQL's weighted regression with Q_ξ − V_ξ as the advantage and 1/τ_reg as β.
  const auto w = AwrWeights(q_xi - v_xi, 1.0 / tau_reg, max_weight);
  if (weights) *weights = w;
  return eta * AwrActorLoss(log_prob, w);
}

BoxSample ReparameterisedBoxSample(const torch::Tensor& mean, const torch::Tensor& log_std,
                                   const torch::Tensor& eps) {
  BoxSample s;
  s.raw = mean + torch::exp(log_std) * eps;
  s.clipped = s.raw.clamp(-1.0, 1.0);
  return s;
}

double DiagonalGaussianEntropy(const torch::Tensor& log_std) {
  static const double kHalfLog2PiE = 0.5 * std::log(2.0 * M_PI * M_E);
  torch::NoGradGuard ng;
  return log_std.to(torch::kDouble).sum().item<double>() +
         kHalfLog2PiE * static_cast<double>(log_std.numel());
}

void CheckOfflineSeerConfig(const OfflineSeerConfig& c) {
  if (c.reg != "awr" && c.reg != "reverse_kl") {
    throw Error("config key 'offline_seer.reg': '" + c.reg + "' is not awr or reverse_kl");
  }
  if (!(c.tau_reg > 0)) throw Error("config key 'offline_seer.tau_reg': must be positive");
  if (!(c.beta > 0)) throw Error("config key 'offline_seer.beta': must be positive");
  if (!(c.eta >= 0)) throw Error("config key 'offline_seer.eta': must not be negative");
}

namespace {

ConservativeCriticConfig QXiConfig(const OfflineSeerConfig& s, const IqlConfig& iql) {
  ConservativeCriticConfig q;
  q.hidden = s.hidden;
  q.depth = s.depth;
  q.q_lr = s.q_lr;
  q.v_lr = s.v_lr;
  q.gamma = iql.gamma;
  q.beta = s.beta;
  q.max_z = s.max_z;
  q.tau = s.tau;
  return q;
}

}  // namespace

OfflineSeerAgent::OfflineSeerAgent(const StepLayout& layout, IqlConfig iql, OfflineSeerConfig seer,
                                   Rng& rng, Rng& q_xi_rng)
    : config_(std::move(seer)), iql_(layout, iql, rng) {
  CheckOfflineSeerConfig(config_);
  // Q_ξ, V_ξ with the online SEER's initialisation (PyTorch's fan-in uniform), from their own
  // stream, so the backbone draws exactly what IQL alone would.
  q_xi_ = std::make_unique<ConservativeCritic>(layout.obs_size, layout.act_size,
                                               QXiConfig(config_, iql), q_xi_rng);
  noise_rng_ = Rng(q_xi_rng.Next());
}

Action OfflineSeerAgent::Act(const ObsView& obs, ActMode mode, Rng& rng) {
  return iql_.Act(obs, mode, rng);
}

UpdateStats OfflineSeerAgent::Update(const ReplayBatch& b) {
  // Step 1: the conservative estimate on the batch's stored (s, a) and r̂.
  UpdateStats xi;
  for (const auto& [k, v] : q_xi_->Update(b)) xi["xi_" + k] = v;

  // Step 2: IQL with η·L_reg in the actor loss; ξ is constant there (Q_ξ's parameters take no
  // gradient outside its own update).
  IqlActorTerm term;
  if (config_.eta > 0 && config_.reg == "awr") {
    term = [this](const ReplayBatch& batch, const torch::Tensor&, const torch::Tensor&,
                  const torch::Tensor& log_prob, UpdateStats& s) {
      torch::Tensor q, v, w;
      {
        torch::NoGradGuard ng;
        q = q_xi_->Q(batch.obs, batch.action);
        v = q_xi_->V(batch.obs);
      }
      auto loss = OfflineSeerAwrLoss(log_prob, q, v, config_.eta, config_.tau_reg,
                                     config_.reg_max_weight, &w);
      s["reg_loss"] = loss.item<double>();
      s["reg_weight"] = w.mean().item<double>();
      s["xi_adv"] = (q - v).mean().item<double>();
      return loss;
    };
  } else if (config_.eta > 0) {
    // reverse_kl: one reparameterised action per state, ε from the agent's own stream.
    auto gen = at::detail::createCPUGenerator(noise_rng_.Next());
    term = [this, gen](const ReplayBatch& batch, const torch::Tensor& mean,
                       const torch::Tensor& log_std, const torch::Tensor&, UpdateStats& s) {
      const auto eps = torch::empty_like(mean).normal_(0.0, 1.0, gen);
      const BoxSample a = ReparameterisedBoxSample(mean, log_std, eps);
      const auto log_prob = DiagonalGaussianLogProb(a.raw, mean, log_std);
      const auto q = q_xi_->Q(batch.obs, a.clipped);
      auto loss = OfflineSeerReverseKlLoss(log_prob, q, config_.eta, config_.tau_reg);
      s["reg_loss"] = loss.item<double>();
      s["kl"] = ContinuousKlTerm(log_prob.detach(), q.detach(), config_.tau_reg).item<double>();
      return loss;
    };
  }
  UpdateStats s = iql_.Update(b, term);
  s.insert(xi.begin(), xi.end());
  // π's entropy (σ is state-independent): the regularizer's log π term acts on it.
  s["entropy"] = DiagonalGaussianEntropy(iql_.log_std());
  return s;
}

torch::Tensor OfflineSeerAgent::QTheta(const torch::Tensor& obs, const torch::Tensor& act) {
  return iql_.Q(obs, act);
}

torch::Tensor OfflineSeerAgent::QXi(const torch::Tensor& obs, const torch::Tensor& act) {
  torch::NoGradGuard ng;
  return q_xi_->Q(obs, act);
}

void OfflineSeerAgent::Save(ArchiveWriter& ar, const std::string& prefix) const {
  iql_.Save(ar, prefix + "iql/");
  q_xi_->Save(ar, prefix + "q_xi/");
  ByteWriter w;
  w.Put(noise_rng_.state());
  ar.Put(prefix + "seer", w.Take());
}

void OfflineSeerAgent::Load(const ArchiveReader& ar, const std::string& prefix) {
  iql_.Load(ar, prefix + "iql/");
  q_xi_->Load(ar, prefix + "q_xi/");
  ByteReader r(ar.Get(prefix + "seer"), "offline SEER state");
  noise_rng_.set_state(r.Get<Rng::State>());
  r.ExpectEnd();
}

}  // namespace seer
