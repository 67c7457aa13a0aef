#include "seer/data/dataset_command.h"

#include <csignal>
#include <cstdio>
#include <string>
#include <vector>

#include "seer/core/error.h"
#include "seer/data/labels.h"
#include "seer/envs/registry.h"
#include "seer/replay/episode_store.h"
#include "seer/train/offline_reward.h"
#include "seer/train/trainer.h"

namespace seer::data {
namespace {

void OnSignal(int sig) { StopSignal().store(sig); }

}  // namespace

namespace {

// Disagreement's scorer: mr's reward ensemble (train/offline_reward.h, B-Pref's 3 members of
// 3 × 256, no held-out pairs) trained on the labels so far, from a stream of the seed per round;
// the std across members of P(σ1 ≻ σ2) of each candidate.
CandidateScorer DisagreementScorer(const TransitionStore& view, const LabelsCommandOptions& o) {
  return [&view, o, round = 0](const std::vector<OfflinePair>& labelled,
                               const std::vector<OfflinePair>& candidates) mutable {
    ++round;
    OfflineRewardConfig config;
    config.heldout = 0;
    const StepLayout layout{.obs_size = view.obs_dim, .act_size = view.act_dim};
    const uint64_t seed = Rng(o.seed).Derive("offline_disagreement@" + std::to_string(round)).Next();
    OfflineRewardModel model(view, labelled, o.segment, layout, config, seed);
    const OfflineRewardReport r = model.Fit();
    std::printf("disagreement round %d: the reward ensemble trained on %zu labels (%d epochs, "
                "training accuracy %.3f) scores %zu candidates\n",
                round + 1, labelled.size(), r.epochs, r.train_accuracy, candidates.size());
    std::fflush(stdout);
    return model.Disagreement(view, candidates);
  };
}

}  // namespace

int DatasetLabelsCommand(const LabelsCommandOptions& o) {
  // The dataset, checked against the task's sizes when one is named.
  const D4rlDataset dataset = ReadD4rl(o.dataset);
  if (!o.task.empty()) {
    const StepLayout layout = StepLayout::FromSpec(MakeEnv(o.task)->spec());
    ExpectDimensions(dataset, static_cast<int>(layout.obs_size), static_cast<int>(layout.act_size),
                     o.dataset, o.task);
  }
  const TransitionStore view = QLearningView(dataset);
  OfflineLabels labels;
  if (!o.import_pt.empty()) {
    labels = ImportPtLabels(o.import_pt, dataset, view, o.dataset, o.segment, o.ties);
  } else {
    ScriptedLabelOptions s;
    s.pairs = o.pairs;
    s.teacher = o.teacher;
    s.ties = o.ties;
    s.seed = o.seed;
    s.segment = o.segment;
    s.draw = o.draw;
    s.sampling = o.sampling;
    s.rounds = o.rounds;
    s.multiplier = o.multiplier;
    s.equal_share = o.equal_share;
    labels = MakeScriptedLabels(dataset, view, o.dataset, s, DisagreementScorer(view, o));
  }
  WriteLabels(o.out, labels);
  const auto& st = labels.stats;
  std::printf(
      "wrote %s: %ld labels of %ld pairs (%ld skipped; first %ld, second %ld, equal %ld) on %s "
      "(%ld transitions, segments of %ld)\n"
      "equal share %.4f, oracle agreement %.4f (%.4f without the equal labels); margin %.4f, "
      "thres_skip %.4f, thres_equal %.4f\n",
      o.out.c_str(), st.labelled(), st.asked, st.skipped, st.first, st.second, st.equal,
      o.dataset.c_str(), labels.transitions, labels.segment, st.equal_share(),
      st.oracle_agreement(), st.strict_agreement(), labels.margin, labels.thres_skip,
      labels.thres_equal);
  return 0;
}

int DatasetMakeCommand(const MakeOptions& options) {
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  try {
    const D4rlDataset d = MakeDataset(options, [](const std::string& line) {
      std::printf("%s\n", line.c_str());
      std::fflush(stdout);
    });
    std::printf("content checksum (XXH64, labels' dataset_xxh64): %s\n",
                DatasetChecksum(d).c_str());
  } catch (const Error&) {
    if (StopSignal().load() != 0) {
      std::fprintf(stderr, "interrupted; run the same command again to continue\n");
      return 130;
    }
    throw;
  }
  return 0;
}

}  // namespace seer::data
