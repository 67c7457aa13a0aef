// The settings of offline SEER (paper Algorithm 2) beyond its IQL backbone, torch-free so that
// the offline trainer's config can hold them (rl/offline_seer.h has the learner). The backbone's
// own values — expectile, the AWR inverse temperature β_awr (`iql.temperature`) and its clip
// (`iql.max_weight`), widths, learning rates, γ — are IqlConfig's (`iql.*` keys).
// docs/algorithms/offline.md, "Offline SEER", gives the reasons for each default.
#pragma once

#include <cstdint>
#include <string>

namespace seer {

struct OfflineSeerConfig {
  // The regularizer η·L_reg toward π̂(a|s) ∝ exp(Q_ξ(s, a)/τ_reg) (eq. pi_regularize,
  // continuous_pi_loss).
  double eta = 0.3;           // η, its weight (the sweep's choice, results/offline/sweep; the
                              // paper gives none offline); 0 turns the term off (Q_ξ is still
                              // learned)
  double tau_reg = 1.0;       // τ_reg, π̂'s temperature (paper: 1, decisions.md item 7)
  std::string reg = "awr";    // how L_reg is estimated: "awr", the forward KL(π̂_D ‖ π) on dataset
                              // actions (in-sample; the default), or "reverse_kl", the paper's
                              // KL(π ‖ π̂) on actions sampled from π (out of sample for Q_ξ)
  double reg_max_weight = 100.0;  // awr: clip of exp((Q_ξ − V_ξ)/τ_reg) (IQL's clip: 100)
  // The conservative estimate Q_ξ, V_ξ (eq. logsumexp_Q, loss_q_xi; decisions.md item 6).
  double beta = 6.0;          // β of T^β (decisions.md items 1, 6: 6; kept by the sweep)
  double max_z = 7.0;         // clip of z = (Q_ξ − V_ξ)/β in V_ξ's Gumbel loss (XQL: 7)
  int64_t hidden = 256;       // width of Q_ξ's and V_ξ's hidden layers (the backbone's: 256)
  int depth = 2;              // their hidden layers (the backbone's: 2)
  double q_lr = 3e-4;         // Adam learning rate of Q_ξ (the backbone's: 3e-4)
  double v_lr = 3e-4;         // Adam learning rate of V_ξ (3e-4)
  double tau = 0.005;         // Polyak rate of V̄_ξ, Q_ξ's bootstrap target (0.005)
};

}  // namespace seer
