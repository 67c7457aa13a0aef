#include "seer/pref/reward_model.h"

#include <torch/torch.h>

#include <chrono>
#include <climits>
#include <cmath>
#include <numeric>
#include <sstream>

#include "seer/core/error.h"
#include "seer/nn/adam.h"
#include "seer/nn/init.h"
#include "seer/nn/mlp.h"
#include "seer/pref/preference_loss.h"
#include "seer/pref/surf_loss.h"
#include "seer/replay/replay_buffer.h"

namespace seer {

namespace {

constexpr int64_t kPredictChunk = 16384;
constexpr int64_t kRewardBlock = 64;  // Predict's fixed block of rows (below)

// One member network: r̂(s, a) ∈ (−1, 1).
struct MemberImpl : torch::nn::Module {
  MemberImpl(RewardNet net, const StepLayout& layout, const std::vector<int64_t>& shape,
             const RewardModelConfig& c)
      : net(net), shape(shape) {
    const int64_t act_in = layout.num_actions > 0 ? layout.num_actions : layout.act_size;
    if (net == RewardNet::kMlp) {
      mlp = register_module("mlp", Mlp(MlpOptions{.input = layout.obs_size + act_in,
                                                   .output = 1,
                                                   .hidden = c.hidden,
                                                   .depth = c.depth,
                                                   .activation = Activation::kLeakyReLU,
                                                   .output_activation = Activation::kTanh}));
    } else {
      conv = register_module(
          "conv", torch::nn::Conv2d(torch::nn::Conv2dOptions(shape[2], c.conv_channels, 3)));
      const int64_t flat = c.conv_channels * (shape[0] - 2) * (shape[1] - 2);
      fc1 = register_module("fc1", torch::nn::Linear(flat + act_in, c.conv_hidden));
      fc2 = register_module("fc2", torch::nn::Linear(c.conv_hidden, 1));
    }
  }

  // obs: [N, obs_size] floats; act: [N, act_in]. Returns [N].
  torch::Tensor forward(const torch::Tensor& obs, const torch::Tensor& act) {
    if (net == RewardNet::kMlp) return mlp->forward(torch::cat({obs, act}, 1)).squeeze(1);
    const int64_t n = obs.size(0);
    auto x = obs.view({n, shape[0], shape[1], shape[2]}).permute({0, 3, 1, 2});
    x = torch::relu(conv->forward(x)).flatten(1);
    x = torch::relu(fc1->forward(torch::cat({x, act}, 1)));
    return torch::tanh(fc2->forward(x)).squeeze(1);
  }

  RewardNet net;
  std::vector<int64_t> shape;
  Mlp mlp{nullptr};
  torch::nn::Conv2d conv{nullptr};
  torch::nn::Linear fc1{nullptr}, fc2{nullptr};
};
TORCH_MODULE(Member);

}  // namespace

struct RewardEnsemble::Impl {
  StepLayout layout;
  std::vector<int64_t> shape;
  mutable std::vector<Member> members;  // forward() is not const in libtorch
  std::unique_ptr<torch::optim::Adam> opt;
  // Observation rows [n, obs_bytes] as floats [n, obs_size].
  torch::Tensor Obs(const torch::Tensor& rows) const { return DecodeObservations(rows, layout); }
  torch::Tensor ObsFromPtr(const uint8_t* obs, int64_t n) const {
    auto rows = torch::from_blob(const_cast<uint8_t*>(obs), {n, layout.obs_bytes()}, torch::kUInt8);
    return Obs(rows);
  }
  // Action rows [n, act_size] as network input (one-hot for discrete actions).
  torch::Tensor Act(const torch::Tensor& act) const {
    if (layout.num_actions > 0) {
      return torch::one_hot(act.view({-1}).to(torch::kLong), layout.num_actions)
          .to(torch::kFloat32);
    }
    return act;
  }
  torch::Tensor ActFromPtr(const float* act, int64_t n) const {
    return Act(torch::from_blob(const_cast<float*>(act), {n, layout.act_size}, torch::kFloat32));
  }

  // Segment sums of each member for pairs: [M, P, 2].
  torch::Tensor SegmentSums(const std::vector<SegmentPair>& pairs) const {
    const int64_t P = pairs.size();
    if (P == 0) return torch::zeros({static_cast<int64_t>(members.size()), 0, 2});
    const int64_t H = pairs[0].first.length, ob = layout.obs_bytes(), as = layout.act_size;
    auto obs = torch::empty({P * 2 * H, ob}, torch::kUInt8);
    auto act = torch::empty({P * 2 * H, as}, torch::kFloat32);
    auto mask = torch::empty({P, 2, H}, torch::kFloat32);
    for (int64_t i = 0; i < P; ++i) {
      int side = 0;
      for (const Segment* s : {&pairs[i].first, &pairs[i].second}) {
        SEER_CHECK(s->length == H) << "pairs must have one segment length";
        const int64_t row = (i * 2 + side) * H;
        std::memcpy(obs.data_ptr<uint8_t>() + row * ob, s->obs.data(), H * ob);
        std::memcpy(act.data_ptr<float>() + row * as, s->act.data(), H * as * sizeof(float));
        std::memcpy(mask.data_ptr<float>() + (i * 2 + side) * H, s->mask.data(), H * sizeof(float));
        ++side;
      }
    }
    torch::InferenceMode guard;
    const auto o = Obs(obs), a = Act(act);
    std::vector<torch::Tensor> out;
    for (auto& m : members) {
      std::vector<torch::Tensor> parts;
      for (int64_t r = 0; r < o.size(0); r += kPredictChunk) {
        const int64_t e = std::min(o.size(0), r + kPredictChunk);
        parts.push_back(m->forward(o.slice(0, r, e), a.slice(0, r, e)));
      }
      out.push_back((torch::cat(parts).view({P, 2, H}) * mask).sum(2));
    }
    return torch::stack(out);
  }
};

RewardEnsemble::RewardEnsemble(const StepLayout& layout, std::vector<int64_t> obs_shape,
                               RewardModelConfig config, Rng& init_rng)
    : config_(config), impl_(std::make_unique<Impl>()) {
  SEER_CHECK(config.members >= 1) << "reward model needs at least one member";
  impl_->layout = layout;
  impl_->shape = obs_shape;
  net_ = obs_shape.size() == 3 && layout.obs_dtype == DType::kUint8 ? RewardNet::kConv
                                                                     : RewardNet::kMlp;
  if (net_ == RewardNet::kConv) {
    SEER_CHECK(obs_shape[0] >= 3 && obs_shape[1] >= 3) << "conv encoder needs images >= 3x3";
  }
  std::vector<torch::Tensor> params;
  for (int m = 0; m < config.members; ++m) {
    Member member(net_, layout, obs_shape, config);
    InitFanInUniform(*member, init_rng);
    for (const auto& p : member->parameters()) params.push_back(p);
    impl_->members.push_back(member);
  }
  impl_->opt = std::make_unique<FusedAdam>(params, torch::optim::AdamOptions(config.lr));
}

RewardEnsemble::~RewardEnsemble() = default;

void RewardEnsemble::PredictMembers(const uint8_t* obs, const float* act, int64_t n,
                                    float* out) const {
  torch::InferenceMode guard;
  const int M = members();
  const int64_t ob = impl_->layout.obs_bytes(), as = impl_->layout.act_size;
  for (int64_t r = 0; r < n; r += kPredictChunk) {
    const int64_t len = std::min(kPredictChunk, n - r);
    const auto o = impl_->ObsFromPtr(obs + r * ob, len);
    const auto a = impl_->ActFromPtr(act + r * as, len);
    std::vector<torch::Tensor> cols;
    for (auto& m : impl_->members) cols.push_back(m->forward(o, a));
    // [len, M], step-major.
    const auto block = torch::stack(cols, 1).contiguous();
    std::memcpy(out + r * M, block.data_ptr<float>(), len * M * sizeof(float));
  }
}

void RewardEnsemble::Predict(const uint8_t* obs, const float* act, int64_t n, float* out,
                             int64_t position) const {
  torch::InferenceMode guard;
  const int64_t ob = impl_->layout.obs_bytes(), as = impl_->layout.act_size;
  // Every r̂ is computed in a block of exactly kRewardBlock rows, row i of the call at place
  // (position + i) mod kRewardBlock of its block, the other places zero rows whose outputs are
  // dropped. BLAS's kernels depend on the row count and on a row's place among them (the batch
  // is its N, tiled in columns with edge cases), so without this a step's r̂ computed alone,
  // with its episode or in a relabel of the whole buffer would differ in the last bits. With it
  // a step's r̂ is the same bits however the steps are grouped, as long as each keeps its place
  // (the trainer passes a step's replay row; tested).
  std::vector<uint8_t> block_obs;
  std::vector<float> block_act;
  int64_t i = 0;
  while (i < n) {
    const int64_t place = (position + i) % kRewardBlock;
    const int64_t len = std::min(kRewardBlock - place, n - i);
    const uint8_t* o_ptr = obs + i * ob;
    const float* a_ptr = act + i * as;
    if (place != 0 || len != kRewardBlock) {
      block_obs.assign(kRewardBlock * ob, 0);
      block_act.assign(kRewardBlock * as, 0.0f);
      std::memcpy(block_obs.data() + place * ob, o_ptr, len * ob);
      std::memcpy(block_act.data() + place * as, a_ptr, len * as * sizeof(float));
      o_ptr = block_obs.data();
      a_ptr = block_act.data();
    }
    const auto o = impl_->ObsFromPtr(o_ptr, kRewardBlock);
    const auto a = impl_->ActFromPtr(a_ptr, kRewardBlock);
    torch::Tensor sum;
    for (auto& m : impl_->members) {
      const auto y = m->forward(o, a);
      sum = sum.defined() ? sum + y : y;
    }
    const auto mean = (sum / static_cast<double>(members())).contiguous();
    std::memcpy(out + i, mean.data_ptr<float>() + place, len * sizeof(float));
    i += len;
  }
}

void RewardEnsemble::Relabel(EpisodeStore& store) const {
  for (int i = 0; i < store.size(); ++i) {
    Episode& e = store.mutable_episode(i);
    e.r_hat.resize(e.length * members());
    PredictMembers(e.obs.data(), e.act.data(), e.length, e.r_hat.data());
  }
}

namespace {
// Views of a preference dataset's rows (no copies) and its labels, as both training loops read
// them: obs [N, 2·W·ob] bytes, act [N, 2·W·as], mask [N, 2, W], labels [N] (in `labels_v`).
struct DatasetViews {
  torch::Tensor obs, act, mask, labels;
  int64_t decisive = 0;  // labels that are not "equal"
};
DatasetViews ViewDataset(const PreferenceDataset& data, int64_t W, int64_t ob, int64_t as,
                         std::vector<int64_t>& labels_v) {
  const int64_t N = data.size();
  DatasetViews v;
  v.obs = torch::from_blob(const_cast<uint8_t*>(data.obs_data().data()), {N, 2 * W * ob},
                           torch::kUInt8);
  v.act = torch::from_blob(const_cast<float*>(data.act_data().data()), {N, 2 * W * as},
                           torch::kFloat32);
  v.mask = torch::from_blob(const_cast<float*>(data.mask_data().data()), {N, 2, W},
                            torch::kFloat32);
  labels_v.resize(N);
  for (int64_t i = 0; i < N; ++i) {
    labels_v[i] = static_cast<int64_t>(data.label(i));
    v.decisive += data.label(i) != Label::kEqual;
  }
  v.labels = torch::from_blob(labels_v.data(), {N}, torch::kLong);
  return v;
}
}  // namespace

RewardTrainStats RewardEnsemble::Train(const PreferenceDataset& data, Rng& rng,
                                       const PreferenceDataset* unlabeled, Rng* aug_rng) {
  if (config_.surf.enabled) {
    SEER_CHECK(aug_rng != nullptr) << "SURF's reward training needs its augmentation stream";
    return TrainSurf(data, rng, unlabeled, *aug_rng);
  }
  const auto t0 = std::chrono::steady_clock::now();
  RewardTrainStats stats;
  const int64_t N = data.size();
  if (N == 0) return stats;
  const int64_t H = data.segment_length(), ob = impl_->layout.obs_bytes(),
                as = impl_->layout.act_size;
  const int M = members();
  // Views of the whole dataset (no copies): rows of pairs.
  std::vector<int64_t> labels_v;
  const DatasetViews views = ViewDataset(data, H, ob, as, labels_v);
  const auto &obs_all = views.obs, &act_all = views.act, &mask_all = views.mask,
             &labels_all = views.labels;
  const int64_t decisive = views.decisive;

  std::vector<int64_t> perm(N);
  std::vector<torch::Tensor> perms(M);
  for (int epoch = 0; epoch < config_.max_epochs; ++epoch) {
    // Each member sees the data in its own order (Fisher–Yates from the run's Rng).
    for (int m = 0; m < M; ++m) {
      std::iota(perm.begin(), perm.end(), 0);
      for (int64_t i = N - 1; i > 0; --i) std::swap(perm[i], perm[rng.Below(i + 1)]);
      perms[m] = torch::from_blob(perm.data(), {N}, torch::kLong).clone();
    }
    double loss_sum = 0;
    std::vector<int64_t> correct(M, 0);
    for (int64_t start = 0; start < N; start += config_.batch) {
      const int64_t bs = std::min(config_.batch, N - start);
      impl_->opt->zero_grad();
      torch::Tensor total;
      for (int m = 0; m < M; ++m) {
        const auto idx = perms[m].slice(0, start, start + bs);
        const auto o = impl_->Obs(obs_all.index_select(0, idx).view({bs * 2 * H, ob}));
        const auto a = impl_->Act(act_all.index_select(0, idx).view({bs * 2 * H, as}));
        const auto mask = mask_all.index_select(0, idx);
        const auto lab = labels_all.index_select(0, idx);
        const auto logits = (impl_->members[m]->forward(o, a).view({bs, 2, H}) * mask).sum(2);
        const auto loss = PreferenceLoss(logits, lab, config_.label_smoothing);
        total = total.defined() ? total + loss : loss;
        {
          torch::NoGradGuard ng;
          const auto pred = logits.argmax(1);
          correct[m] += ((pred == lab) & (lab != 2)).sum().item<int64_t>();
        }
      }
      total.backward();
      impl_->opt->step();
      loss_sum += total.item<double>() * bs;
    }
    stats.epochs = epoch + 1;
    stats.loss = loss_sum / N / M;
    double acc = 0;
    for (int m = 0; m < M; ++m) acc += decisive > 0 ? double(correct[m]) / decisive : 1.0;
    stats.train_accuracy = acc / M;
    if (stats.train_accuracy > config_.stop_accuracy) break;
  }
  stats.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return stats;
}

RewardTrainStats RewardEnsemble::TrainSurf(const PreferenceDataset& data, Rng& rng,
                                           const PreferenceDataset* unlabeled, Rng& aug) {
  // SURF's loop (algorithms.md §c.6). Labelled minibatches follow PEBBLE's passes — each member
  // its own permutation per pass, drawn from `rng` exactly as Train does — so that with λ_u = 0,
  // no crop and PEBBLE's schedule the numbers are PEBBLE's bit for bit. Crops and unlabelled
  // batches come from `aug`.
  const auto t0 = std::chrono::steady_clock::now();
  const SurfConfig& sc = config_.surf;
  RewardTrainStats stats;
  const int64_t N = data.size();
  if (N == 0) return stats;
  const int64_t W = data.segment_length(), H = W - 2 * sc.window;
  SEER_CHECK(H >= 1) << "SURF: stored windows of " << W << " steps leave no central segment";
  const int64_t ob = impl_->layout.obs_bytes(), as = impl_->layout.act_size;
  const int M = members();
  std::vector<int64_t> labels_v;
  const DatasetViews views = ViewDataset(data, W, ob, as, labels_v);
  const auto &obs_all = views.obs, &act_all = views.act, &mask_all = views.mask,
             &labels_all = views.labels;
  const int64_t decisive = views.decisive;
  // The unlabelled buffer (same window length), and each member's pass over it.
  const int64_t NU = unlabeled ? unlabeled->size() : 0;
  torch::Tensor uobs_all, uact_all, umask_all;
  if (NU > 0) {
    SEER_CHECK(unlabeled->segment_length() == W) << "SURF: unlabelled windows differ in length";
    uobs_all = torch::from_blob(const_cast<uint8_t*>(unlabeled->obs_data().data()),
                                {NU, 2 * W * ob}, torch::kUInt8);
    uact_all = torch::from_blob(const_cast<float*>(unlabeled->act_data().data()),
                                {NU, 2 * W * as}, torch::kFloat32);
    umask_all = torch::from_blob(const_cast<float*>(unlabeled->mask_data().data()),
                                 {NU, 2, W}, torch::kFloat32);
  }
  // The central H steps of a window: where the teacher looked, and where pseudo-labels come from.
  auto central = torch::zeros({1, 1, W});
  central.narrow(2, sc.window, H).fill_(1.0f);
  std::vector<std::vector<int64_t>> uperm(M, std::vector<int64_t>(NU));
  std::vector<int64_t> ucursor(M, NU);  // NU: shuffle before the first use
  const int64_t ubatch = static_cast<int64_t>(sc.mu) * config_.batch;

  const int64_t max_steps = sc.fixed_iterations
                                ? SurfIterations(config_.max_epochs, N, config_.batch)
                                : INT64_MAX;
  const int max_passes = sc.fixed_iterations ? INT_MAX : config_.max_epochs;
  std::vector<int64_t> perm(N);
  std::vector<torch::Tensor> perms(M);
  std::vector<CropDraw> crops;
  double accepted = 0, unlabelled_seen = 0, crop_sum = 0, crop_n = 0;
  int64_t steps = 0;
  for (int pass = 0; pass < max_passes && steps < max_steps; ++pass) {
    for (int m = 0; m < M; ++m) {
      std::iota(perm.begin(), perm.end(), 0);
      for (int64_t i = N - 1; i > 0; --i) std::swap(perm[i], perm[rng.Below(i + 1)]);
      perms[m] = torch::from_blob(perm.data(), {N}, torch::kLong).clone();
    }
    double loss_sum = 0;
    int64_t seen = 0;
    std::vector<int64_t> correct(M, 0);
    for (int64_t start = 0; start < N && steps < max_steps; start += config_.batch) {
      const int64_t bs = std::min(config_.batch, N - start);
      impl_->opt->zero_grad();
      torch::Tensor total;
      for (int m = 0; m < M; ++m) {
        // Labelled pairs, each cropped to a shared length L at its own two starts (eq. 6).
        const auto idx = perms[m].slice(0, start, start + bs);
        const auto o = impl_->Obs(obs_all.index_select(0, idx).view({bs * 2 * W, ob}));
        const auto a = impl_->Act(act_all.index_select(0, idx).view({bs * 2 * W, as}));
        crops.clear();
        for (int64_t i = 0; i < bs; ++i) {
          crops.push_back(DrawCrop(H, sc.window, sc.crop, aug));
          crop_sum += static_cast<double>(crops.back().length);
          crop_n += 1;
        }
        const auto mask = mask_all.index_select(0, idx) * CropMask(crops, W);
        const auto lab = labels_all.index_select(0, idx);
        const auto logits = (impl_->members[m]->forward(o, a).view({bs, 2, W}) * mask).sum(2);
        auto loss = PreferenceLoss(logits, lab, config_.label_smoothing);
        {
          torch::NoGradGuard ng;
          const auto pred = logits.argmax(1);
          correct[m] += ((pred == lab) & (lab != 2)).sum().item<int64_t>();
        }
        // Unlabelled pairs: pseudo-labels from the un-cropped central segments (eq. 4), the
        // loss on the cropped ones (eq. 5).
        if (NU > 0) {
          if (ucursor[m] >= NU) {
            auto& up = uperm[m];
            std::iota(up.begin(), up.end(), 0);
            for (int64_t i = NU - 1; i > 0; --i) std::swap(up[i], up[aug.Below(i + 1)]);
            ucursor[m] = 0;
          }
          const int64_t ub = std::min(ubatch, NU - ucursor[m]);
          const auto uidx =
              torch::from_blob(uperm[m].data() + ucursor[m], {ub}, torch::kLong).clone();
          ucursor[m] += ub;
          crops.clear();
          for (int64_t i = 0; i < ub; ++i) crops.push_back(DrawCrop(H, sc.window, sc.crop, aug));
          const auto ucrop = CropMask(crops, W);
          const auto umask = umask_all.index_select(0, uidx);
          const auto uo = impl_->Obs(uobs_all.index_select(0, uidx).view({ub * 2 * W, ob}));
          const auto ua = impl_->Act(uact_all.index_select(0, uidx).view({ub * 2 * W, as}));
          if (sc.lambda_u > 0) {
            const auto r = impl_->members[m]->forward(uo, ua).view({ub, 2, W});
            const auto pseudo = SelectPseudoLabels((r.detach() * umask * central).sum(2),
                                                   sc.threshold);
            loss = loss + UnlabeledLoss((r * umask * ucrop).sum(2), pseudo, sc.lambda_u);
            accepted += pseudo.mask.sum().item<double>();
          } else {
            // λ_u = 0: the pseudo-labels are counted, and take no part in the loss.
            torch::NoGradGuard ng;
            const auto r = impl_->members[m]->forward(uo, ua).view({ub, 2, W});
            accepted += SelectPseudoLabels((r * umask * central).sum(2), sc.threshold)
                            .mask.sum()
                            .item<double>();
          }
          unlabelled_seen += static_cast<double>(ub);
        }
        total = total.defined() ? total + loss : loss;
      }
      total.backward();
      impl_->opt->step();
      loss_sum += total.item<double>() * bs;
      seen += bs;
      ++steps;
    }
    stats.epochs = pass + 1;
    stats.loss = loss_sum / seen / M;
    double acc = 0;
    for (int m = 0; m < M; ++m) acc += decisive > 0 ? double(correct[m]) / decisive : 1.0;
    stats.train_accuracy = acc / M;
    if (!sc.fixed_iterations && stats.train_accuracy > config_.stop_accuracy) break;
  }
  stats.iterations = steps;
  if (unlabelled_seen > 0) {
    stats.pseudo_accept = accepted / unlabelled_seen;
    stats.pseudo_labels = accepted / (static_cast<double>(steps) * M);
  }
  if (crop_n > 0) stats.crop_length = crop_sum / crop_n;
  stats.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return stats;
}

torch::Tensor RewardEnsemble::MeanRewardWithGrad(const torch::Tensor& obs,
                                                 const torch::Tensor& act) {
  const auto a = impl_->Act(act);
  torch::Tensor sum;
  for (auto& m : impl_->members) {
    const auto y = m->forward(obs, a);
    sum = sum.defined() ? sum + y : y;
  }
  return sum / static_cast<double>(members());
}

void RewardEnsemble::StepOnLoss(const torch::Tensor& loss) {
  std::vector<torch::Tensor> params;
  for (auto& m : impl_->members) {
    for (const auto& p : m->parameters()) params.push_back(p);
  }
  impl_->opt->zero_grad();
  loss.backward({}, /*retain_graph=*/false, /*create_graph=*/false, params);
  impl_->opt->step();
}

PairProbabilities RewardEnsemble::Probabilities(const std::vector<SegmentPair>& pairs) const {
  const auto sums = impl_->SegmentSums(pairs);  // [M, P, 2]
  PairProbabilities out{members(), static_cast<int64_t>(pairs.size()), {}};
  const auto p = torch::sigmoid(sums.select(2, 0) - sums.select(2, 1)).contiguous();
  out.p.assign(p.data_ptr<float>(), p.data_ptr<float>() + p.numel());
  return out;
}

double RewardEnsemble::Accuracy(const std::vector<SegmentPair>& pairs,
                                const std::vector<Label>& labels) const {
  SEER_CHECK(pairs.size() == labels.size()) << "one label per pair";
  const auto sums = impl_->SegmentSums(pairs).mean(0);  // [P, 2]
  int64_t n = 0, correct = 0;
  for (size_t i = 0; i < pairs.size(); ++i) {
    if (labels[i] != Label::kFirst && labels[i] != Label::kSecond) continue;
    const bool first = sums[i][0].item<float>() > sums[i][1].item<float>();
    correct += first == (labels[i] == Label::kFirst);
    ++n;
  }
  return n > 0 ? static_cast<double>(correct) / n : NAN;
}

namespace {
using ModuleList = std::vector<std::pair<std::string, torch::nn::Module*>>;
ModuleList MemberList(std::vector<Member>& members) {
  ModuleList list;
  for (size_t m = 0; m < members.size(); ++m) {
    list.emplace_back("member" + std::to_string(m), members[m].ptr().get());
  }
  return list;
}
}  // namespace

std::vector<uint8_t> RewardEnsemble::Save() const {
  return SaveModules(MemberList(impl_->members), {{"optimizer", impl_->opt.get()}});
}

void RewardEnsemble::Load(std::span<const uint8_t> data) {
  LoadModules(data, "reward model", MemberList(impl_->members), {{"optimizer", impl_->opt.get()}});
  // libtorch 1.13 does not restore the learning rate: set it from the config.
  for (auto& g : impl_->opt->param_groups()) {
    static_cast<torch::optim::AdamOptions&>(g.options()).lr(config_.lr);
  }
}

}  // namespace seer
