#include "seer/human/feedback_session.h"

#include <chrono>
#include <thread>

namespace seer {

Label ToLabel(Preference p) {
  switch (p) {
    case Preference::kFirst: return Label::kFirst;
    case Preference::kSecond: return Label::kSecond;
    case Preference::kEqual: return Label::kEqual;
    case Preference::kSkip: return Label::kSkip;
  }
  return Label::kSkip;
}

double WallClock() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

namespace {

// Closing withdraws the unanswered pairs; from here on the labels cannot change.
CollectedSession Close(LabelStore& store, int64_t session_id, bool timed_out) {
  CollectedSession out;
  out.session_id = session_id;
  out.timed_out = timed_out;
  store.CloseSession(session_id, WallClock());
  out.labels = store.SessionLabels(session_id);
  const auto p = store.SessionProgress(session_id);
  out.asked = p.asked;
  out.withdrawn = p.withdrawn;
  return out;
}

}  // namespace

std::optional<CollectedSession> PollSession(LabelStore& store, int64_t session_id,
                                            double deadline) {
  if (!store.SessionOpen(session_id)) return Close(store, session_id, false);
  const auto p = store.SessionProgress(session_id);
  if (p.answered >= p.asked) return Close(store, session_id, false);
  if (deadline > 0 && WallClock() >= deadline) return Close(store, session_id, true);
  return std::nullopt;
}

CollectedSession CollectSession(LabelStore& store, int64_t session_id, double timeout_s,
                                const std::function<bool()>& keep_waiting, double poll_s) {
  const double deadline = timeout_s > 0 ? WallClock() + timeout_s : 0;
  // Wait: every pair answered, the timeout, the caller's stop, or closed elsewhere.
  for (;;) {
    if (auto done = PollSession(store, session_id, deadline)) return *done;
    if (keep_waiting && !keep_waiting()) return Close(store, session_id, false);
    std::this_thread::sleep_for(std::chrono::duration<double>(poll_s));
  }
}

}  // namespace seer
