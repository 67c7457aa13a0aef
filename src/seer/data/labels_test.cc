// Tests of the offline labels: segment windows in the qlearning view, the scripted teachers'
// statistics on a hand-made dataset, the label file (round trip, determinism, bad input) and
// Preference Transformer's pickles through scripts/pt_labels.py (testdata/pt_hopper_tiny, made
// by testdata/make_pt_fixture.py).
#include "seer/data/labels.h"

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "seer/core/error.h"
#include "seer/core/fs.h"

namespace seer::data {
namespace {

std::string SourceDir() {
  const char* root = std::getenv("SEER_SOURCE_DIR");
  return root != nullptr ? root : ".";
}
std::string Fixture(const std::string& name) {
  return SourceDir() + "/src/seer/data/testdata/" + name;
}
std::string TempPath(const std::string& name) {
  return (std::filesystem::path(::testing::TempDir()) / ("seer_labels_test_" + name)).string();
}
void WriteText(const std::string& path, const std::string& text) {
  std::ofstream(path) << text;
}
// The message of the seer::Error `fn` throws ("" when it does not throw).
template <typename Fn>
std::string ErrorOf(Fn fn) {
  try {
    fn();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

// Two trajectories of 2-d observations: rows 0-39 cut by a timeout at row 39, rows 40-69
// ending in a terminal at row 69, and an unfinished one, rows 70-99. Rewards vary with the
// row so that segment returns differ.
D4rlDataset HandMade() {
  D4rlDataset d;
  d.rows = 100;
  d.obs_dim = 2;
  d.act_dim = 1;
  for (int64_t i = 0; i < d.rows; ++i) {
    d.observations.push_back(static_cast<float>(i));
    d.observations.push_back(static_cast<float>(-i));
    d.actions.push_back(0.01f * static_cast<float>(i % 7));
    d.rewards.push_back(static_cast<float>(std::sin(0.37 * static_cast<double>(i)) + 1.0));
    d.terminals.push_back(i == 69);
    d.timeouts.push_back(i == 39);
  }
  return d;
}

TEST(OfflineSegments, WindowsStayInOneTrajectory) {
  // hopper_tiny: qlearning transitions from raw rows 0-3, 5-7 (7 terminal), 8-10.
  const D4rlDataset d = ReadD4rl(Fixture("hopper_tiny.hdf5"));
  const TransitionStore view = QLearningView(d);
  ASSERT_EQ(view.size, 10);
  EXPECT_EQ(ValidSegmentStarts(view, 2), (std::vector<int64_t>{0, 1, 2, 4, 5, 7, 8}));
  EXPECT_EQ(ValidSegmentStarts(view, 3), (std::vector<int64_t>{0, 1, 4, 7}));
  EXPECT_EQ(CheckSegment(view, 5, 2), "");  // ends on the terminal: fine
  EXPECT_NE(CheckSegment(view, 3, 2).find("timeout"), std::string::npos);
  EXPECT_NE(CheckSegment(view, 6, 2).find("terminal"), std::string::npos);
  EXPECT_NE(CheckSegment(view, 9, 2).find("passes the end"), std::string::npos);
  EXPECT_NE(CheckSegment(view, -1, 2), "");
}

TEST(OfflineSegments, StartsGroupedByTrajectory) {
  // hopper_tiny's view: trajectories of 4, 3 and 3 transitions (0-3, 4-6, 7-9).
  const D4rlDataset d = ReadD4rl(Fixture("hopper_tiny.hdf5"));
  const TransitionStore view = QLearningView(d);
  const auto as_pairs = [](const std::vector<TrajectoryStarts>& t) {
    std::vector<std::pair<int64_t, int64_t>> out;
    for (const auto& j : t) out.emplace_back(j.first, j.count);
    return out;
  };
  using P = std::vector<std::pair<int64_t, int64_t>>;
  EXPECT_EQ(as_pairs(ValidStartsByTrajectory(view, 1)), (P{{0, 4}, {4, 3}, {7, 3}}));
  EXPECT_EQ(as_pairs(ValidStartsByTrajectory(view, 2)), (P{{0, 3}, {4, 2}, {7, 2}}));
  EXPECT_EQ(as_pairs(ValidStartsByTrajectory(view, 3)), (P{{0, 2}, {4, 1}, {7, 1}}));
  EXPECT_EQ(as_pairs(ValidStartsByTrajectory(view, 4)), (P{{0, 1}}));
  EXPECT_TRUE(ValidStartsByTrajectory(view, 5).empty());
  // The same starts as ValidSegmentStarts, grouped.
  for (int64_t H = 1; H <= 4; ++H) {
    std::vector<int64_t> flat;
    for (const auto& j : ValidStartsByTrajectory(view, H)) {
      for (int64_t k = 0; k < j.count; ++k) flat.push_back(j.first + k);
    }
    EXPECT_EQ(flat, ValidSegmentStarts(view, H)) << "H " << H;
  }
}

TEST(OfflineLabels, TrajectoryDrawWeighsTrajectoriesEquallyStartDrawByLength) {
  // HandMade's view with H = 10: trajectories holding 30, 21 and 20 starts. PT's draw picks each
  // trajectory a third of the time; the start draw picks the first 30 / 71 of the time.
  const D4rlDataset d = HandMade();
  const TransitionStore view = QLearningView(d);
  const auto t = ValidStartsByTrajectory(view, 10);
  ASSERT_EQ(t.size(), 3u);
  ASSERT_EQ(t[0].count, 30);
  ASSERT_EQ(t[1].count, 21);
  ASSERT_EQ(t[2].count, 20);
  const auto share_of_first = [&](const std::string& draw, std::set<int64_t>* seen) {
    ScriptedLabelOptions o;
    o.pairs = 3000;
    o.segment = 10;
    o.seed = 5;
    o.draw = draw;
    const OfflineLabels l = MakeScriptedLabels(d, view, "hand.hdf5", o);
    EXPECT_EQ(l.draw, draw);
    int64_t in_first = 0;
    for (const auto& p : l.pairs) {
      for (const int64_t s : {p.start_1, p.start_2}) {
        EXPECT_EQ(CheckSegment(view, s, 10), "");
        in_first += s < t[0].first + t[0].count;
        seen->insert(s);
      }
    }
    return static_cast<double>(in_first) / (2.0 * l.pairs.size());
  };
  std::set<int64_t> seen_t, seen_s;
  // 6000 draws: a share's standard deviation is below 0.007.
  EXPECT_NEAR(share_of_first("trajectory", &seen_t), 1.0 / 3.0, 0.03);
  EXPECT_NEAR(share_of_first("start", &seen_s), 30.0 / 71.0, 0.03);
  // Every valid start is reachable under both.
  EXPECT_EQ(seen_t.size(), 71u);
  EXPECT_EQ(seen_s.size(), 71u);
  ScriptedLabelOptions bad;
  bad.draw = "episode";
  EXPECT_NE(ErrorOf([&] { MakeScriptedLabels(d, view, "hand.hdf5", bad); }).find("--draw"),
            std::string::npos);
}

TEST(OfflineLabels, OracleAgreesWithItself) {
  const D4rlDataset d = HandMade();
  const TransitionStore view = QLearningView(d);
  ScriptedLabelOptions o;
  o.pairs = 300;
  o.segment = 10;
  o.seed = 3;
  const OfflineLabels l = MakeScriptedLabels(d, view, "hand.hdf5", o);
  EXPECT_EQ(l.stats.asked, 300);
  EXPECT_EQ(l.stats.labelled(), 300);
  EXPECT_EQ(l.stats.oracle_agreement(), 1.0);
  EXPECT_EQ(l.stats.strict_agreement(), 1.0);
  // Every segment valid, and both kinds of preference present.
  for (const auto& p : l.pairs) {
    EXPECT_EQ(CheckSegment(view, p.start_1, 10), "");
    EXPECT_EQ(CheckSegment(view, p.start_2, 10), "");
  }
  EXPECT_GT(l.stats.first, 50);
  EXPECT_GT(l.stats.second, 50);
  // The margin: H × the mean reward per transition.
  double sum = 0;
  for (int64_t i = 0; i < view.size; ++i) sum += view.reward(i);
  EXPECT_NEAR(l.margin, 10 * sum / view.size, 1e-9);
}

TEST(OfflineLabels, MistakeTeacherFlipsATenth) {
  const D4rlDataset d = HandMade();
  const TransitionStore view = QLearningView(d);
  ScriptedLabelOptions o;
  o.pairs = 4000;
  o.segment = 10;
  o.teacher = "mistake";
  o.ties = "first";  // no equal labels at all
  const OfflineLabels l = MakeScriptedLabels(d, view, "hand.hdf5", o);
  EXPECT_EQ(l.stats.equal, 0);
  EXPECT_NEAR(l.stats.oracle_agreement(), 0.9, 0.02);
}

TEST(OfflineLabels, EqualAndSkipThresholdsFromTheDatasetsReturns) {
  const D4rlDataset d = HandMade();
  const TransitionStore view = QLearningView(d);
  const auto ret = [&](int64_t s) {
    double r = 0;
    for (int k = 0; k < 10; ++k) r += view.reward(s + k);
    return r;
  };
  ScriptedLabelOptions o;
  o.pairs = 2000;
  o.segment = 10;
  o.teacher = "equal";
  const OfflineLabels eq = MakeScriptedLabels(d, view, "hand.hdf5", o);
  EXPECT_NEAR(eq.thres_equal, 0.1 * eq.margin, 1e-12);
  int64_t expect_equal = 0;
  for (const auto& p : eq.pairs) {
    const bool close = std::fabs(ret(p.start_1) - ret(p.start_2)) < eq.thres_equal ||
                       ret(p.start_1) == ret(p.start_2);
    expect_equal += close;
    EXPECT_EQ(p.label == Label::kEqual, close);
  }
  EXPECT_GT(expect_equal, 0);
  EXPECT_NEAR(eq.stats.equal_share(), double(expect_equal) / eq.stats.labelled(), 1e-12);

  o.teacher = "skip";
  const OfflineLabels sk = MakeScriptedLabels(d, view, "hand.hdf5", o);
  EXPECT_NEAR(sk.thres_skip, 0.1 * sk.margin, 1e-12);
  EXPECT_EQ(sk.stats.skipped + sk.stats.labelled(), 2000);
  for (const auto& p : sk.pairs) {
    EXPECT_GT(std::max(ret(p.start_1), ret(p.start_2)), sk.thres_skip);
  }
}

TEST(OfflineLabels, SameSeedSameFile) {
  const D4rlDataset d = HandMade();
  const TransitionStore view = QLearningView(d);
  ScriptedLabelOptions o;
  o.pairs = 50;
  o.segment = 10;
  o.teacher = "noisy";
  const std::string a = TempPath("a.labels"), b = TempPath("b.labels");
  WriteLabels(a, MakeScriptedLabels(d, view, "hand.hdf5", o));
  WriteLabels(b, MakeScriptedLabels(d, view, "hand.hdf5", o));
  EXPECT_EQ(ReadFile(a), ReadFile(b));
  o.seed = 2;
  EXPECT_NE(FormatLabels(MakeScriptedLabels(d, view, "hand.hdf5", o)), ReadTextFile(a));
}

// A label file's text without its content_xxh64 line (as a file written by hand).
std::string WithoutContentLine(std::string text) {
  const size_t begin = text.find("content_xxh64: ");
  if (begin != std::string::npos) text.erase(begin, text.find('\n', begin) + 1 - begin);
  return text;
}

TEST(OfflineLabels, RoundSizesSplitEvenlyLargerFirst) {
  EXPECT_EQ(RoundSizes(7, 3), (std::vector<int64_t>{3, 2, 2}));
  EXPECT_EQ(RoundSizes(500, 5), (std::vector<int64_t>{100, 100, 100, 100, 100}));
  EXPECT_EQ(RoundSizes(5, 1), (std::vector<int64_t>{5}));
}

TEST(OfflineLabels, EqualShareThresholdOnHandComputedGaps) {
  // Gaps 0.5, 1, 2, 4 (given unsorted): a share of 0.5 cuts between 1 and 2.
  EXPECT_DOUBLE_EQ(EqualShareThreshold({4, 1, 0.5, 2}, 0.5), 1.5);
  EXPECT_DOUBLE_EQ(EqualShareThreshold({4, 1, 0.5, 2}, 0.25), 0.75);
  EXPECT_DOUBLE_EQ(EqualShareThreshold({4, 1, 0.5, 2}, 0.1), 0.0);  // round(0.4) = 0 pairs
  EXPECT_DOUBLE_EQ(EqualShareThreshold({4, 1, 0.5, 2}, 0.99), 5.0);  // every pair
}

// A teacher calibrated to PT's human share of equal labels (hopper-mr: 191 of 500): the oracle's
// labels with exactly that share equal, the pairs the same as without calibration, the target
// in the file.
TEST(OfflineLabels, EqualShareCalibratesTheEqualThreshold) {
  const D4rlDataset d = HandMade();
  const TransitionStore view = QLearningView(d);
  ScriptedLabelOptions o;
  o.pairs = 500;
  o.segment = 10;
  const OfflineLabels plain = MakeScriptedLabels(d, view, "hand.hdf5", o);
  o.equal_share = 191.0 / 500.0;
  const OfflineLabels l = MakeScriptedLabels(d, view, "hand.hdf5", o);
  ASSERT_EQ(l.pairs.size(), 500u);
  EXPECT_EQ(l.stats.equal, 191);
  EXPECT_GT(l.thres_equal, 0);
  for (size_t i = 0; i < l.pairs.size(); ++i) {
    EXPECT_EQ(l.pairs[i].start_1, plain.pairs[i].start_1);
    EXPECT_EQ(l.pairs[i].start_2, plain.pairs[i].start_2);
    // The decisive labels are the oracle's.
    if (l.pairs[i].label != Label::kEqual) {
      EXPECT_EQ(l.pairs[i].label, plain.pairs[i].label);
    }
  }
  const std::string path = TempPath("equal_share.labels");
  WriteLabels(path, l);
  EXPECT_NE(ReadTextFile(path).find("equal_share_target: 0.382\n"), std::string::npos);
  EXPECT_DOUBLE_EQ(ReadLabels(path, d, view).equal_share_target, 0.382);
  o.equal_share = 1.0;
  EXPECT_NE(ErrorOf([&] { MakeScriptedLabels(d, view, "h", o); }).find("--equal-share"),
            std::string::npos);
  o.equal_share = 0.2;
  o.sampling = "disagreement";
  o.rounds = 2;
  EXPECT_NE(ErrorOf([&] { MakeScriptedLabels(d, view, "h", o, [](auto&, auto& c) {
              return std::vector<double>(c.size(), 0.0);
            }); }).find("--equal-share"),
            std::string::npos);
}

// Uniform sampling draws the same pairs whatever --rounds says; its file has no sampling keys.
TEST(OfflineLabels, UniformIgnoresRounds) {
  const D4rlDataset d = HandMade();
  const TransitionStore view = QLearningView(d);
  ScriptedLabelOptions o;
  o.pairs = 30;
  o.segment = 10;
  const std::string one = FormatLabels(MakeScriptedLabels(d, view, "hand.hdf5", o));
  o.rounds = 3;
  EXPECT_EQ(FormatLabels(MakeScriptedLabels(d, view, "hand.hdf5", o)), one);
  EXPECT_EQ(one.find("sampling:"), std::string::npos);
}

// Disagreement, with a rigged scorer that prefers larger σ1 starts: the first round is uniform;
// each later round sees every label so far and multiplier × its size candidates, and asks its
// best ones, best first; the file records the sampling and reads back.
TEST(OfflineLabels, DisagreementAsksTheBestScoredCandidatesPerRound) {
  const D4rlDataset d = HandMade();
  const TransitionStore view = QLearningView(d);
  ScriptedLabelOptions o;
  o.pairs = 12;
  o.segment = 10;
  o.sampling = "disagreement";
  o.rounds = 3;
  o.multiplier = 5;
  std::vector<size_t> seen_labels;
  std::vector<std::vector<OfflinePair>> seen_candidates;
  const CandidateScorer scorer = [&](const std::vector<OfflinePair>& labelled,
                                     const std::vector<OfflinePair>& candidates) {
    seen_labels.push_back(labelled.size());
    seen_candidates.push_back(candidates);
    std::vector<double> score;
    for (const auto& c : candidates) score.push_back(static_cast<double>(c.start_1));
    return score;
  };
  const OfflineLabels l = MakeScriptedLabels(d, view, "hand.hdf5", o, scorer);
  ASSERT_EQ(l.pairs.size(), 12u);  // the oracle never skips
  EXPECT_EQ(seen_labels, (std::vector<size_t>{4, 8}));
  ASSERT_EQ(seen_candidates.size(), 2u);
  for (int r = 0; r < 2; ++r) {
    EXPECT_EQ(seen_candidates[r].size(), 20u);
    std::vector<int64_t> starts;
    for (const auto& c : seen_candidates[r]) starts.push_back(c.start_1);
    std::sort(starts.rbegin(), starts.rend());
    for (int i = 0; i < 4; ++i) {
      EXPECT_EQ(l.pairs[4 + 4 * r + i].start_1, starts[i]) << "round " << r + 2 << " query " << i;
    }
  }
  const std::string path = TempPath("disagreement.labels");
  WriteLabels(path, l);
  const std::string text = ReadTextFile(path);
  EXPECT_NE(text.find("sampling: disagreement\nrounds: 3\nmultiplier: 5\n"), std::string::npos);
  const OfflineLabels r = ReadLabels(path, d, view);
  EXPECT_EQ(r.sampling, "disagreement");
  EXPECT_EQ(r.rounds, 3);
  EXPECT_EQ(r.multiplier, 5);
  const auto header = [](const std::string& t) { return t.substr(0, t.find("asked:")); };
  EXPECT_EQ(WithoutContentLine(header(FormatLabels(r))), WithoutContentLine(header(text)));
  // Bad options name the flag.
  ScriptedLabelOptions bad = o;
  bad.rounds = 1;
  EXPECT_NE(ErrorOf([&] { MakeScriptedLabels(d, view, "h", bad, scorer); }).find("--rounds"),
            std::string::npos);
  bad = o;
  bad.rounds = 13;
  EXPECT_NE(ErrorOf([&] { MakeScriptedLabels(d, view, "h", bad, scorer); }).find("--rounds"),
            std::string::npos);
  bad = o;
  bad.sampling = "entropy";
  EXPECT_NE(ErrorOf([&] { MakeScriptedLabels(d, view, "h", bad, scorer); }).find("--sampling"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] { MakeScriptedLabels(d, view, "h", o); }).find("--sampling"),
            std::string::npos);
  // A uniform file that names rounds without the sampling is damaged.
  ScriptedLabelOptions uniform;
  uniform.segment = 10;
  std::string damaged =
      WithoutContentLine(FormatLabels(MakeScriptedLabels(d, view, "h", uniform)));
  damaged.insert(damaged.find("margin:"), "rounds: 2\n");
  WriteText(TempPath("damaged.labels"), damaged);
  const std::string e = ErrorOf([&] { ParseLabels(TempPath("damaged.labels")); });
  EXPECT_NE(e.find("'sampling: disagreement'"), std::string::npos) << e;
}

TEST(OfflineLabels, FileRoundTrip) {
  const D4rlDataset d = HandMade();
  const TransitionStore view = QLearningView(d);
  ScriptedLabelOptions o;
  o.pairs = 40;
  o.segment = 10;
  o.teacher = "equal";
  const OfflineLabels l = MakeScriptedLabels(d, view, "hand.hdf5", o);
  const std::string path = TempPath("round.labels");
  WriteLabels(path, l);
  const OfflineLabels r = ReadLabels(path, d, view);
  ASSERT_EQ(r.pairs.size(), l.pairs.size());
  for (size_t i = 0; i < l.pairs.size(); ++i) {
    EXPECT_EQ(r.pairs[i].start_1, l.pairs[i].start_1);
    EXPECT_EQ(r.pairs[i].start_2, l.pairs[i].start_2);
    EXPECT_EQ(r.pairs[i].label, l.pairs[i].label);
  }
  EXPECT_EQ(r.dataset_checksum, DatasetChecksum(d));
  EXPECT_EQ(r.draw, "trajectory");
  EXPECT_NE(FormatLabels(l).find("\ndraw: trajectory\n"), std::string::npos);
  EXPECT_EQ(r.thres_equal, l.thres_equal);  // doubles written to read back exactly
  EXPECT_EQ(r.margin, l.margin);
  EXPECT_EQ(WithoutContentLine(FormatLabels(r)).substr(0, 200),
            WithoutContentLine(FormatLabels(l)).substr(0, 200));
  // PT's rule for a smaller budget: the last ones.
  const auto last = LastPairs(r, 5);
  ASSERT_EQ(last.size(), 5u);
  EXPECT_EQ(last[0].start_1, l.pairs[l.pairs.size() - 5].start_1);
}

TEST(OfflineLabels, ChecksumIgnoresStorageButNotContent) {
  const D4rlDataset a = ReadD4rl(Fixture("hopper_tiny.hdf5"));
  const D4rlDataset b = ReadD4rl(Fixture("hopper_tiny_f64.hdf5"));
  EXPECT_EQ(DatasetChecksum(a), DatasetChecksum(b));
  D4rlDataset c = a;
  c.rewards[3] += 1.0f;
  EXPECT_NE(DatasetChecksum(a), DatasetChecksum(c));
}

// A valid file for the hand-made dataset whose pair lines are replaced by `pair_lines`, without
// the content checksum (edited by hand).
std::string LabelFileWith(const std::string& pair_lines, int64_t count) {
  const D4rlDataset d = HandMade();
  OfflineLabels l;
  l.dataset = "hand.hdf5";
  l.dataset_checksum = DatasetChecksum(d);
  l.transitions = QLearningView(d).size;
  l.segment = 10;
  l.source = "teacher";
  l.teacher = "oracle";
  std::string text = WithoutContentLine(FormatLabels(l));
  text.replace(text.find("labels: 0"), 9, "labels: " + std::to_string(count));
  return text + pair_lines;
}

// seer's file carries the checksum of its other bytes: a flipped digit that leaves a valid
// file (another start, another label) or a cut after a whole line is an error naming the
// content_xxh64 line; the same file without that line reads (a file edited on purpose).
TEST(OfflineLabels, ContentChecksumCatchesDamageThatLeavesAValidFile) {
  const D4rlDataset d = HandMade();
  const TransitionStore view = QLearningView(d);
  ScriptedLabelOptions o;
  o.pairs = 6;
  o.segment = 10;
  const OfflineLabels l = MakeScriptedLabels(d, view, "hand.hdf5", o);
  const std::string text = FormatLabels(l);
  ASSERT_EQ(text.find("content_xxh64: "), text.find('\n', text.find("format: ")) + 1);
  const std::string path = TempPath("damaged.labels");
  WriteText(path, text);
  EXPECT_EQ(ErrorOf([&] { ReadLabels(path, d, view); }), "");

  // The label of the last pair turned into another valid label.
  std::string flipped = text;
  const size_t last = flipped.rfind(' ') + 1;
  flipped[last] = flipped[last] == '1' ? '0' : '1';
  WriteText(path, flipped);
  for (const std::string& e : {ErrorOf([&] { ReadLabels(path, d, view); }),
                               ErrorOf([&] { ParseLabels(path); })}) {
    EXPECT_NE(e.find(path + " line 3: key 'content_xxh64'"), std::string::npos) << e;
    EXPECT_NE(e.find("the file is damaged"), std::string::npos) << e;
  }
  // Without the checksum line, the edit is accepted.
  WriteText(path, WithoutContentLine(flipped));
  EXPECT_EQ(ErrorOf([&] { ReadLabels(path, d, view); }), "");
}

TEST(OfflineLabels, BadInputNamesFileAndLine) {
  const D4rlDataset d = HandMade();
  const TransitionStore view = QLearningView(d);  // 98 transitions: rows 0-38, 40-98
  const std::string path = TempPath("bad.labels");
  const auto read = [&] { ReadLabels(path, d, view); };
  // The first pair line is line 25 of the file (24 header lines).
  const std::string good = "0 40 1\n";
  WriteText(path, LabelFileWith(good, 1));
  EXPECT_EQ(ErrorOf(read), "");

  WriteText(path, LabelFileWith(good + "95 0 0\n", 2));  // 95 + 10 > 98
  std::string e = ErrorOf(read);
  EXPECT_NE(e.find(path + " line 26: segment 1 (start 95)"), std::string::npos) << e;
  EXPECT_NE(e.find("passes the end of the 98 transitions"), std::string::npos) << e;

  WriteText(path, LabelFileWith(good + "0 35 0\n", 2));  // 35..44 crosses the timeout at row 39
  e = ErrorOf(read);
  EXPECT_NE(e.find("line 26: segment 2 (start 35): crosses a trajectory end"), std::string::npos)
      << e;

  WriteText(path, LabelFileWith(good + "0 62 0\n", 2));  // 62..71 crosses the terminal (row 69)
  e = ErrorOf(read);
  EXPECT_NE(e.find("is a terminal"), std::string::npos) << e;

  WriteText(path, LabelFileWith("0 40 2\n", 1));
  e = ErrorOf(read);
  EXPECT_NE(e.find("line 25: label 2 is not 0"), std::string::npos) << e;

  WriteText(path, LabelFileWith("0 40\n", 1));
  EXPECT_NE(ErrorOf(read).find("line 25: expected 'start_1 start_2 label'"), std::string::npos);

  WriteText(path, LabelFileWith(good, 2));  // truncated
  EXPECT_NE(ErrorOf(read).find("key 'labels' says 2 pairs, the file holds 1"), std::string::npos);

  // A strict header: a repeated key, an unknown key, a negative seed.
  std::string text = LabelFileWith(good, 1);
  WriteText(path, std::string(text).insert(text.find("segment: "), "segment: 12\n"));
  e = ErrorOf(read);
  EXPECT_NE(e.find("key 'segment' given twice"), std::string::npos) << e;
  WriteText(path, std::string(text).insert(text.find("segment: "), "colour: blue\n"));
  e = ErrorOf(read);
  EXPECT_NE(e.find("unknown key 'colour'"), std::string::npos) << e;
  WriteText(path, std::string(text).replace(text.find("seed: 0"), 7, "seed: -3"));
  e = ErrorOf(read);
  EXPECT_NE(e.find("key 'seed': '-3' is not a non-negative integer"), std::string::npos) << e;
  // A file without 'draw' was drawn by start (read as such); the key names only the other rule.
  WriteText(path, text);
  EXPECT_EQ(ParseLabels(path).draw, "start");
  WriteText(path, std::string(text).insert(text.find("seed: "), "draw: start\n"));
  e = ErrorOf(read);
  EXPECT_NE(e.find("key 'draw': 'start' (trajectory; files drawn by start omit it)"),
            std::string::npos)
      << e;

  // Labels of another dataset.
  D4rlDataset other = d;
  other.rewards[0] = 5.0f;
  WriteText(path, LabelFileWith(good, 1));
  e = ErrorOf([&] { ReadLabels(path, other, QLearningView(other)); });
  EXPECT_NE(e.find(path + ": key 'dataset_xxh64': the labels were made for dataset 'hand.hdf5'"),
            std::string::npos)
      << e;

  // Not a label file; a missing one.
  WriteText(path, "hello\n");
  EXPECT_NE(ErrorOf(read).find(path + " line 1: expected 'key: value'"), std::string::npos);
  EXPECT_NE(ErrorOf([&] { ReadLabels(TempPath("none.labels"), d, view); }).find("no such file"),
            std::string::npos);
}

// Runs a command; its exit status.
int Shell(const std::string& command) { return std::system(command.c_str()); }

bool HaveNumpy() { return Shell("/usr/bin/python3 -c 'import numpy' 2>/dev/null") == 0; }

// A PT folder whose pickle gives numpy a damaged dtype state (found by fuzz_pt_pickles.py;
// fuzz/regressions/pt_pickles/): numpy's reconstruction crashed the interpreter with a
// segmentation fault. The converter unpickles in a child process, so this is a clean error
// naming the file, and nothing is written.
TEST(PtLabels, APickleThatCrashesNumpyIsACleanError) {
  if (!HaveNumpy()) GTEST_SKIP() << "/usr/bin/python3 with numpy is needed for the converter";
  const std::string text = TempPath("crash.txt");
  const std::string log = TempPath("crash.log");
  std::filesystem::remove(text);
  const int status = Shell("/usr/bin/python3 " + SourceDir() + "/scripts/pt_labels.py to-text " +
                           SourceDir() + "/fuzz/regressions/pt_pickles/numpy_dtype_state_segfault" +
                           " --out " + text + " 2> " + log);
  ASSERT_TRUE(WIFEXITED(status)) << status;
  EXPECT_EQ(WEXITSTATUS(status), 1);
  const std::string message = ReadTextFile(log);
  EXPECT_NE(message.find("indices_2_num1: reading the pickle crashed its reader (signal 11)"),
            std::string::npos)
      << message;
  EXPECT_FALSE(std::filesystem::exists(text));
}

TEST(PtLabels, PickleFixtureReadOntoTheRightSegments) {
  if (!HaveNumpy()) GTEST_SKIP() << "/usr/bin/python3 with numpy is needed for the converter";
  const std::string text = TempPath("pt.txt");
  ASSERT_EQ(Shell("/usr/bin/python3 " + SourceDir() + "/scripts/pt_labels.py to-text " +
                Fixture("pt_hopper_tiny") + " --queries 3 --out " + text),
            0);
  const D4rlDataset d = ReadD4rl(Fixture("hopper_tiny.hdf5"));
  const TransitionStore view = QLearningView(d);
  const OfflineLabels l = ImportPtLabels(text, d, view, "hopper_tiny.hdf5", 2);
  // The last three of the four labels: (4, 5, 0), (1, 8, -1), (7, 0, 1).
  ASSERT_EQ(l.pairs.size(), 3u);
  EXPECT_EQ(l.pairs[0].start_1, 4);
  EXPECT_EQ(l.pairs[0].start_2, 5);
  EXPECT_EQ(l.pairs[0].label, Label::kFirst);
  EXPECT_EQ(l.pairs[1].label, Label::kEqual);
  EXPECT_EQ(l.pairs[2].start_1, 7);
  EXPECT_EQ(l.pairs[2].label, Label::kSecond);
  // Segment contents: transition 4 is raw row 5 (observations[i, 0] = i, rewards[i] = i / 2),
  // its next observation row 6; transition 7 is raw row 8, transition 8 row 9.
  EXPECT_EQ(view.source_row[4], 5);
  EXPECT_FLOAT_EQ(view.observation(4)[0], 5.0f);
  EXPECT_FLOAT_EQ(view.next_observation(4)[0], 6.0f);
  EXPECT_FLOAT_EQ(view.reward(5), 3.0f);
  EXPECT_FLOAT_EQ(view.observation(7)[0], 8.0f);
  EXPECT_FLOAT_EQ(view.observation(8)[1], 9.01f);
  EXPECT_TRUE(view.done(5 + 1));  // segment (5, 6) ends on row 7's terminal
  // Returns: (4) 2.5 + 3 = 5.5 < (5) 6.5; (1) 1.5 < (8) 9.5; (7) 8.5 > (0) 0.5: the oracle
  // disagrees with every one of these labels.
  EXPECT_EQ(l.stats.oracle_agreement(), 0.0);
  EXPECT_NEAR(l.stats.equal_share(), 1.0 / 3.0, 1e-12);
  EXPECT_EQ(l.source, "pt-human");

  // Written as seer's file and read back against the dataset.
  const std::string path = TempPath("pt.labels");
  WriteLabels(path, l);
  EXPECT_EQ(ReadLabels(path, d, view).pairs.size(), 3u);

  // Exported to PT's pickles and converted back: the same lines.
  const std::string out_dir = TempPath("pt_export");
  ASSERT_EQ(Shell("/usr/bin/python3 " + SourceDir() + "/scripts/pt_labels.py to-pt " + path + " " +
                out_dir),
            0);
  EXPECT_TRUE(std::filesystem::exists(out_dir + "/indices_num3"));
  const std::string back = TempPath("pt_back.txt");
  ASSERT_EQ(Shell("/usr/bin/python3 " + SourceDir() + "/scripts/pt_labels.py to-text " + out_dir +
                " --out " + back),
            0);
  const OfflineLabels again = ImportPtLabels(back, d, view, "hopper_tiny.hdf5", 2);
  ASSERT_EQ(again.pairs.size(), 3u);
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(again.pairs[i].start_1, l.pairs[i].start_1);
    EXPECT_EQ(again.pairs[i].start_2, l.pairs[i].start_2);
    EXPECT_EQ(again.pairs[i].label, l.pairs[i].label);
  }
}

TEST(PtLabels, BadIndicesNameTheLine) {
  const D4rlDataset d = ReadD4rl(Fixture("hopper_tiny.hdf5"));
  const TransitionStore view = QLearningView(d);
  const std::string text = TempPath("pt_bad.txt");
  WriteText(text, "# source: x\n4 5 0\n3 0 1\n");  // start 3 crosses the timeout at row 4
  std::string e = ErrorOf([&] { ImportPtLabels(text, d, view, "t.hdf5", 2); });
  EXPECT_NE(e.find(text + " line 3: segment 1 (start 3): crosses a trajectory end"),
            std::string::npos)
      << e;
  WriteText(text, "4 5 0\n0 9 1\n");
  e = ErrorOf([&] { ImportPtLabels(text, d, view, "t.hdf5", 2); });
  EXPECT_NE(e.find(text + " line 2: segment 2 (start 9): window [9, 11) passes the end"),
            std::string::npos)
      << e;
  WriteText(text, "4 5 7\n");
  EXPECT_NE(ErrorOf([&] { ImportPtLabels(text, d, view, "t.hdf5", 2); }).find("line 1: label 7"),
            std::string::npos);
}

}  // namespace
}  // namespace seer::data
