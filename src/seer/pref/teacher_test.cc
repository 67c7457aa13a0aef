// Tests for pref/teacher: B-Pref's scripted teachers.
#include "seer/pref/teacher.h"

#include <gtest/gtest.h>

#include <cmath>

#include "seer/core/error.h"

namespace seer {
namespace {

// A segment with the given per-step rewards (all real steps unless `valid` is smaller).
Segment Seg(std::vector<float> rewards, int64_t valid = -1) {
  Segment s;
  s.length = rewards.size();
  if (valid < 0) valid = s.length;
  s.reward = rewards;
  s.mask.assign(s.length, 0.0f);
  for (int64_t t = 0; t < valid; ++t) s.mask[t] = 1.0f;
  return s;
}

SegmentPair Pair(double r1, double r2) { return {Seg({float(r1)}), Seg({float(r2)})}; }

TEST(Teacher, OraclePrefersHigherReturn) {
  ScriptedTeacher t(TeacherPreset("oracle"));
  Rng rng(0);
  for (int i = 0; i < 1000; ++i) {
    const double a = rng.Uniform(-5, 5), b = rng.Uniform(-5, 5);
    EXPECT_EQ(t.LabelOne(Pair(a, b), rng), a < b ? Label::kSecond : Label::kFirst);
  }
  // Ties prefer σ1, as B-Pref's rational label (1 iff R1 < R2) does; ties_equal changes that.
  EXPECT_EQ(t.LabelOne(Pair(1, 1), rng), Label::kFirst);
  TeacherConfig c;
  c.ties_equal = true;
  EXPECT_EQ(ScriptedTeacher(c).LabelOne(Pair(1, 1), rng), Label::kEqual);
}

TEST(Teacher, PaddedStepsCountForNothing) {
  ScriptedTeacher t(TeacherPreset("oracle"));
  Rng rng(0);
  // σ1's real rewards sum to 1; its padded tail (10) must be ignored.
  SegmentPair p{Seg({1, 10}, 1), Seg({0.5f, 0.6f})};
  EXPECT_EQ(t.LabelOne(p, rng), Label::kSecond);
}

TEST(Teacher, LargeBetaBehavesLikeOracle) {
  TeacherConfig c;
  c.beta = 1000;
  ScriptedTeacher t(c);
  Rng rng(1);
  int agree = 0;
  for (int i = 0; i < 1000; ++i) {
    const double a = rng.Uniform(-5, 5), b = a + (rng.Bernoulli(0.5) ? 0.1 : -0.1);
    agree += t.LabelOne(Pair(a, b), rng) == (a < b ? Label::kSecond : Label::kFirst);
  }
  EXPECT_EQ(agree, 1000);
}

TEST(Teacher, BradleyTerryProbability) {
  TeacherConfig c;
  c.beta = 1.0;
  ScriptedTeacher t(c);
  Rng rng(2);
  const int n = 20000;
  int second = 0;
  for (int i = 0; i < n; ++i) second += t.LabelOne(Pair(0.0, 1.0), rng) == Label::kSecond;
  const double p = 1.0 / (1.0 + std::exp(-1.0));  // 0.731
  EXPECT_NEAR(double(second) / n, p, 4 * std::sqrt(p * (1 - p) / n));
}

TEST(Teacher, MistakeRateWithinBinomialInterval) {
  ScriptedTeacher t(TeacherPreset("mistake"));  // ε = 0.1
  Rng rng(3);
  const int n = 10000;
  int wrong = 0;
  for (int i = 0; i < n; ++i) wrong += t.LabelOne(Pair(0.0, 1.0), rng) != Label::kSecond;
  // 99% normal interval of Binomial(10000, 0.1): 1000 ± 2.576 · 30.
  EXPECT_GE(wrong, 1000 - 78);
  EXPECT_LE(wrong, 1000 + 78);
}

TEST(Teacher, MyopicWeights) {
  ScriptedTeacher t(TeacherPreset("myopic"));  // γ = 0.9
  // Weights γ^(L−1−k): the last real step 1, the one before 0.9, then 0.81.
  EXPECT_NEAR(t.WeightedReturn(Seg({1, 0, 0})), 0.81, 1e-6);
  EXPECT_NEAR(t.WeightedReturn(Seg({0, 1, 0})), 0.9, 1e-6);
  EXPECT_NEAR(t.WeightedReturn(Seg({0, 0, 1})), 1.0, 1e-6);
  // With padding the last real step weighs 1.
  EXPECT_NEAR(t.WeightedReturn(Seg({0, 1, 5}, 2)), 1.0, 1e-6);
  // Myopia changes the label: σ1 earns early, σ2 late with a smaller sum.
  Rng rng(0);
  SegmentPair p{Seg({1, 0, 0}), Seg({0, 0, 0.95f})};
  EXPECT_EQ(t.LabelOne(p, rng), Label::kSecond);
  EXPECT_EQ(ScriptedTeacher(TeacherPreset("oracle")).LabelOne(p, rng), Label::kFirst);
}

TEST(Teacher, SkipAndEqualThresholds) {
  ScriptedTeacher skip(TeacherPreset("skip"));  // ε_skip = 0.1
  // Mean recent return 1000 over 1000-step episodes, H = 50: margin 50, threshold 5.
  skip.SetThresholds(1000, 50, 1000);
  EXPECT_DOUBLE_EQ(skip.thres_skip(), 5.0);
  Rng rng(0);
  EXPECT_EQ(skip.LabelOne(Pair(4.9, 5.0), rng), Label::kSkip);
  EXPECT_EQ(skip.LabelOne(Pair(4.9, 5.1), rng), Label::kSecond);
  ScriptedTeacher equal(TeacherPreset("equal"));  // ε_equal = 0.1
  equal.SetThresholds(1000, 50, 1000);
  EXPECT_DOUBLE_EQ(equal.thres_equal(), 5.0);
  EXPECT_EQ(equal.LabelOne(Pair(0.0, 4.9), rng), Label::kEqual);
  EXPECT_EQ(equal.LabelOne(Pair(0.0, 5.1), rng), Label::kSecond);
  // The intended ε in every session; B-Pref's ε² after the first one only as a flag.
  equal.SetThresholds(1000, 50, 1000);
  EXPECT_DOUBLE_EQ(equal.thres_equal(), 5.0);
  TeacherConfig quirk = TeacherPreset("equal");
  quirk.square_eps_after_first = true;
  ScriptedTeacher q(quirk);
  q.SetThresholds(1000, 50, 1000);
  q.SetThresholds(1000, 50, 1000);
  EXPECT_DOUBLE_EQ(q.thres_equal(), 0.5);
}

TEST(Teacher, PresetsAndErrors) {
  EXPECT_EQ(TeacherPreset("noisy").beta, 1.0);
  EXPECT_EQ(TeacherPreset("myopic").gamma, 0.9);
  try {
    TeacherPreset("oracel");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()),
              "unknown teacher 'oracel' (did you mean 'oracle'?); teachers: oracle, noisy, "
              "myopic, mistake, skip, equal");
  }
}

}  // namespace
}  // namespace seer
