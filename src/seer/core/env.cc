#include "seer/core/env.h"

#include "seer/core/bytes.h"

namespace seer {

void ObsView::DecodeTo(const Box& space, std::span<float> out) const {
  SEER_CHECK(static_cast<int64_t>(out.size()) == size) << "DecodeTo: size mismatch";
  if (dtype == DType::kFloat32) {
    std::copy(f32, f32 + size, out.begin());
  } else {
    for (int64_t i = 0; i < size; ++i) out[i] = space.Decode(i, u8[i]);
  }
}

EnvState Env::State() const {
  ByteWriter w;
  w.PutString(spec().name);
  w.Put(episode_rng_.state());
  w.Put(episode_seed_);
  w.PutVector(DoState());
  return w.Take();
}

TimeStep Env::Restore(const EnvState& state) {
  ByteReader r(state, "env state of " + spec().name);
  const std::string name = r.GetString();
  if (name != spec().name) {
    throw Error("env state belongs to task '" + name + "', not '" + spec().name + "'");
  }
  const auto rng_state = r.Get<Rng::State>();
  const auto episode_seed = r.Get<uint64_t>();
  const auto inner = r.GetVector<uint8_t>();
  r.ExpectEnd();
  TimeStep ts = DoRestore(inner);  // throws before anything below changes
  episode_rng_.set_state(rng_state);
  episode_seed_ = episode_seed;
  return ts;
}

}  // namespace seer
