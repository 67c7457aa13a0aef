// A small D4RL-layout dataset made in memory (no file), shared by the label and HDF5 targets:
// 400 rows, observations of 3, actions of 2, trajectories of 40–90 rows ending in terminals or
// timeouts, rewards that vary, infos/qpos and a metadata string and float array.
#pragma once

#include <cmath>
#include <string>

#include "seer/data/d4rl.h"

namespace seer::fuzz {

inline data::D4rlDataset SmallDataset() {
  data::D4rlDataset d;
  d.rows = 400;
  d.obs_dim = 3;
  d.act_dim = 2;
  const int lengths[] = {60, 90, 40, 80, 70, 60};
  int64_t row = 0;
  for (int t = 0; row < d.rows; ++t) {
    const int64_t len = std::min<int64_t>(lengths[t % 6], d.rows - row);
    for (int64_t i = 0; i < len; ++i, ++row) {
      for (int k = 0; k < 3; ++k) d.observations.push_back(std::sin(0.1f * row + k));
      for (int k = 0; k < 2; ++k) d.actions.push_back(std::cos(0.3f * row + k) * 0.9f);
      d.rewards.push_back(std::sin(0.05f * row) + 0.01f * t);
      const bool last = i + 1 == len;
      d.terminals.push_back(last && t % 2 == 0);
      d.timeouts.push_back(last && t % 2 == 1);
      d.qpos.push_back(0.5f * row);
    }
  }
  d.nq = 1;
  data::MetadataEntry algo;
  algo.name = "algorithm";
  algo.text = "SAC";
  data::MetadataEntry w;
  w.name = "policy/fc0/weight";
  w.kind = data::MetadataEntry::Kind::kFloat;
  w.shape = {2, 2};
  w.floats = {1.0, -2.0, 0.5, 4.0};
  d.metadata = {algo, w};
  return d;
}

// The dataset above and its qlearning view, made once per process.
struct DatasetFixture {
  data::D4rlDataset dataset = SmallDataset();
  data::TransitionStore view = data::QLearningView(dataset);
};

inline const DatasetFixture& GetDatasetFixture() {
  static const DatasetFixture f;
  return f;
}

}  // namespace seer::fuzz
