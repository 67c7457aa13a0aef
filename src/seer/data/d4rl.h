// Offline datasets in D4RL's HDF5 layout, read and written with Debian's libhdf5 (C API).
//
// Sources of the facts (../shared/reference/environments.md §7.1): one row per transition;
// observations (N, obs_dim), next_observations (N, obs_dim), actions (N, act_dim), rewards (N,)
// in float32 (float64 in medium-replay / full-replay files); terminals and timeouts (N,) as numpy
// bool, which h5py stores as an HDF5 enum of int8 {FALSE = 0, TRUE = 1}; infos/qpos (N, nq),
// infos/qvel (N, nv), infos/action_log_probs (N,); metadata/* (algorithm, iteration, the
// behaviour policy's weights and strings). Only observations, actions, rewards, terminals and
// timeouts are required; the others are optional, as in D4RL's random and medium-expert files.
//
// In memory every float column is float32, row-major; `float_type` remembers the file's
// element type so that a file is written back as it was read. Reading checks the layout (each
// key's rank, shape, dtype and row count) and the values (finite floats, bools 0 or 1) and stops
// with a seer::Error naming the file and the key. Writing is atomic (the file is built in memory
// by HDF5's core driver, then written through WriteFileAtomic: temp file, fsync, rename).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace seer::data {

enum class FloatType { kFloat32, kFloat64 };

// One dataset under metadata/ (its path below metadata/, e.g. "policy/fc0/weight").
struct MetadataEntry {
  enum class Kind { kString, kInteger, kFloat };
  std::string name;
  Kind kind = Kind::kString;
  std::vector<int64_t> shape;   // empty for a scalar
  std::string text;             // kString
  std::vector<int64_t> ints;    // kInteger, row-major
  std::vector<double> floats;   // kFloat, row-major
  FloatType float_type = FloatType::kFloat32;  // kFloat: element type in the file
};

struct D4rlDataset {
  int64_t rows = 0;
  int obs_dim = 0;
  int act_dim = 0;
  FloatType float_type = FloatType::kFloat32;  // of the file's float columns

  // Required columns.
  std::vector<float> observations;  // rows x obs_dim
  std::vector<float> actions;       // rows x act_dim
  std::vector<float> rewards;       // rows
  std::vector<uint8_t> terminals;   // rows, 0 or 1
  std::vector<uint8_t> timeouts;    // rows, 0 or 1

  // Optional columns (empty when the file has none).
  std::vector<float> next_observations;  // rows x obs_dim
  int nq = 0, nv = 0;
  std::vector<float> qpos;              // rows x nq (infos/qpos)
  std::vector<float> qvel;              // rows x nv (infos/qvel)
  std::vector<float> action_log_probs;  // rows (infos/action_log_probs)

  std::vector<MetadataEntry> metadata;

  // The root attribute seer_content_xxh64 of the file read (ContentChecksum when seer wrote
  // it), or "" for files from elsewhere, which carry none. Not written: WriteD4rl computes it.
  std::string stored_checksum;

  const MetadataEntry* FindMetadata(const std::string& name) const;
};

// XXH64 (16 hex digits) of everything a read returns: the sizes, every column, and the
// metadata in name order with each float at the precision of its file type. WriteD4rl stores it
// as the root attribute seer_content_xxh64 and ReadD4rl compares it, so that a damaged file
// seer wrote (a flipped bit inside a column, which HDF5 itself does not check) is an error.
std::string ContentChecksum(const D4rlDataset& dataset);

// Bounds on the child process that decodes a file (below). Zero fields take the defaults
// computed from the file's size: 60 s plus 1 s per 4 MB, and 512 MiB plus 64 bytes per byte of
// the file above what the process uses already. A corrupt file that makes libhdf5 loop or
// allocate gigabytes is then an error, not a hang.
struct ReaderLimits {
  double seconds = 0;        // wall-clock deadline of the child
  int64_t memory_bytes = 0;  // more data memory than the caller has (RLIMIT_DATA)
};
ReaderLimits DefaultReaderLimits(const std::string& path);

// Reads a D4RL-layout file; throws seer::Error naming the file and the key on bad input.
// libhdf5 decodes the file in a child process (docs/data.md, "Bad input"): a crash of the
// library on a corrupt file, or a child past `limits`, is an error here, not a crash or hang.
D4rlDataset ReadD4rl(const std::string& path, ReaderLimits limits = {});
// The same read, decoded in this process: for the benchmark of the child's cost only, never
// for a file from elsewhere.
D4rlDataset ReadD4rlInProcess(const std::string& path);

struct WriteOptions {
  int gzip_level = 4;          // 0 writes contiguous, uncompressed datasets
  int64_t chunk_rows = 10000;  // rows per chunk when compressed
};
// Writes `dataset` in D4RL's layout (floats as dataset.float_type) atomically. Checks the
// dataset's own consistency first (sizes, finite values) and writes nothing when it fails.
void WriteD4rl(const std::string& path, const D4rlDataset& dataset, const WriteOptions& options = {});

// Checks sizes and values; throws seer::Error prefixed with `where` naming the column.
void Validate(const D4rlDataset& dataset, const std::string& where);

// Throws seer::Error (prefixed with `where`, the file) when the dataset's observation or action
// size is not the task's: a dataset of another task.
void ExpectDimensions(const D4rlDataset& dataset, int obs_dim, int act_dim,
                      const std::string& where, const std::string& task);

// ---- d4rl.qlearning_dataset ----------------------------------------------------------------
//
// d4rl's view (environments.md §7.1): for every row i < N − 1 whose timeouts[i] is false, the
// transition (observations[i], actions[i], rewards[i], observations[i + 1], terminals[i]). It
// takes the next observation from row i + 1, not from next_observations; a row with a timeout
// is dropped (its row i + 1 starts another episode), and so is the last row.
//
// The store is one contiguous float32 buffer, row-major, one transition per row laid out as
// [observation | action | reward | next observation | done], so a batch sampler gathers a row
// with one copy (or one index_select of a tensor made over `values`).
struct TransitionStore {
  int64_t size = 0;
  int obs_dim = 0;
  int act_dim = 0;
  std::vector<float> values;       // size x stride()
  std::vector<int64_t> source_row;  // the raw row of each transition

  int stride() const { return 2 * obs_dim + act_dim + 2; }
  int action_offset() const { return obs_dim; }
  int reward_offset() const { return obs_dim + act_dim; }
  int next_observation_offset() const { return obs_dim + act_dim + 1; }
  int done_offset() const { return 2 * obs_dim + act_dim + 1; }
  const float* row(int64_t i) const { return values.data() + i * stride(); }
  const float* observation(int64_t i) const { return row(i); }
  const float* action(int64_t i) const { return row(i) + action_offset(); }
  float reward(int64_t i) const { return row(i)[reward_offset()]; }
  const float* next_observation(int64_t i) const { return row(i) + next_observation_offset(); }
  bool done(int64_t i) const { return row(i)[done_offset()] != 0.0f; }
};

TransitionStore QLearningView(const D4rlDataset& dataset);

// ---- Trajectories --------------------------------------------------------------------------
//
// Raw rows split into trajectories: one ends at a row with terminals or timeouts set, and the
// rows after the last such row form a final, unfinished trajectory.
struct Trajectory {
  int64_t begin = 0;  // first row
  int64_t end = 0;    // one past the last row
  double total_return = 0.0;
  bool terminated = false;  // ends with a terminal
  bool timed_out = false;   // ends with a timeout
  int64_t length() const { return end - begin; }
};

std::vector<Trajectory> SplitTrajectories(const D4rlDataset& dataset);

// ---- seer dataset info ---------------------------------------------------------------------
//
// Every key of the file with its shape and dtype, then rows, transitions of the qlearning view,
// trajectories, terminals, timeouts and the min / median / max trajectory return.
std::string DatasetInfo(const std::string& path, ReaderLimits limits = {});

}  // namespace seer::data
