#include "seer/human/feedback_session.h"

#include <chrono>
#include <thread>

namespace seer {

namespace {
double Now() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}
}  // namespace

CollectedSession CollectSession(LabelStore& store, int64_t session_id, double timeout_s,
                                const std::function<bool()>& keep_waiting, double poll_s) {
  CollectedSession out;
  out.session_id = session_id;
  const double start = Now();
  // Wait: every pair answered, the timeout, the caller's stop, or closed elsewhere.
  for (;;) {
    if (!store.SessionOpen(session_id)) break;
    const auto p = store.SessionProgress(session_id);
    if (p.answered >= p.asked) break;
    if (timeout_s > 0 && Now() - start >= timeout_s) {
      out.timed_out = true;
      break;
    }
    if (keep_waiting && !keep_waiting()) break;
    std::this_thread::sleep_for(std::chrono::duration<double>(poll_s));
  }
  // Closing withdraws the unanswered pairs; from here on the labels cannot change.
  store.CloseSession(session_id, Now());
  out.labels = store.SessionLabels(session_id);
  const auto p = store.SessionProgress(session_id);
  out.asked = p.asked;
  out.withdrawn = p.withdrawn;
  return out;
}

}  // namespace seer
