// Tests for pref/dataset: ring capacity, counts, save/load.
#include "seer/pref/dataset.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "seer/core/error.h"
#include "seer/core/fs.h"

namespace seer {
namespace {

StepLayout Layout() { return StepLayout{.obs_size = 2, .act_size = 1}; }

Segment Seg(float value, int64_t H = 3) {
  Segment s;
  s.length = H;
  s.obs.resize(H * 8);
  for (int64_t t = 0; t < H * 2; ++t) std::memcpy(s.obs.data() + t * 4, &value, 4);
  s.act.assign(H, value);
  s.reward.assign(H, value);
  s.mask.assign(H, 1.0f);
  return s;
}

TEST(Dataset, RingKeepsNewestAndCounts) {
  PreferenceDataset d(Layout(), 3, 2);
  d.Add({Seg(1), Seg(2)}, Label::kSecond);
  d.Add({Seg(3), Seg(4)}, Label::kFirst);
  d.Add({Seg(5), Seg(6)}, Label::kEqual);  // replaces the oldest
  d.CountQueries(4, 3);
  EXPECT_EQ(d.size(), 2);
  EXPECT_EQ(d.label(0), Label::kEqual);
  EXPECT_DOUBLE_EQ(d.TrueReturn(0, 0), 15.0);
  EXPECT_DOUBLE_EQ(d.TrueReturn(1, 1), 12.0);
  EXPECT_EQ(d.total_feedback(), 4);
  EXPECT_EQ(d.labeled_feedback(), 3);
  const auto counts = d.LabelCounts();
  EXPECT_EQ(counts[0], 1);
  EXPECT_EQ(counts[2], 1);
  EXPECT_THROW(d.Add({Seg(1), Seg(2)}, Label::kSkip), Error);
  EXPECT_THROW(d.Add({Seg(1, 4), Seg(2, 4)}, Label::kFirst), Error);
}

TEST(Dataset, SaveLoadRoundTrip) {
  PreferenceDataset d(Layout(), 3, 10);
  for (int i = 0; i < 5; ++i) d.Add({Seg(i), Seg(-i)}, i % 2 ? Label::kFirst : Label::kSecond);
  d.CountQueries(6, 5);
  const auto path = (std::filesystem::temp_directory_path() / "seer_dataset_test.prefs").string();
  d.Save(path);
  PreferenceDataset e(Layout(), 3, 10);
  e.Load(path);
  EXPECT_EQ(e.size(), 5);
  EXPECT_EQ(e.obs_data(), d.obs_data());
  EXPECT_EQ(e.act_data(), d.act_data());
  for (int i = 0; i < 5; ++i) EXPECT_EQ(e.label(i), d.label(i));
  EXPECT_EQ(e.total_feedback(), 6);
  // A different task layout or a corrupt file is refused and leaves the dataset as it was.
  PreferenceDataset other(StepLayout{.obs_size = 3, .act_size = 1}, 3, 10);
  EXPECT_THROW(other.Load(path), Error);
  EXPECT_EQ(other.size(), 0);
  auto bytes = ReadFile(path);
  bytes[bytes.size() - 3] ^= 0xff;
  WriteFileAtomic(path, bytes);
  EXPECT_THROW(e.Load(path), Error);
  EXPECT_EQ(e.size(), 5);
}

}  // namespace
}  // namespace seer
