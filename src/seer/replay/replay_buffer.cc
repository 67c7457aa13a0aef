#include "seer/replay/replay_buffer.h"

#include <cstring>

#include "seer/core/bytes.h"
#include "seer/core/error.h"

namespace seer {

torch::Tensor DecodeObservations(const torch::Tensor& rows, const StepLayout& layout) {
  if (layout.obs_dtype == DType::kUint8) return rows.to(torch::kFloat32).mul_(1.0f / 255.0f);
  return rows.contiguous().view(torch::kFloat32);
}

ReplayBuffer::ReplayBuffer(const StepLayout& layout, int64_t capacity)
    : layout_(layout), capacity_(capacity) {
  SEER_CHECK(capacity >= 1) << "replay capacity must be >= 1";
  // Uninitialised: only rows [0, size) are ever read (sampling, relabeling, saving), and each is
  // written before it counts. Zeroing would touch every page of the capacity at start-up (1M
  // CraftEnv rows: 0.9 GB, about 3 s of page faults per run and per resume) for nothing.
  obs_ = torch::empty({capacity, layout.obs_bytes()}, torch::kUInt8);
  next_obs_ = torch::empty({capacity, layout.obs_bytes()}, torch::kUInt8);
  act_ = torch::empty({capacity, layout.act_size}, torch::kFloat32);
  reward_ = torch::empty({capacity}, torch::kFloat32);
  true_reward_ = torch::empty({capacity}, torch::kFloat32);
  not_done_ = torch::empty({capacity}, torch::kFloat32);
}

void ReplayBuffer::Add(const uint8_t* obs, const Action& action, float reward, float true_reward,
                       const uint8_t* next_obs, bool terminated) {
  SEER_CHECK(pending_ == 0) << "replay buffer: Add while " << pending_
                            << " rewards are pending (pending rows must be the newest)";
  Append(obs, action, reward, true_reward, next_obs, terminated);
}

void ReplayBuffer::Append(const uint8_t* obs, const Action& action, float reward,
                          float true_reward, const uint8_t* next_obs, bool terminated) {
  const int64_t i = next_, ob = layout_.obs_bytes();
  std::memcpy(obs_.data_ptr<uint8_t>() + i * ob, obs, ob);
  std::memcpy(next_obs_.data_ptr<uint8_t>() + i * ob, next_obs, ob);
  float* a = act_.data_ptr<float>() + i * layout_.act_size;
  if (layout_.num_actions > 0) {
    a[0] = static_cast<float>(action.index);
  } else {
    std::memcpy(a, action.values.data(), layout_.act_size * sizeof(float));
  }
  reward_.data_ptr<float>()[i] = reward;
  true_reward_.data_ptr<float>()[i] = true_reward;
  not_done_.data_ptr<float>()[i] = terminated ? 0.0f : 1.0f;
  next_ = (next_ + 1) % capacity_;
  size_ = std::min(size_ + 1, capacity_);
}

ReplayBatch ReplayBuffer::Gather(const torch::Tensor& rows) const {
  ReplayBatch b;
  b.index = rows;
  b.obs = DecodeObservations(obs_.index_select(0, rows), layout_);
  b.next_obs = DecodeObservations(next_obs_.index_select(0, rows), layout_);
  const auto a = act_.index_select(0, rows);
  b.action = layout_.num_actions > 0 ? a.squeeze(1).to(torch::kLong) : a;
  b.reward = reward_.index_select(0, rows);
  b.not_done = not_done_.index_select(0, rows);
  return b;
}

torch::Tensor ReplayBuffer::SampleRows(int64_t batch, Rng& rng) const {
  SEER_CHECK(size_ > 0) << "sampling from an empty replay buffer";
  auto rows = torch::empty({batch}, torch::kLong);
  int64_t* r = rows.data_ptr<int64_t>();
  for (int64_t i = 0; i < batch; ++i) r[i] = static_cast<int64_t>(rng.Below(size_));
  return rows;
}

ReplayBatch ReplayBuffer::Sample(int64_t batch, Rng& rng) const {
  return Gather(SampleRows(batch, rng));
}

void ReplayBuffer::AddPending(const uint8_t* obs, const Action& action, float true_reward,
                              const uint8_t* next_obs, bool terminated) {
  SEER_CHECK(pending_ < capacity_) << "replay buffer: every row is pending";
  Append(obs, action, 0.0f, true_reward, next_obs, terminated);
  ++pending_;
}

bool ReplayBuffer::AnyPending(const torch::Tensor& rows) const {
  if (pending_ == 0) return false;
  // Row i is pending when it is among the newest `pending_`: (next_ − 1 − i) mod cap < pending_.
  const int64_t* r = rows.data_ptr<int64_t>();
  for (int64_t k = 0; k < rows.numel(); ++k) {
    if ((next_ - 1 - r[k] + 2 * capacity_) % capacity_ < pending_) return true;
  }
  return false;
}

std::vector<int64_t> ReplayBuffer::ResolvePending(const RowsFn& fn) {
  std::vector<int64_t> rows;
  rows.reserve(pending_);
  // The pending rows run from next_ − pending_ (mod cap) to next_ − 1: at most two runs.
  int64_t first = (next_ - pending_ + capacity_) % capacity_, left = pending_;
  const int64_t ob = layout_.obs_bytes();
  while (left > 0) {
    const int64_t n = std::min(left, capacity_ - first);
    fn(first, obs_.data_ptr<uint8_t>() + first * ob,
       act_.data_ptr<float>() + first * layout_.act_size, n, reward_.data_ptr<float>() + first);
    for (int64_t i = 0; i < n; ++i) rows.push_back(first + i);
    first = (first + n) % capacity_;
    left -= n;
  }
  pending_ = 0;
  return rows;
}

void ReplayBuffer::Relabel(const RowsFn& fn, int64_t chunk) {
  SEER_CHECK(pending_ == 0) << "replay buffer: relabel with " << pending_
                            << " pending rewards (resolve them first)";
  for (int64_t r = 0; r < size_; r += chunk) {
    const int64_t n = std::min(chunk, size_ - r);
    fn(r, obs_.data_ptr<uint8_t>() + r * layout_.obs_bytes(),
       act_.data_ptr<float>() + r * layout_.act_size, n, reward_.data_ptr<float>() + r);
  }
}

std::vector<uint8_t> ReplayBuffer::Save() const {
  SEER_CHECK(pending_ == 0) << "replay buffer: saving with " << pending_ << " pending rewards";
  ByteWriter w;
  w.Put(layout_);
  w.Put(capacity_);
  w.Put(size_);
  w.Put(next_);
  // Only the filled rows (rows [0, size) — the ring fills from row 0).
  auto put = [&](const torch::Tensor& t) {
    const auto bytes = size_ * (t.numel() / capacity_) * t.element_size();
    w.Put<uint64_t>(bytes);
    const auto* p = static_cast<const uint8_t*>(t.data_ptr());
    w.bytes().insert(w.bytes().end(), p, p + bytes);
  };
  for (const auto* t : {&obs_, &next_obs_, &act_, &reward_, &true_reward_, &not_done_}) put(*t);
  return w.Take();
}

void ReplayBuffer::Load(std::span<const uint8_t> data) {
  pending_ = 0;  // a saved buffer holds none
  ByteReader r(data, "replay buffer");
  const auto layout = r.Get<StepLayout>();
  const auto capacity = r.Get<int64_t>();
  if (layout.obs_size != layout_.obs_size || layout.act_size != layout_.act_size ||
      layout.num_actions != layout_.num_actions || layout.obs_dtype != layout_.obs_dtype ||
      capacity != capacity_) {
    throw Error("replay buffer: saved layout or capacity does not match this run");
  }
  const auto size = r.Get<int64_t>();
  const auto next = r.Get<int64_t>();
  if (size < 0 || size > capacity_) throw Error("replay buffer: size out of range");
  std::vector<std::span<const uint8_t>> parts;
  for (const auto* t : {&obs_, &next_obs_, &act_, &reward_, &true_reward_, &not_done_}) {
    const auto bytes = r.Get<uint64_t>();
    if (bytes != static_cast<uint64_t>(size * (t->numel() / capacity_) * t->element_size())) {
      throw Error("replay buffer: a column has the wrong size");
    }
    parts.push_back(r.GetSpan(bytes));
  }
  r.ExpectEnd();
  if (size < 0 || size > capacity_ || next < 0 || next >= capacity_) {
    throw Error("replay buffer: counters out of range");
  }
  int i = 0;
  for (auto* t : {&obs_, &next_obs_, &act_, &reward_, &true_reward_, &not_done_}) {
    std::memcpy(t->data_ptr(), parts[i].data(), parts[i].size());
    ++i;
  }
  size_ = size;
  next_ = next;
}

}  // namespace seer
