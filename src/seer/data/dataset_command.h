// `seer dataset labels` and `seer dataset make` (cli/main.cc parses the flags; docs/data.md).
#pragma once

#include <cstdint>
#include <string>

#include "seer/data/make.h"

namespace seer::data {

struct LabelsCommandOptions {
  std::string dataset;           // D4RL-layout HDF5 file
  std::string task;              // optional: the dataset must have this task's sizes
  std::string out;               // label file to write
  std::string import_pt;         // PT labels as text (scripts/pt_labels.py to-text); else scripted
  std::string teacher = "oracle";
  std::string ties = "equal";
  int64_t pairs = 500;
  int64_t segment = 100;
  uint64_t seed = 1;
  std::string draw = "trajectory";   // trajectory (PT's) | start: how a segment start is drawn
  std::string sampling = "uniform";  // uniform | disagreement
  int64_t rounds = 1;                // disagreement: rounds (the first uniform)
  int64_t multiplier = 10;           // disagreement: candidates per query
  double equal_share = 0;            // > 0: the equal threshold calibrated to this share
};

// Writes the label file atomically and prints its statistics; returns the exit status.
int DatasetLabelsCommand(const LabelsCommandOptions& options);

// Makes the dataset (resuming the SAC run as needed; SIGINT/SIGTERM checkpoint and stop) and
// prints its rows and content checksum; returns the exit status (130 when interrupted).
int DatasetMakeCommand(const MakeOptions& options);

}  // namespace seer::data
