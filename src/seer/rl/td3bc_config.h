// The TD3+BC settings, torch-free so that the offline trainer's config can hold them
// (rl/td3bc.h has the learner).
#pragma once

#include <cstdint>

namespace seer {

struct Td3BcConfig {
  int64_t hidden = 256;          // width of every hidden layer of π and Q_1, Q_2 (paper: 256)
  int depth = 2;                 // hidden layers (paper: 2)
  double actor_lr = 3e-4;        // Adam learning rate of π (paper: 3e-4)
  double critic_lr = 3e-4;       // Adam learning rate of Q_1, Q_2 (paper: 3e-4)
  double gamma = 0.99;           // discount γ (paper: 0.99)
  double tau = 0.005;            // Polyak rate of Q̄ and π̄ (paper: 0.005)
  double policy_noise = 0.2;     // σ̃ of the target policy smoothing (paper: 0.2 · max action)
  double noise_clip = 0.5;       // c, clip of the smoothing noise (paper: 0.5 · max action)
  int64_t policy_delay = 2;      // critic updates per actor update d (paper: 2)
  double alpha = 2.5;            // α of λ = α / E|Q| (paper: 2.5)
  double state_eps = 1e-3;       // added to σ_s in the state normalisation (paper: 1e-3)
};

}  // namespace seer
