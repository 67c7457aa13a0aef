#include "seer/train/offline_reward.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <numeric>

#include "seer/core/bytes.h"
#include "seer/core/csv.h"
#include "seer/core/error.h"
#include "seer/pref/query.h"

namespace seer {

namespace {

constexpr int64_t kChunk = 16384;  // transitions per prediction block

// Transitions [start, start + H) of the view as a segment: observations as float32 bytes.
Segment ViewSegment(const data::TransitionStore& view, int64_t start, int64_t H) {
  Segment s;
  s.start = start;
  s.length = H;
  const int od = view.obs_dim, ad = view.act_dim;
  s.obs.resize(static_cast<size_t>(H) * od * sizeof(float));
  s.act.resize(static_cast<size_t>(H) * ad);
  s.reward.resize(H);
  s.mask.assign(H, 1.0f);
  for (int64_t k = 0; k < H; ++k) {
    std::memcpy(s.obs.data() + k * od * sizeof(float), view.observation(start + k),
                od * sizeof(float));
    std::memcpy(s.act.data() + k * ad, view.action(start + k), ad * sizeof(float));
    s.reward[k] = view.reward(start + k);
  }
  return s;
}

// Transitions [start, start + H) of the view as row `row` of a sequence batch, the timesteps
// 1..H (PT's load_queries_with_indices: a segment's own places, not its trajectory's steps).
void ViewSequence(const data::TransitionStore& view, int64_t start, int64_t H, SequenceBatch& b,
                  int64_t row) {
  for (int64_t k = 0; k < H; ++k) {
    std::memcpy(b.obs_row(row, k), view.observation(start + k), view.obs_dim * sizeof(float));
    std::memcpy(b.act_row(row, k), view.action(start + k), view.act_dim * sizeof(float));
    b.timestep[row * H + k] = k + 1;
  }
}

}  // namespace

std::vector<std::pair<int64_t, int64_t>> ViewTrajectories(const data::TransitionStore& view) {
  // The rule of ViewTrajectoryReturns (offline_data.cc): a trajectory ends at a done
  // transition, before a gap in the source rows, and at the view's end.
  std::vector<std::pair<int64_t, int64_t>> out;
  int64_t begin = 0;
  for (int64_t i = 0; i < view.size; ++i) {
    const bool last = i + 1 == view.size;
    const bool gap = !last && view.source_row[i + 1] != view.source_row[i] + 1;
    if (view.done(i) || gap || last) {
      out.emplace_back(begin, i + 1);
      begin = i + 1;
    }
  }
  return out;
}

double PearsonCorrelation(std::span<const float> a, std::span<const float> b) {
  SEER_CHECK(a.size() == b.size()) << "correlation of series of different lengths";
  const size_t n = a.size();
  if (n < 2) return NAN;
  double ma = 0, mb = 0;
  for (size_t i = 0; i < n; ++i) {
    ma += a[i];
    mb += b[i];
  }
  ma /= n;
  mb /= n;
  double sab = 0, saa = 0, sbb = 0;
  for (size_t i = 0; i < n; ++i) {
    const double x = a[i] - ma, y = b[i] - mb;
    sab += x * y;
    saa += x * x;
    sbb += y * y;
  }
  if (!(saa > 0) || !(sbb > 0)) return NAN;
  return sab / std::sqrt(saa * sbb);
}

void SetViewRewards(data::TransitionStore& view, std::span<const float> rewards) {
  SEER_CHECK(static_cast<int64_t>(rewards.size()) == view.size) << "one reward per transition";
  const int stride = view.stride(), off = view.reward_offset();
  for (int64_t i = 0; i < view.size; ++i) view.values[i * stride + off] = rewards[i];
}

// ---- The report ---------------------------------------------------------------------------

std::vector<uint8_t> OfflineRewardReport::Serialize() const {
  ByteWriter w;
  w.Put(pairs);
  w.Put(train_pairs);
  w.Put(heldout_pairs);
  w.Put(heldout_decisive);
  w.Put(equal_labels);
  w.Put(epochs);
  w.Put(loss);
  w.Put(train_accuracy);
  w.Put(train_accuracy_mean);
  w.Put(heldout_accuracy);
  w.Put(correlation);
  w.Put(rhat_mean);
  w.Put(rhat_std);
  w.Put(best_epoch);
  w.Put(heldout_loss);
  return w.Take();
}

OfflineRewardReport OfflineRewardReport::Deserialize(std::span<const uint8_t> data,
                                                     const std::string& what) {
  ByteReader r(data, what);
  OfflineRewardReport o;
  o.pairs = r.Get<int64_t>();
  o.train_pairs = r.Get<int64_t>();
  o.heldout_pairs = r.Get<int64_t>();
  o.heldout_decisive = r.Get<int64_t>();
  o.equal_labels = r.Get<int64_t>();
  o.epochs = r.Get<int>();
  o.loss = r.Get<double>();
  o.train_accuracy = r.Get<double>();
  o.train_accuracy_mean = r.Get<double>();
  o.heldout_accuracy = r.Get<double>();
  o.correlation = r.Get<double>();
  o.rhat_mean = r.Get<double>();
  o.rhat_std = r.Get<double>();
  if (!r.AtEnd()) {  // absent from checkpoints written before they were kept
    o.best_epoch = r.Get<int>();
    o.heldout_loss = r.Get<double>();
  }
  r.ExpectEnd();
  return o;
}

std::string OfflineRewardReport::Csv() const {
  std::string s =
      "pairs,train_pairs,heldout_pairs,heldout_decisive,equal_labels,epochs,loss,"
      "train_accuracy,train_accuracy_ensemble,heldout_accuracy,reward_correlation,rhat_mean,"
      "rhat_std,best_epoch,heldout_loss\n";
  const std::vector<double> v = {static_cast<double>(pairs),
                                 static_cast<double>(train_pairs),
                                 static_cast<double>(heldout_pairs),
                                 static_cast<double>(heldout_decisive),
                                 static_cast<double>(equal_labels),
                                 static_cast<double>(epochs),
                                 loss,
                                 train_accuracy,
                                 train_accuracy_mean,
                                 heldout_accuracy,
                                 correlation,
                                 rhat_mean,
                                 rhat_std,
                                 static_cast<double>(best_epoch),
                                 heldout_loss};
  for (size_t i = 0; i < v.size(); ++i) {
    if (i > 0) s += ',';
    s += CsvNumber(v[i]);
  }
  return s + "\n";
}

std::string OfflineRewardReport::Line() const {
  // The wall time is not saved in checkpoints: a resumed run's line has none.
  char time[64] = "";
  if (seconds > 0) std::snprintf(time, sizeof(time), " in %.1f s", seconds);
  char buf[512];
  std::snprintf(buf, sizeof(buf),
                "reward model: %ld pairs (%ld equal), %ld for training, %ld held out (%ld not "
                "equal); %d epochs (kept %d)%s, loss %.4f, training accuracy %.3f (ensemble mean "
                "%.3f), "
                "held-out preference accuracy %.3f; r-hat over the dataset: mean %.4f, std %.4f, "
                "Pearson correlation with the true reward %.4f",
                pairs, equal_labels, train_pairs, heldout_pairs, heldout_decisive, epochs,
                best_epoch, time, loss, train_accuracy, train_accuracy_mean, heldout_accuracy,
                rhat_mean, rhat_std, correlation);
  return buf;
}

std::vector<uint8_t> HeldOutPairs(int64_t n, double share, uint64_t seed) {
  // The first round(share · n) of a seeded permutation, at most n − 1.
  if (n <= 0) return {};
  int64_t held = std::llround(share * static_cast<double>(n));
  held = std::clamp<int64_t>(held, 0, n - 1);
  std::vector<int64_t> perm(n);
  std::iota(perm.begin(), perm.end(), 0);
  Rng split = Rng(seed).Derive("reward-split");
  for (int64_t i = n - 1; i > 0; --i) std::swap(perm[i], perm[split.Below(i + 1)]);
  std::vector<uint8_t> is_held(n, 0);
  for (int64_t i = 0; i < held; ++i) is_held[perm[i]] = 1;
  return is_held;
}

// ---- The model ----------------------------------------------------------------------------

OfflineRewardModel::OfflineRewardModel(const data::TransitionStore& view,
                                       const std::vector<data::OfflinePair>& pairs, int64_t H,
                                       const StepLayout& layout, const OfflineRewardConfig& config,
                                       uint64_t seed, const SequenceRewardConfig* sequence)
    : layout_(layout), config_(config), seed_(seed), H_(H) {
  SEER_CHECK(layout.obs_dtype == DType::kFloat32 && layout.num_actions == 0 &&
             layout.obs_size == view.obs_dim && layout.act_size == view.act_dim)
      << "the offline reward model needs the view's float observations and continuous actions";
  const int64_t n = static_cast<int64_t>(pairs.size());
  if (n == 0) throw Error("config key 'labels': the label file holds no labelled pair");
  const std::vector<uint8_t> is_held = HeldOutPairs(n, config.heldout, seed);
  const int64_t held = std::count(is_held.begin(), is_held.end(), uint8_t{1});
  // Training pairs in file order; the ring holds them all.
  train_ = std::make_unique<PreferenceDataset>(layout, H, std::max<int64_t>(1, n - held));
  for (int64_t i = 0; i < n; ++i) {
    const data::OfflinePair& p = pairs[i];
    SegmentPair sp{ViewSegment(view, p.start_1, H), ViewSegment(view, p.start_2, H)};
    equal_labels_ += p.label == Label::kEqual;
    if (is_held[i]) {
      heldout_pairs_.push_back(std::move(sp));
      heldout_labels_.push_back(p.label);
    } else {
      train_->Add(sp, p.label);
      train_pairs_.push_back(std::move(sp));
      train_labels_.push_back(p.label);
    }
  }
  Rng init = Rng(seed).Derive("reward-init");
  if (sequence) {
    // The same split as sequences.
    const int64_t nh = static_cast<int64_t>(heldout_pairs_.size());
    const int64_t nt = static_cast<int64_t>(train_pairs_.size());
    seq_train_.segments = SequenceBatch(2 * nt, H, view.obs_dim, view.act_dim);
    seq_heldout_.segments = SequenceBatch(2 * nh, H, view.obs_dim, view.act_dim);
    int64_t it = 0, ih = 0;
    for (int64_t i = 0; i < n; ++i) {
      SequencePairs& sp = is_held[i] ? seq_heldout_ : seq_train_;
      int64_t& k = is_held[i] ? ih : it;
      ViewSequence(view, pairs[i].start_1, H, sp.segments, 2 * k);
      ViewSequence(view, pairs[i].start_2, H, sp.segments, 2 * k + 1);
      sp.labels.push_back(pairs[i].label);
      ++k;
    }
    sequence_ = std::make_unique<SequenceRewardModel>(view.obs_dim, view.act_dim, *sequence, init);
    return;
  }
  RewardModelConfig rc;
  rc.members = config.members;
  rc.hidden = config.hidden;
  rc.depth = config.depth;
  rc.lr = config.lr;
  rc.batch = config.batch;
  rc.max_epochs = config.epochs;
  rc.stop_accuracy = config.stop_accuracy;
  rc.label_smoothing = config.label_smoothing;
  ensemble_ =
      std::make_unique<RewardEnsemble>(layout, std::vector<int64_t>{layout.obs_size}, rc, init);
}

OfflineRewardModel::~OfflineRewardModel() = default;

OfflineRewardReport OfflineRewardModel::Fit() {
  Rng rng = Rng(seed_).Derive("reward-train");
  OfflineRewardReport o;
  if (sequence_) {
    const SequenceTrainStats s = sequence_->Train(seq_train_, seq_heldout_, rng);
    o.epochs = s.epochs;
    o.loss = s.loss;
    o.train_accuracy = s.train_accuracy;
    o.train_accuracy_mean = s.train_accuracy;
    o.heldout_accuracy = sequence_->Accuracy(seq_heldout_);
    o.best_epoch = s.best_epoch;
    o.heldout_loss = s.validation_loss;
  } else {
    const RewardTrainStats s = ensemble_->Train(*train_, rng);
    o.epochs = s.epochs;
    o.loss = s.loss;
    o.train_accuracy = s.train_accuracy;
    o.train_accuracy_mean = ensemble_->Accuracy(train_pairs_, train_labels_);
    o.heldout_accuracy = ensemble_->Accuracy(heldout_pairs_, heldout_labels_);
    o.best_epoch = s.epochs;
  }
  o.pairs = static_cast<int64_t>(train_pairs_.size() + heldout_pairs_.size());
  o.train_pairs = static_cast<int64_t>(train_pairs_.size());
  o.heldout_pairs = static_cast<int64_t>(heldout_pairs_.size());
  for (Label l : heldout_labels_) o.heldout_decisive += l != Label::kEqual;
  o.equal_labels = equal_labels_;
  return o;
}

OfflineRewardReport OfflineRewardModel::Train(const data::TransitionStore& view,
                                              std::vector<float>* rhat_out) {
  const auto t0 = std::chrono::steady_clock::now();
  OfflineRewardReport o = Fit();
  std::vector<float> rhat = Predict(view);
  std::vector<float> truth(view.size);
  for (int64_t i = 0; i < view.size; ++i) truth[i] = view.reward(i);
  o.correlation = PearsonCorrelation(rhat, truth);
  double m = 0, q = 0;
  for (float x : rhat) m += x;
  m /= std::max<size_t>(1, rhat.size());
  for (float x : rhat) q += (x - m) * (x - m);
  o.rhat_mean = m;
  o.rhat_std = std::sqrt(q / std::max<size_t>(1, rhat.size()));
  o.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (rhat_out) *rhat_out = std::move(rhat);
  return o;
}

std::vector<double> OfflineRewardModel::Disagreement(
    const data::TransitionStore& view, const std::vector<data::OfflinePair>& pairs) const {
  SEER_CHECK(ensemble_ != nullptr) << "disagreement needs the MLP reward ensemble";
  std::vector<SegmentPair> segments;
  segments.reserve(pairs.size());
  for (const auto& p : pairs) {
    segments.push_back({ViewSegment(view, p.start_1, H_), ViewSegment(view, p.start_2, H_)});
  }
  return PairDisagreement(ensemble_->Probabilities(segments));
}

std::vector<float> OfflineRewardModel::Predict(const data::TransitionStore& view) const {
  std::vector<float> out(view.size);
  const int od = view.obs_dim, ad = view.act_dim;
  std::vector<float> obs, act;
  if (sequence_) {
    // PT's windowed relabelling, trajectory by trajectory.
    for (const auto& [b, e] : ViewTrajectories(view)) {
      const int64_t len = e - b;
      obs.resize(len * od);
      act.resize(len * ad);
      for (int64_t i = 0; i < len; ++i) {
        std::memcpy(obs.data() + i * od, view.observation(b + i), od * sizeof(float));
        std::memcpy(act.data() + i * ad, view.action(b + i), ad * sizeof(float));
      }
      const std::vector<float> r = sequence_->WindowedRewards(obs.data(), act.data(), len);
      std::copy(r.begin(), r.end(), out.begin() + b);
    }
    return out;
  }
  for (int64_t r = 0; r < view.size; r += kChunk) {
    const int64_t len = std::min(kChunk, view.size - r);
    obs.resize(len * od);
    act.resize(len * ad);
    for (int64_t i = 0; i < len; ++i) {
      std::memcpy(obs.data() + i * od, view.observation(r + i), od * sizeof(float));
      std::memcpy(act.data() + i * ad, view.action(r + i), ad * sizeof(float));
    }
    ensemble_->Predict(reinterpret_cast<const uint8_t*>(obs.data()), act.data(), len,
                       out.data() + r);
  }
  return out;
}

std::vector<uint8_t> OfflineRewardModel::Save() const {
  return sequence_ ? sequence_->Save() : ensemble_->Save();
}

void OfflineRewardModel::Load(std::span<const uint8_t> data) {
  if (sequence_) {
    sequence_->Load(data);
  } else {
    ensemble_->Load(data);
  }
}

}  // namespace seer
