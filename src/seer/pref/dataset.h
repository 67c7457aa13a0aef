// Preference dataset: labelled segment pairs, a ring of `capacity` pairs (oldest replaced first),
// with the counts of queries asked and answered.
//
// Storage is one contiguous array per field, row i = pair i, side 0 = σ1, side 1 = σ2, so a
// minibatch becomes a tensor without copying row by row. Skipped queries are counted, not stored.
// File format (docs/formats.md): a checkpoint archive with entries `format` ("seer preference
// dataset 1") and `dataset` (the fields, serialized); Save writes it atomically, Load checks every
// size and label code and refuses a dataset made for another task layout.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "seer/pref/label.h"
#include "seer/replay/episode_store.h"

namespace seer {

class PreferenceDataset {
 public:
  PreferenceDataset(StepLayout layout, int64_t segment_length, int64_t capacity = 500000);

  // Stores a labelled pair (label must not be kSkip).
  void Add(const SegmentPair& pair, Label label);
  // Counts a session's queries: `asked` queries sent to the teacher, `answered` of them labelled.
  void CountQueries(int64_t asked, int64_t answered) {
    total_feedback_ += asked;
    labeled_feedback_ += answered;
  }

  int64_t size() const { return size_; }
  int64_t capacity() const { return capacity_; }
  int64_t segment_length() const { return H_; }
  const StepLayout& layout() const { return layout_; }
  int64_t total_feedback() const { return total_feedback_; }    // queries asked
  int64_t labeled_feedback() const { return labeled_feedback_; }  // labels received
  // Number of stored labels of each kind (first, second, equal).
  std::array<int64_t, 3> LabelCounts() const;

  // Row views. side 0 = σ1, 1 = σ2.
  const uint8_t* obs(int64_t i, int side) const {
    return obs_.data() + (i * 2 + side) * H_ * layout_.obs_bytes();
  }
  const float* act(int64_t i, int side) const {
    return act_.data() + (i * 2 + side) * H_ * layout_.act_size;
  }
  const float* mask(int64_t i, int side) const { return mask_.data() + (i * 2 + side) * H_; }
  const float* reward(int64_t i, int side) const { return reward_.data() + (i * 2 + side) * H_; }
  Label label(int64_t i) const { return static_cast<Label>(label_[i]); }
  // Row of the i-th newest stored pair (0: the newest); i < size().
  int64_t NewestRow(int64_t i) const { return (next_ - 1 - i + 2 * capacity_) % capacity_; }
  double TrueReturn(int64_t i, int side) const;
  // Whole arrays (rows of 2 × H steps per pair), for building tensors.
  const std::vector<uint8_t>& obs_data() const { return obs_; }
  const std::vector<float>& act_data() const { return act_; }
  const std::vector<float>& mask_data() const { return mask_; }

  void Save(const std::string& path) const;
  void Load(const std::string& path);
  std::vector<uint8_t> Serialize() const;
  void Deserialize(std::span<const uint8_t> data, const std::string& what);

 private:
  StepLayout layout_;
  int64_t H_, capacity_;
  int64_t size_ = 0, next_ = 0;
  int64_t total_feedback_ = 0, labeled_feedback_ = 0;
  std::vector<uint8_t> obs_;
  std::vector<float> act_, mask_, reward_;
  std::vector<uint8_t> label_;
};

}  // namespace seer
