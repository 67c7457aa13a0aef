#include "seer/rl/sac.h"

#include <algorithm>
#include <cctype>
#include <cmath>

#include "seer/core/bytes.h"
#include "seer/core/error.h"
#include "seer/nn/adam.h"
#include "seer/nn/init.h"
#include "seer/rl/dqn.h"
#include "seer/rl/mrn.h"

namespace seer {

namespace {

std::string NormaliseTask(std::string t) {
  for (auto& c : t) c = c == '-' ? '_' : static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (t.rfind("dmc_", 0) == 0) t = t.substr(4);
  return t;
}

double TaskLr(const std::string& task) {
  const std::string t = NormaliseTask(task);
  if (t.find("cheetah") != std::string::npos || t.find("walker") != std::string::npos) return 5e-4;
  return 1e-4;  // quadruped_walk, and B_Pref's default for anything else
}

SacConfig Preset(const std::string& task, int64_t width) {
  SacConfig c;
  c.hidden = width;
  c.depth = 2;
  c.batch = width;
  c.actor_lr = c.critic_lr = TaskLr(task);
  return c;
}

// Freezes a module's parameters for one scope (the actor step must not build critic weight
// gradients) and restores them, also when an exception leaves the scope.
class FrozenParameters {
 public:
  explicit FrozenParameters(torch::nn::Module& m) : params_(m.parameters()) {
    for (auto& p : params_) p.requires_grad_(false);
  }
  ~FrozenParameters() {
    for (auto& p : params_) p.requires_grad_(true);
  }

 private:
  std::vector<torch::Tensor> params_;
};

}  // namespace

SacConfig SacPaperPreset(const std::string& task) { return Preset(task, 1024); }
SacConfig SacCpuPreset(const std::string& task) { return Preset(task, 256); }

torch::Tensor BoundLogStd(const torch::Tensor& raw, double lo, double hi) {
  return lo + 0.5 * (hi - lo) * (torch::tanh(raw) + 1.0);
}

torch::Tensor TanhGaussianLogProb(const torch::Tensor& u, const torch::Tensor& mu,
                                  const torch::Tensor& log_std) {
  static const double kHalfLog2Pi = 0.5 * std::log(2.0 * M_PI);
  const auto z = (u - mu) * torch::exp(-log_std);
  const auto gaussian = -0.5 * z.pow(2) - log_std - kHalfLog2Pi;
  const auto log_det = 2.0 * (std::log(2.0) - u - torch::softplus(-2.0 * u));  // log(1 − tanh²u)
  return (gaussian - log_det).sum(1);
}

namespace {

using torch::autograd::AutogradContext;
using torch::autograd::variable_list;

// tanh x from one expf: sign(x) (1 − e) / (1 + e), e = exp(−2|x|).
float Tanh(float x) {
  const float e = std::exp(-2.0f * std::fabs(x));
  return std::copysign((1.0f - e) / (1.0f + e), x);
}

struct TanhGaussianFunction : public torch::autograd::Function<TanhGaussianFunction> {
  static variable_list forward(AutogradContext* ctx, torch::Tensor raw, torch::Tensor eps,
                               double lo, double hi) {
    SEER_CHECK(raw.dim() == 2 && eps.dim() == 2 && raw.size(0) == eps.size(0) &&
               raw.size(1) == 2 * eps.size(1) && raw.scalar_type() == torch::kFloat32 &&
               eps.scalar_type() == torch::kFloat32)
        << "TanhGaussianSample: raw must be [B, 2A] and eps [B, A], float32";
    const auto r = raw.contiguous();
    const auto e = eps.contiguous();
    const int64_t B = e.size(0), A = e.size(1);
    auto action = torch::empty({B, A}, r.options());
    auto logp = torch::empty({B}, r.options());
    // Saved for the backward: tanh(raw log σ) and σ ε per element.
    auto th = torch::empty({B, A}, r.options());
    auto sigma_eps = torch::empty({B, A}, r.options());
    const float* pr = r.data_ptr<float>();
    const float* pe = e.data_ptr<float>();
    float* pa = action.data_ptr<float>();
    float* pl = logp.data_ptr<float>();
    float* pt = th.data_ptr<float>();
    float* ps = sigma_eps.data_ptr<float>();
    // Single precision, three exponentials and a logarithm an element (libm's tanhf and expm1f
    // cost several times expf): tanh x = sign(x) (1 − e) / (1 + e) with e = exp(−2|x|), for the
    // raw log σ and for u, and softplus(−2u) = max(−2u, 0) + log(1 + e). Absolute errors are a
    // few float ulps of 1.
    const float half_range = static_cast<float>(0.5 * (hi - lo)), low = static_cast<float>(lo);
    const double log2 = std::log(2.0), half_log_2pi = 0.5 * std::log(2.0 * M_PI);
    for (int64_t b = 0; b < B; ++b) {
      double lp = 0;
      for (int64_t i = 0; i < A; ++i) {
        const float mu = pr[b * 2 * A + i];
        const float t = Tanh(pr[b * 2 * A + A + i]);
        const float log_std = low + half_range * (t + 1.0f);
        const float eps_i = pe[b * A + i];
        const float se = std::exp(log_std) * eps_i;
        const float u = mu + se;
        const float e = std::exp(-2.0f * std::fabs(u));
        const float softplus = std::max(-2.0f * u, 0.0f) + std::log(1.0f + e);
        // log N(u; μ, σ) − log(1 − tanh²u), the latter as 2 (log 2 − u − softplus(−2u)).
        lp += -0.5 * eps_i * eps_i - log_std - half_log_2pi - 2.0 * (log2 - u - softplus);
        pa[b * A + i] = std::copysign((1.0f - e) / (1.0f + e), u);
        pt[b * A + i] = t;
        ps[b * A + i] = se;
      }
      pl[b] = static_cast<float>(lp);
    }
    ctx->save_for_backward({action, th, sigma_eps});
    ctx->saved_data["half_range"] = 0.5 * (hi - lo);
    return {action, logp};
  }

  static variable_list backward(AutogradContext* ctx, variable_list grad_output) {
    const auto saved = ctx->get_saved_variables();
    const auto& action = saved[0];
    const auto& th = saved[1];
    const auto& sigma_eps = saved[2];
    const double half_range = ctx->saved_data["half_range"].toDouble();
    const int64_t B = action.size(0), A = action.size(1);
    // An output the loss does not reach has no gradient: zeros.
    const auto ga = grad_output[0].defined() ? grad_output[0].contiguous()
                                             : torch::zeros({B, A}, action.options());
    const auto gl = grad_output[1].defined() ? grad_output[1].contiguous()
                                             : torch::zeros({B}, action.options());
    auto graw = torch::empty({B, 2 * A}, action.options());
    const float* pa = action.data_ptr<float>();
    const float* pt = th.data_ptr<float>();
    const float* ps = sigma_eps.data_ptr<float>();
    const float* pga = ga.data_ptr<float>();
    const float* pgl = gl.data_ptr<float>();
    float* pg = graw.data_ptr<float>();
    for (int64_t b = 0; b < B; ++b) {
      const double g_lp = pgl[b];
      for (int64_t i = 0; i < A; ++i) {
        const double a = pa[b * A + i], t = pt[b * A + i];
        const double g_u = pga[b * A + i] * (1.0 - a * a) + g_lp * 2.0 * a;
        const double g_log_std = g_u * ps[b * A + i] - g_lp;
        pg[b * 2 * A + i] = static_cast<float>(g_u);
        pg[b * 2 * A + A + i] = static_cast<float>(g_log_std * half_range * (1.0 - t * t));
      }
    }
    return {graw, torch::Tensor(), torch::Tensor(), torch::Tensor()};
  }
};

}  // namespace

std::pair<torch::Tensor, torch::Tensor> TanhGaussianSample(const torch::Tensor& raw,
                                                           const torch::Tensor& eps, double lo,
                                                           double hi) {
  const auto out = TanhGaussianFunction::apply(raw, eps, lo, hi);
  return {out[0], out[1]};
}

torch::Tensor SacCriticTarget(const torch::Tensor& reward, const torch::Tensor& not_done,
                              const torch::Tensor& min_q_next, const torch::Tensor& logp_next,
                              double alpha, double gamma) {
  return reward + gamma * not_done * (min_q_next - alpha * logp_next);
}

torch::Tensor SacActorLoss(const torch::Tensor& logp, const torch::Tensor& min_q, double alpha) {
  return (alpha * logp - min_q).mean();
}

torch::Tensor TemperatureLoss(const torch::Tensor& log_alpha, const torch::Tensor& logp,
                              double target_entropy) {
  return (log_alpha.exp() * (-logp.detach() - target_entropy)).mean();
}

torch::Tensor ContinuousKlTerm(const torch::Tensor& logp, const torch::Tensor& q_xi, double tau_reg) {
  return (logp - q_xi / tau_reg).mean();
}

torch::Tensor ContinuousRegularizerLoss(const torch::Tensor& logp, const torch::Tensor& q_xi,
                                        double eta, double tau_reg, bool alpha_temperature,
                                        double alpha) {
  if (alpha_temperature) return eta * (alpha * logp - q_xi).mean();
  return eta * ContinuousKlTerm(logp, q_xi, tau_reg);
}

DoubleQCriticImpl::DoubleQCriticImpl(int64_t obs, int64_t act, int64_t hidden, int depth) {
  const MlpOptions o{
      .input = obs + act, .output = 1, .hidden = hidden, .depth = depth, .vector_output = true};
  q1_ = register_module("q1", Mlp(o));
  q2_ = register_module("q2", Mlp(o));
}

std::pair<torch::Tensor, torch::Tensor> DoubleQCriticImpl::forward(const torch::Tensor& obs,
                                                                   const torch::Tensor& act) {
  const auto x = torch::cat({obs, act}, 1);
  return {q1_->forward(x).squeeze(1), q2_->forward(x).squeeze(1)};
}

GaussianActorImpl::GaussianActorImpl(int64_t obs, int64_t act, int64_t hidden, int depth,
                                     double log_std_min, double log_std_max)
    : act_(act), lo_(log_std_min), hi_(log_std_max) {
  net_ = register_module(
      "net", Mlp(MlpOptions{.input = obs, .output = 2 * act, .hidden = hidden, .depth = depth}));
}

std::pair<torch::Tensor, torch::Tensor> GaussianActorImpl::forward(const torch::Tensor& obs) {
  const auto out = net_->forward(obs);
  return {out.narrow(1, 0, act_), BoundLogStd(out.narrow(1, act_, act_), lo_, hi_)};
}

std::unique_ptr<torch::optim::Optimizer> MakeOptimizer(std::vector<torch::Tensor> params, double lr,
                                                       double beta1, double beta2,
                                                       OptimizerKind kind, double weight_decay) {
  if (kind == OptimizerKind::kAdamW) {
    return std::make_unique<torch::optim::AdamW>(
        params, torch::optim::AdamWOptions(lr).betas({beta1, beta2}).weight_decay(weight_decay));
  }
  return std::make_unique<FusedAdam>(params,
                                              torch::optim::AdamOptions(lr).betas({beta1, beta2}));
}

void SetLearningRate(torch::optim::Optimizer& opt, double lr, OptimizerKind kind) {
  for (auto& g : opt.param_groups()) {
    if (kind == OptimizerKind::kAdamW) {
      static_cast<torch::optim::AdamWOptions&>(g.options()).lr(lr);
    } else {
      static_cast<torch::optim::AdamOptions&>(g.options()).lr(lr);
    }
  }
}

SacAgent::SacAgent(const StepLayout& layout, SacConfig config, Rng& rng)
    : layout_(layout), config_(config), act_buf_(layout.act_size) {
  SEER_CHECK(layout.num_actions == 0 && layout.act_size > 0) << "SAC needs a continuous action space";
  SEER_CHECK(config_.actor_update_frequency > 0 && config_.critic_target_update_frequency > 0)
      << "SAC: update frequencies must be positive";
  actor_ = GaussianActor(layout_.obs_size, layout_.act_size, config_.hidden, config_.depth,
                         config_.log_std_min, config_.log_std_max);
  InitOrthogonal(*actor_, rng);
  actor_opt_ = MakeOptimizer(actor_->parameters(), config_.actor_lr, config_.beta1, config_.beta2,
                             config_.optimizer, config_.weight_decay);
  log_alpha_ = torch::full({1}, std::log(config_.init_temperature)).requires_grad_(true);
  alpha_opt_ = MakeOptimizer({log_alpha_}, config_.alpha_lr, config_.beta1, config_.beta2,
                             config_.optimizer, 0.0);
  target_entropy_ = config_.target_entropy_per_dim * static_cast<double>(layout_.act_size);
  noise_rng_ = Rng(rng.Next());
  BuildCritic(rng);
}

TwinCritic MakeTwinCritic(const StepLayout& layout, int64_t hidden, int depth, double lr,
                          double beta1, double beta2, OptimizerKind kind, double weight_decay,
                          Rng& rng) {
  TwinCritic t;
  t.critic = DoubleQCritic(layout.obs_size, layout.act_size, hidden, depth);
  t.target = DoubleQCritic(layout.obs_size, layout.act_size, hidden, depth);
  InitOrthogonal(*t.critic, rng);
  HardUpdate(*t.target, *t.critic);
  for (auto& p : t.target->parameters()) p.requires_grad_(false);
  t.optimizer = MakeOptimizer(t.critic->parameters(), lr, beta1, beta2, kind, weight_decay);
  return t;
}

ContinuousRegularizer MakeContinuousRegularizer(ContinuousQ q_xi, double eta, double tau_reg) {
  SEER_CHECK(tau_reg > 0) << "continuous regularizer: τ_reg must be positive, got " << tau_reg;
  return ContinuousRegularizer{std::move(q_xi), eta, tau_reg};
}

void SacAgent::BuildCritic(Rng& rng) {
  auto t = MakeTwinCritic(layout_, config_.hidden, config_.depth, config_.critic_lr, config_.beta1,
                          config_.beta2, config_.optimizer, config_.weight_decay, rng);
  critic_ = t.critic;
  critic_target_ = t.target;
  critic_opt_ = std::move(t.optimizer);
}

void SacAgent::SetRegularizer(ContinuousQ q_xi, double eta, double tau_reg,
                              bool alpha_temperature) {
  reg_ = MakeContinuousRegularizer(std::move(q_xi), eta, tau_reg);
  reg_.alpha_temperature = alpha_temperature;
}

Action SacAgent::Act(const ObsView& obs, ActMode mode, Rng& rng) {
  return Draw(obs, mode, rng, nullptr);
}

std::vector<double> SoftMonteCarloReturns(const std::vector<float>& reward,
                                          const std::vector<double>& logp,
                                          const std::vector<int64_t>& episode_end, double gamma,
                                          double alpha) {
  SEER_CHECK(reward.size() == logp.size()) << "SoftMonteCarloReturns: reward and logp differ in size";
  std::vector<double> g(reward.size());
  int64_t start = 0;
  for (const int64_t end : episode_end) {
    SEER_CHECK(end >= start && end <= static_cast<int64_t>(reward.size()))
        << "SoftMonteCarloReturns: episode ends must increase within the steps";
    for (int64_t t = end - 1; t >= start; --t) {
      g[t] = reward[t] + (t == end - 1 ? 0.0 : gamma * (g[t + 1] - alpha * logp[t + 1]));
    }
    start = end;
  }
  return g;
}

Action SacAgent::ActWithLogProb(const ObsView& obs, Rng& rng, double* log_prob) {
  return Draw(obs, ActMode::kExplore, rng, log_prob);
}

Action SacAgent::Draw(const ObsView& obs, ActMode mode, Rng& rng, double* log_prob) {
  torch::InferenceMode guard;
  ObservationToTensor(obs, layout_, obs_buf_);
  auto [mu, log_std] = actor_->forward(obs_buf_);
  const auto m = mu.contiguous(), ls = log_std.contiguous();
  const float* pm = m.data_ptr<float>();
  const float* pl = ls.data_ptr<float>();
  // log π: log N(u; μ, σ) − log(1 − tanh(u)²) per dimension, in the stable form of
  // TanhGaussianLogProb.
  const double kHalfLog2Pi = 0.5 * std::log(2.0 * M_PI);
  double lp = 0;
  for (int64_t i = 0; i < layout_.act_size; ++i) {
    double u = pm[i];
    if (mode == ActMode::kExplore) {
      const double eps = rng.Normal();
      u += std::exp(static_cast<double>(pl[i])) * eps;
      if (log_prob) {
        const double softplus = std::log1p(std::exp(-std::fabs(2 * u))) + std::max(-2 * u, 0.0);
        lp += -0.5 * eps * eps - pl[i] - kHalfLog2Pi - 2 * (std::log(2.0) - u - softplus);
      }
    }
    act_buf_[i] = static_cast<float>(std::tanh(u));
  }
  if (log_prob) *log_prob = lp;
  return Action::Continuous(act_buf_);
}

std::pair<torch::Tensor, torch::Tensor> SacAgent::Sample(const torch::Tensor& obs,
                                                         at::Generator& gen) {
  const auto raw = actor_->raw(obs);
  const auto eps = torch::empty({raw.size(0), layout_.act_size}).normal_(0.0, 1.0, gen);
  return TanhGaussianSample(raw, eps, actor_->log_std_min(), actor_->log_std_max());
}

UpdateStats SacAgent::Update(const ReplayBatch& b, const DiscreteRegularizer* reg, int64_t env_step) {
  SEER_CHECK(reg == nullptr) << "SAC: the discrete regularizer does not apply; use SetRegularizer";
  UpdateStats s;
  ++updates_;
  auto gen = at::detail::createCPUGenerator(noise_rng_.Next());
  const double alpha = log_alpha_.exp().item<double>();
  // Critic.
  torch::Tensor target;
  {
    torch::NoGradGuard ng;
    const auto [a_next, logp_next] = Sample(b.next_obs, gen);
    const auto [tq1, tq2] = critic_target_->forward(b.next_obs, a_next);
    target = SacCriticTarget(b.reward, b.not_done, torch::min(tq1, tq2), logp_next, alpha,
                             config_.gamma);
  }
  const auto [q1, q2] = critic_->forward(b.obs, b.action);
  const auto critic_loss = torch::mse_loss(q1, target) + torch::mse_loss(q2, target);
  DropGradients(*critic_opt_);  // every critic parameter takes a gradient
  critic_loss.backward();
  critic_opt_->step();
  s["critic_loss"] = critic_loss.item<double>();
  // Actor and temperature.
  if (updates_ % config_.actor_update_frequency == 0) {
    torch::Tensor logp, actor_loss;
    {
      FrozenParameters frozen(*critic_);
      auto [a, lp] = Sample(b.obs, gen);
      logp = lp;
      const auto [aq1, aq2] = critic_->forward(b.obs, a);
      actor_loss = SacActorLoss(logp, torch::min(aq1, aq2), alpha);
      if (reg_.active()) {
        const auto q_xi = reg_.q_xi(b.obs, a);
        actor_loss = actor_loss + ContinuousRegularizerLoss(logp, q_xi, reg_.eta, reg_.tau_reg,
                                                            reg_.alpha_temperature, alpha);
        // The KL (less log Z) at the temperature in use.
        const double tau = reg_.alpha_temperature ? alpha : reg_.tau_reg;
        s[kRegularizerStat] = ContinuousKlTerm(logp.detach(), q_xi.detach(), tau).item<double>();
      }
      DropGradients(*actor_opt_);
      actor_loss.backward();
      actor_opt_->step();
    }
    s["actor_loss"] = actor_loss.item<double>();
    s["entropy"] = -logp.mean().item<double>();
    if (config_.learnable_temperature) {
      const auto alpha_loss = TemperatureLoss(log_alpha_, logp, target_entropy_);
      alpha_opt_->zero_grad();
      alpha_loss.backward();
      alpha_opt_->step();
      s["alpha_loss"] = alpha_loss.item<double>();
    }
  }
  if (updates_ % config_.critic_target_update_frequency == 0) {
    SoftUpdate(*critic_target_, *critic_, config_.tau);
  }
  s["alpha"] = alpha;
  return s;
}

void SacAgent::ResetCritic(Rng& rng) { BuildCritic(rng); }

std::pair<torch::Tensor, torch::Tensor> SacAgent::MrnVirtualQ(const ReplayBatch& b,
                                                              const torch::Tensor& r_hat,
                                                              const torch::Tensor& outer_obs,
                                                              const torch::Tensor& outer_act,
                                                              Rng& rng) {
  auto gen = at::detail::createCPUGenerator(rng.Next());
  const double alpha = log_alpha_.exp().item<double>();
  torch::Tensor next_value;  // min Q̄(s′, ã′) − α log π(ã′|s′), detached
  {
    torch::NoGradGuard ng;
    const auto [a_next, logp_next] = Sample(b.next_obs, gen);
    const auto [tq1, tq2] = critic_target_->forward(b.next_obs, a_next);
    next_value = torch::min(tq1, tq2) - alpha * logp_next;
  }
  const auto target = r_hat + config_.gamma * b.not_done * next_value;
  // The virtual critic: copies of the critic's tensors, leaves of their own graph.
  std::vector<torch::Tensor> theta;
  for (const auto& p : critic_->parameters()) {
    theta.push_back(p.detach().clone().requires_grad_(true));
  }
  return seer::MrnVirtualQ(theta, torch::cat({b.obs, b.action}, 1), target,
                           torch::cat({outer_obs, outer_act}, 1), config_.critic_lr);
}

std::pair<torch::Tensor, torch::Tensor> SacAgent::Critic(const torch::Tensor& obs,
                                                         const torch::Tensor& act) {
  torch::InferenceMode guard;
  return critic_->forward(obs, act);
}

torch::Tensor SacAgent::QValues(const torch::Tensor& obs) {
  torch::InferenceMode guard;
  const auto mu = actor_->forward(obs).first;
  const auto [q1, q2] = critic_->forward(obs, torch::tanh(mu));
  return torch::min(q1, q2).unsqueeze(1);
}

void SacAgent::SetLearningRates() {
  SetLearningRate(*actor_opt_, config_.actor_lr, config_.optimizer);
  SetLearningRate(*critic_opt_, config_.critic_lr, config_.optimizer);
  SetLearningRate(*alpha_opt_, config_.alpha_lr, config_.optimizer);
}

void SacAgent::Save(ArchiveWriter& ar, const std::string& prefix) const {
  ar.Put(prefix + "nets",
         SaveModules({{"actor", actor_.ptr().get()}, {"critic", critic_.ptr().get()},
                      {"critic_target", critic_target_.ptr().get()}},
                     {{"actor_opt", actor_opt_.get()}, {"critic_opt", critic_opt_.get()},
                      {"alpha_opt", alpha_opt_.get()}}));
  ByteWriter w;
  w.Put(log_alpha_.item<float>());
  w.Put(updates_);
  for (uint64_t x : noise_rng_.state()) w.Put(x);
  ar.Put(prefix + "counters", w.Take());
}

void SacAgent::Load(const ArchiveReader& ar, const std::string& prefix) {
  LoadModules(ar.Get(prefix + "nets"), "SAC agent",
              {{"actor", actor_.ptr().get()}, {"critic", critic_.ptr().get()},
               {"critic_target", critic_target_.ptr().get()}},
              {{"actor_opt", actor_opt_.get()}, {"critic_opt", critic_opt_.get()},
               {"alpha_opt", alpha_opt_.get()}});
  SetLearningRates();
  ByteReader r(ar.Get(prefix + "counters"), "SAC counters");
  const float log_alpha = r.Get<float>();
  updates_ = r.Get<int64_t>();
  Rng::State st;
  for (auto& x : st) x = r.Get<uint64_t>();
  r.ExpectEnd();
  noise_rng_.set_state(st);
  for (auto& p : critic_target_->parameters()) p.requires_grad_(false);
  torch::NoGradGuard ng;
  log_alpha_.fill_(log_alpha);
}

}  // namespace seer
