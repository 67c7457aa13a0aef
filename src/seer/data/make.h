// `seer dataset make`: D4RL-kind datasets from seer's own gym-MuJoCo tasks, on D4RL's recipe
// (issue 19; docs/data.md "Making datasets"). Torch (it runs SAC actors), so a library of its own
// above train/: seer_data itself stays torch-free.
//
// The behaviour policies come from one online SAC run on the true reward (`seer train
// task=gym-hopper method=sac train.actor_every=10000 ...`), which saves its agent at step 0 and
// every actor_every steps to RUN/actors/step_<N>.ckpt. Each save is evaluated on
// `eval_episodes` held-out episodes (deterministic actions, the trainer's Evaluate; cached in
// RUN/actors/returns.csv). Then
//   expert         the final save;
//   medium         the first save after step 0 whose mean return is ≥ 1/3 of the expert's;
//   random         the save at step 0 (the randomly initialised actor);
//   medium-replay  every training transition up to the medium step (seed steps included), from a
//                  deterministic rerun of the same config to that step (RUN/rerun/...), whose
//                  final agent must equal the saved medium actor; a timeout at each 1000-step cut
//                  and at the last, partial episode; float64 like D4RL's;
//   medium-expert  medium ‖ expert (the same rows as the two files made with the same seed).
// random, medium and expert are `rows` steps of the policy acting by sampling (tanh-Gaussian),
// with infos/action_log_probs, infos/qpos and infos/qvel; episodes end at a terminal or the
// 1000-step timeout, and the last row is a timeout unless it is a terminal.
// An unfinished run (or rerun) is resumed from its newest checkpoint first.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "seer/data/d4rl.h"

namespace seer {
class Agent;
struct EnvSpec;
struct RunConfig;
}  // namespace seer

namespace seer::data {

std::vector<std::string> DatasetKinds();

struct MakeOptions {
  std::string run;          // the SAC run directory
  std::string task;         // expected task of the run (empty: the run's)
  std::string kind;         // DatasetKinds()
  std::string out;          // HDF5 file to write
  int64_t rows = 1000000;   // rollout rows (random / medium / expert; medium-expert: each half)
  uint64_t seed = 0;        // seed of the rollouts (episodes and action sampling)
  int eval_episodes = 10;   // held-out episodes per actor save
};

// Makes the dataset and writes it atomically; `say` gets progress lines. Returns it.
D4rlDataset MakeDataset(const MakeOptions& options,
                        const std::function<void(const std::string&)>& say);

// Training transitions (s, a, r, s′, terminated) in order, as D4RL rows: terminals as given;
// a timeout wherever an episode reaches `max_episode_steps` steps without a terminal and at the
// last row when it is no terminal. Checks that s′ of a row that ends no episode is the next
// row's s (the rows are one unbroken stream); throws seer::Error naming the row otherwise.
D4rlDataset TransitionsToD4rl(int obs_dim, int act_dim, const std::vector<float>& obs,
                              const std::vector<float>& actions, const std::vector<float>& rewards,
                              const std::vector<float>& next_obs,
                              const std::vector<uint8_t>& terminals, int64_t max_episode_steps);

// The policy of a run's actor save (RUN/actors/step_<N>.ckpt, written by `train.actor_every`)
// or checkpoint (RUN/checkpoints/step_<N>.ckpt), of any learning agent (SAC, TD3, DQN,
// SAC-discrete): its agent and the run config it holds. Throws seer::Error naming the file when
// it is not one, or its task's sizes differ from `spec`.
std::unique_ptr<Agent> LoadActorSave(const std::string& path, const EnvSpec& spec,
                                     RunConfig* config = nullptr);

// Rows of `a` followed by rows of `b` (same sizes and columns).
D4rlDataset Concatenate(const D4rlDataset& a, const D4rlDataset& b);

}  // namespace seer::data
