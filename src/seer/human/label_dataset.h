// `seer label dataset FILE --pairs N --task TASK`: a person labels pairs of segments of an offline
// dataset (DESIGN §1b; docs/human.md). The pairs are those `seer dataset labels --seed S` draws;
// each segment is rendered from the dataset's infos/qpos, infos/qvel through the task's physics
// state restore (gym-hopper, gym-walker2d), published to DIR/labels.sqlite for
// `seer label serve DIR`, and once the session has closed the answers are written as seer's
// offline label file, which `seer offline ... labels=FILE` reads. Torch-free.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "seer/core/env.h"
#include "seer/core/image.h"
#include "seer/data/d4rl.h"
#include "seer/data/labels.h"
#include "seer/human/label_store.h"

namespace seer {

struct LabelDatasetOptions {
  std::string dataset;   // the HDF5 file
  std::string task;      // gym-hopper | gym-walker2d: renders the segments
  int64_t pairs = 100;   // pairs drawn
  int64_t segment = data::kOfflineSegmentLength;  // H
  uint64_t seed = 1;     // the pair draws (those of seer dataset labels --seed) and the swaps
  std::string dir;       // the store's directory (DIR/labels.sqlite); made when missing
  std::string out;       // the label file written (default DIR/offline_labels.txt)
  double timeout_s = 0;  // seconds the session stays open (0: until every pair is answered)
  int frame_size = 128;  // frame width = height
};

// The frames of transitions [start, start + H) of the qlearning view: the physics state of each
// one's raw row set on `task`'s env and rendered. Throws seer::Error naming the dataset, task or
// what is missing.
std::vector<Image> RenderDatasetSegment(const data::D4rlDataset& dataset,
                                        const data::TransitionStore& view, Env& env,
                                        int64_t start, int64_t H, int width, int height);

// The pairs as the store keeps them: segment 1 and 2 are view windows (episode 0, start, H),
// with their clips and a random swap.
std::vector<PairSpec> DatasetPairSpecs(const data::D4rlDataset& dataset,
                                       const data::TransitionStore& view,
                                       const data::OfflineLabels& drawn,
                                       const LabelDatasetOptions& options);

// The closed session's answers as an offline label file's contents (skips counted, not stored;
// withdrawn pairs neither), its statistics recounted against the true reward.
data::OfflineLabels LabelsFromSession(const LabelStore& store, int64_t session_id,
                                      const data::TransitionStore& view,
                                      const data::OfflineLabels& drawn);

// The command: publishes (or takes up again the session of the same pairs in DIR), waits until it
// closes or `keep_waiting` returns false (then it stays open: run the command again), writes the
// label file. Returns the exit status; prints what it does with `say`.
int LabelDatasetCommand(const LabelDatasetOptions& options,
                        const std::function<bool()>& keep_waiting,
                        const std::function<void(const std::string&)>& say);

}  // namespace seer
