// A run directory: runs/<task>/<method>/<name>/ holding
//   config.yaml   the resolved config
//   train.csv     one row per training episode
//   eval.csv      one row per evaluation
//   log.txt       everything the run printed
//   checkpoints/  step_<N>.ckpt files and LATEST (the name of the newest complete one)
#pragma once

#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "seer/core/archive.h"

namespace seer {

class RunDir {
 public:
  // Creates a new run directory; throws seer::Error if it already exists (a run is never
  // overwritten: resume it with --resume or choose another name=).
  static RunDir Create(const std::string& root, const std::string& task, const std::string& method,
                       const std::string& name);
  // Opens an existing run directory for resuming; throws seer::Error naming what is missing.
  // Removes the temp files of writes that a kill cut short (checkpoints/*.tmp).
  // Both take RUN/lock: a second process on the same run gets a seer::Error saying so.
  static RunDir Open(const std::string& path);
  // The same checks, for reading only (its checkpoints, while another process may be writing
  // it): no lock, no clean-up, no log.
  static RunDir Inspect(const std::string& path);

  RunDir(RunDir&&) noexcept;
  RunDir& operator=(RunDir&&) noexcept;
  ~RunDir();

  const std::string& path() const { return path_; }
  std::string File(const std::string& name) const { return path_ + "/" + name; }
  std::string checkpoint_dir() const { return path_ + "/checkpoints"; }

  // Path of the newest complete checkpoint, if any.
  std::optional<std::string> LatestCheckpoint() const;
  // Every checkpoint to try on resume, best first: the file LATEST names, then the other
  // step_<N>.ckpt files from the highest N down. A LATEST naming a missing file adds that path
  // with `missing` set, so that the caller can say so; other entries have it unset.
  struct Candidate {
    std::string path;
    bool missing = false;
  };
  std::vector<Candidate> CheckpointCandidates() const;
  // The newest checkpoint whose every entry reads back with its checksum (resume). The damaged
  // ones before it are renamed to <file>.damaged; `skipped` says why each candidate was passed
  // over. Throws seer::Error when there is no checkpoint, or none is intact.
  struct IntactCheckpoint {
    ArchiveReader archive;
    std::vector<std::string> skipped;  // "<path>: <why>"
  };
  IntactCheckpoint OpenNewestIntactCheckpoint() const;
  // Records `file` (inside checkpoints/) as the newest checkpoint and removes older ones beyond
  // the newest `keep`.
  void CommitCheckpoint(const std::string& file, int keep);

  // Appends a line to log.txt (and flushes); the caller prints to the terminal itself.
  void Log(const std::string& line);

 private:
  RunDir() = default;
  std::string path_;
  std::FILE* log_ = nullptr;
  int lock_fd_ = -1;  // RUN/lock, flock'ed while this object lives
};

// A default run name: <YYYYmmdd-HHMMSS>_seed<seed>.
std::string DefaultRunName(int64_t seed);

}  // namespace seer
