#include "seer/pref/dataset.h"

#include <cstring>

#include "seer/core/archive.h"
#include "seer/core/bytes.h"
#include "seer/core/error.h"
#include "seer/core/fs.h"

namespace seer {

PreferenceDataset::PreferenceDataset(StepLayout layout, int64_t segment_length, int64_t capacity)
    : layout_(layout), H_(segment_length), capacity_(capacity) {
  SEER_CHECK(segment_length >= 1 && capacity >= 1) << "dataset needs H >= 1 and capacity >= 1";
}

void PreferenceDataset::Add(const SegmentPair& pair, Label label) {
  SEER_CHECK(label != Label::kSkip) << "skipped queries are counted, not stored";
  const int64_t ob = layout_.obs_bytes() * H_, ac = layout_.act_size * H_;
  for (const Segment* s : {&pair.first, &pair.second}) {
    SEER_CHECK(s->length == H_ && static_cast<int64_t>(s->obs.size()) == ob &&
               static_cast<int64_t>(s->act.size()) == ac)
        << "segment does not match the dataset's layout (H " << H_ << ")";
  }
  // Grow until full, then overwrite the oldest row.
  const int64_t i = next_;
  if (size_ < capacity_) {
    obs_.resize((size_ + 1) * 2 * ob);
    act_.resize((size_ + 1) * 2 * ac);
    mask_.resize((size_ + 1) * 2 * H_);
    reward_.resize((size_ + 1) * 2 * H_);
    label_.resize(size_ + 1);
    ++size_;
  }
  int side = 0;
  for (const Segment* s : {&pair.first, &pair.second}) {
    std::memcpy(obs_.data() + (i * 2 + side) * ob, s->obs.data(), ob);
    std::memcpy(act_.data() + (i * 2 + side) * ac, s->act.data(), ac * sizeof(float));
    std::memcpy(mask_.data() + (i * 2 + side) * H_, s->mask.data(), H_ * sizeof(float));
    std::memcpy(reward_.data() + (i * 2 + side) * H_, s->reward.data(), H_ * sizeof(float));
    ++side;
  }
  label_[i] = static_cast<uint8_t>(label);
  next_ = (next_ + 1) % capacity_;
}

std::array<int64_t, 3> PreferenceDataset::LabelCounts() const {
  std::array<int64_t, 3> c{0, 0, 0};
  for (int64_t i = 0; i < size_; ++i) c[label_[i]]++;
  return c;
}

double PreferenceDataset::TrueReturn(int64_t i, int side) const {
  double r = 0;
  for (int64_t t = 0; t < H_; ++t) r += mask(i, side)[t] * reward(i, side)[t];
  return r;
}

std::vector<uint8_t> PreferenceDataset::Serialize() const {
  ByteWriter w;
  w.Put(layout_);
  w.Put(H_);
  w.Put(capacity_);
  w.Put(size_);
  w.Put(next_);
  w.Put(total_feedback_);
  w.Put(labeled_feedback_);
  w.PutVector(obs_);
  w.PutVector(act_);
  w.PutVector(mask_);
  w.PutVector(reward_);
  w.PutVector(label_);
  return w.Take();
}

void PreferenceDataset::Deserialize(std::span<const uint8_t> data, const std::string& what) {
  ByteReader r(data, what);
  const auto layout = r.Get<StepLayout>();
  const auto H = r.Get<int64_t>();
  if (layout.obs_size != layout_.obs_size || layout.obs_dtype != layout_.obs_dtype ||
      layout.act_size != layout_.act_size || layout.num_actions != layout_.num_actions ||
      H != H_) {
    throw Error(what + ": the dataset's layout (observation " + std::to_string(layout.obs_size) +
                ", action " + std::to_string(layout.act_size) + ", segment " +
                std::to_string(H) + ") does not match this task");
  }
  PreferenceDataset d(layout_, H_, r.Get<int64_t>());
  d.size_ = r.Get<int64_t>();
  d.next_ = r.Get<int64_t>();
  d.total_feedback_ = r.Get<int64_t>();
  d.labeled_feedback_ = r.Get<int64_t>();
  d.obs_ = r.GetVector<uint8_t>();
  d.act_ = r.GetVector<float>();
  d.mask_ = r.GetVector<float>();
  d.reward_ = r.GetVector<float>();
  d.label_ = r.GetVector<uint8_t>();
  r.ExpectEnd();
  // The count first, against a size already read (so that the products below cannot overflow).
  if (d.size_ < 0 || static_cast<int64_t>(d.label_.size()) != d.size_) {
    throw Error(what + ": sizes are inconsistent");
  }
  const int64_t rows = d.size_ * 2;
  if (d.size_ > d.capacity_ || d.next_ < 0 || d.next_ >= d.capacity_ ||
      static_cast<int64_t>(d.obs_.size()) != rows * H_ * layout_.obs_bytes() ||
      static_cast<int64_t>(d.act_.size()) != rows * H_ * layout_.act_size ||
      static_cast<int64_t>(d.mask_.size()) != rows * H_ ||
      static_cast<int64_t>(d.reward_.size()) != rows * H_ ||
      static_cast<int64_t>(d.label_.size()) != d.size_) {
    throw Error(what + ": sizes are inconsistent");
  }
  for (uint8_t l : d.label_) {
    if (l > static_cast<uint8_t>(Label::kEqual)) throw Error(what + ": invalid label code");
  }
  *this = std::move(d);
}

void PreferenceDataset::Save(const std::string& path) const {
  ArchiveWriter a;
  a.PutText("format", "seer preference dataset 1");
  a.Put("dataset", Serialize());
  a.Save(path);
}

void PreferenceDataset::Load(const std::string& path) {
  const ArchiveReader a = ArchiveReader::Load(path);
  if (a.GetText("format") != "seer preference dataset 1") {
    throw Error("'" + path + "' is not a seer preference dataset");
  }
  Deserialize(a.Get("dataset"), "preference dataset '" + path + "'");
}

}  // namespace seer
