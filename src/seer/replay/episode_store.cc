#include "seer/replay/episode_store.h"

#include <cstring>

#include "seer/core/bytes.h"
#include "seer/core/error.h"

namespace seer {

StepLayout StepLayout::FromSpec(const EnvSpec& spec) {
  StepLayout l;
  l.obs_size = spec.observation.size();
  l.obs_dtype = spec.observation.dtype();
  if (const auto* d = std::get_if<Discrete>(&spec.action)) {
    l.act_size = 1;
    l.num_actions = d->n();
  } else {
    l.act_size = std::get<Box>(spec.action).size();
  }
  return l;
}

double Segment::TrueReturn() const {
  double r = 0;
  for (size_t t = 0; t < reward.size(); ++t) r += mask[t] * reward[t];
  return r;
}

int64_t Segment::valid_steps() const {
  int64_t n = 0;
  for (float m : mask) n += m > 0;
  return n;
}

EpisodeStore::EpisodeStore(StepLayout layout, int capacity)
    : layout_(layout), capacity_(capacity) {
  SEER_CHECK(capacity >= 1) << "episode store capacity must be >= 1";
  SEER_CHECK(layout.obs_size > 0 && layout.act_size > 0) << "episode store needs a layout";
}

void EpisodeStore::BeginEpisode(uint64_t episode_seed, EnvState start_state) {
  current_.emplace();
  current_->episode_seed = episode_seed;
  current_->start_state = std::move(start_state);
}

void EpisodeStore::AddStep(const ObsView& obs, const Action& action, double reward) {
  SEER_CHECK(current_.has_value()) << "EpisodeStore::AddStep before BeginEpisode";
  SEER_CHECK(obs.size == layout_.obs_size) << "observation size " << obs.size;
  const auto bytes = obs.bytes();
  current_->obs.insert(current_->obs.end(), bytes.begin(), bytes.end());
  if (layout_.num_actions > 0) {
    current_->act.push_back(static_cast<float>(action.index));
  } else {
    SEER_CHECK(static_cast<int64_t>(action.values.size()) == layout_.act_size) << "action size";
    current_->act.insert(current_->act.end(), action.values.begin(), action.values.end());
  }
  current_->reward.push_back(static_cast<float>(reward));
  current_->length++;
}

void EpisodeStore::EndEpisode() {
  SEER_CHECK(current_.has_value()) << "EpisodeStore::EndEpisode before BeginEpisode";
  if (current_->length > 0) {
    current_->id = next_id_++;
    episodes_.push_back(std::move(*current_));
    while (static_cast<int>(episodes_.size()) > capacity_) episodes_.pop_front();
  }
  current_.reset();
}

int64_t EpisodeStore::total_steps() const {
  int64_t n = 0;
  for (const auto& e : episodes_) n += e.length;
  return n;
}

double EpisodeStore::MeanRecentReturn(int n) const {
  const int k = std::min<int>(n, size());
  if (k == 0) return 0.0;
  double total = 0;
  for (int i = size() - k; i < size(); ++i) {
    for (float r : episodes_[i].reward) total += r;
  }
  return total / k;
}

Segment EpisodeStore::Extract(int episode_index, int64_t start, int64_t H) const {
  SEER_CHECK(episode_index >= 0 && episode_index < size()) << "episode index " << episode_index;
  SEER_CHECK(H >= 1) << "segment length must be >= 1";
  const Episode& e = episodes_[episode_index];
  SEER_CHECK(start >= 0 && start < e.length) << "segment start " << start;
  Segment s;
  s.episode_id = e.id;
  s.start = start;
  s.length = H;
  const int64_t ob = layout_.obs_bytes(), as = layout_.act_size;
  s.obs.assign(H * ob, 0);
  s.act.assign(H * as, 0.0f);
  s.reward.assign(H, 0.0f);
  s.mask.assign(H, 0.0f);
  const int64_t n = std::min(H, e.length - start);
  std::memcpy(s.obs.data(), e.obs.data() + start * ob, n * ob);
  std::memcpy(s.act.data(), e.act.data() + start * as, n * as * sizeof(float));
  std::memcpy(s.reward.data(), e.reward.data() + start, n * sizeof(float));
  std::fill(s.mask.begin(), s.mask.begin() + n, 1.0f);
  return s;
}

Segment EpisodeStore::Sample(Rng& rng, int64_t H, int* episode_index, int64_t* start) const {
  SEER_CHECK(size() > 0) << "no complete episode to draw a segment from";
  const int i = static_cast<int>(rng.Below(size()));
  const int64_t last_start = std::max<int64_t>(0, episodes_[i].length - H);
  const int64_t s = static_cast<int64_t>(rng.Below(last_start + 1));
  if (episode_index) *episode_index = i;
  if (start) *start = s;
  return Extract(i, s, H);
}

namespace {
void PutEpisode(ByteWriter& w, const Episode& e) {
  w.Put(e.id);
  w.Put(e.episode_seed);
  w.PutVector(e.start_state);
  w.Put(e.length);
  w.PutVector(e.obs);
  w.PutVector(e.act);
  w.PutVector(e.reward);
  w.PutVector(e.r_hat);
}
}  // namespace

std::vector<uint8_t> EpisodeStore::Save() const {
  ByteWriter w;
  w.Put(layout_);
  w.Put(capacity_);
  w.Put(next_id_);
  w.Put<uint64_t>(episodes_.size());
  for (const auto& e : episodes_) PutEpisode(w, e);
  // The episode being recorded, so a run resumed mid-episode goes on recording it.
  w.Put<uint8_t>(current_.has_value());
  if (current_) PutEpisode(w, *current_);
  return w.Take();
}

void EpisodeStore::Load(std::span<const uint8_t> data) {
  ByteReader r(data, "episode store");
  const auto layout = r.Get<StepLayout>();
  if (layout.obs_size != layout_.obs_size || layout.act_size != layout_.act_size ||
      layout.num_actions != layout_.num_actions || layout.obs_dtype != layout_.obs_dtype) {
    throw Error("episode store: saved layout does not match this task");
  }
  const int capacity = r.Get<int>();
  const uint64_t next_id = r.Get<uint64_t>();
  std::deque<Episode> eps;
  const auto n = r.Get<uint64_t>();
  for (uint64_t i = 0; i <= n; ++i) {
    if (i == n && r.Get<uint8_t>() == 0) break;  // no episode being recorded
    Episode e;
    e.id = r.Get<uint64_t>();
    e.episode_seed = r.Get<uint64_t>();
    e.start_state = r.GetVector<uint8_t>();
    e.length = r.Get<int64_t>();
    e.obs = r.GetVector<uint8_t>();
    e.act = r.GetVector<float>();
    e.reward = r.GetVector<float>();
    e.r_hat = r.GetVector<float>();
    // The length first, against a size already read (so the products below cannot overflow).
    if (e.length < 0 || static_cast<int64_t>(e.reward.size()) != e.length ||
        static_cast<int64_t>(e.obs.size()) != e.length * layout_.obs_bytes() ||
        static_cast<int64_t>(e.act.size()) != e.length * layout_.act_size ||
        (e.length == 0 ? !e.r_hat.empty() : e.r_hat.size() % e.length != 0)) {
      throw Error("episode store: episode " + std::to_string(i) + " is inconsistent");
    }
    eps.push_back(std::move(e));
  }
  r.ExpectEnd();
  capacity_ = capacity;
  next_id_ = next_id;
  current_.reset();
  if (eps.size() > n) {
    current_ = std::move(eps.back());
    eps.pop_back();
  }
  episodes_ = std::move(eps);
}

}  // namespace seer
