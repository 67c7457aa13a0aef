// The IQL settings, torch-free so that the offline trainer's config can hold them
// (rl/iql.h has the learner).
#pragma once

#include <cstdint>

namespace seer {

struct IqlConfig {
  int64_t hidden = 256;           // width of every hidden layer of π, Q_1, Q_2, V (IQL: 256)
  int depth = 2;                  // hidden layers (IQL: 2)
  double actor_lr = 3e-4;         // π's initial Adam learning rate (IQL: 3e-4)
  double critic_lr = 3e-4;        // Q_1, Q_2 Adam learning rate (IQL: 3e-4)
  double value_lr = 3e-4;         // V Adam learning rate (IQL: 3e-4)
  double gamma = 0.99;            // discount γ (IQL: 0.99)
  double tau = 0.005;             // Polyak rate α of the target critic Q̄ (IQL: 0.005)
  double expectile = 0.7;         // τ of the expectile loss L_2^τ (IQL MuJoCo: 0.7)
  double temperature = 3.0;       // β, inverse temperature of the AWR weights (IQL MuJoCo: 3.0);
                                  // 0 weighs every transition 1: behaviour cloning
  double max_weight = 100.0;      // clip of exp(β·(Q − V)) (IQL: 100)
  double log_std_min = -5.0;      // clip of the state-independent log σ (IQL: −5)
  double log_std_max = 2.0;       // (IQL: 2)
  bool cosine_schedule = true;    // π's lr ← lr · ½(1 + cos(π t / T)) (IQL: on)
  int64_t schedule_steps = 0;     // T, the updates of the whole run (IQL: 1M); 0: no decay (the
                                  // offline trainer sets the run's updates)
};

}  // namespace seer
