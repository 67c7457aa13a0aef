// `seer label serve`: the HTTP server between a person's browser and the label store (DESIGN
// §1b; issue 20; docs/human.md). It hands out the open session's pairs (left/right as the
// publisher decided, the swap recorded in the store), takes the person's answers, serves each
// pair's stored frames by pair id, progress and exports, and the page itself (embedded).
//
// Security (ecosystem.md §3.3): loopback by default; a 128-bit token from the kernel's CSPRNG,
// printed once in a URL and exchanged for an HttpOnly SameSite=Strict session cookie (compared
// in constant time, never logged); a Host allow-list; Origin and Content-Type checks on every
// POST; CSP `default-src 'self'` and nosniff; body, header and connection limits (503 beyond
// them), a deadline for the whole request,
// a per-address token-bucket rate limit (429); chunked request bodies refused; strict JSON.
#pragma once

#include <memory>
#include <string>
#include <vector>

namespace seer {

struct LabelServerOptions {
  std::string store_path;        // the run directory's label store (labels.sqlite)
  std::string host = "127.0.0.1";
  int port = 0;                  // 0: any free port (Bind returns it)
  std::vector<std::string> extra_hosts;  // more Host names to accept (besides loopback names)
  std::string instruction;       // shown above the clips
  int fps = 30;                  // label.fps: one frame per environment step
  std::string token;             // empty: drawn from the CSPRNG
  std::string access_log;        // empty: no access log (never holds the token or cookies)
  size_t max_body_bytes = 16 * 1024;
  int read_timeout_s = 5;        // a whole request must arrive within this of being served
  int max_connections = 16;      // connections served at once (worker threads)
  int max_queued = 48;           // more connections waiting for a worker; beyond them: 503
  double rate_per_s = 50;        // requests per second per client address, sustained
  double rate_burst = 300;       // bucket size
  double lease_s = 120;          // a pair handed to one login is kept from others this long
};

class LabelServer {
 public:
  explicit LabelServer(LabelServerOptions options);
  ~LabelServer();
  LabelServer(const LabelServer&) = delete;
  LabelServer& operator=(const LabelServer&) = delete;

  // Binds the listening socket; returns the port. Throws seer::Error when it cannot.
  int Bind();
  // Serves until Stop() (from another thread or a signal watcher).
  void Serve();
  void Stop();
  // The URL with the token, to be printed once: http://HOST:PORT/login?token=…
  std::string LoginUrl() const;
  // Serves one request given as raw bytes, as if from 127.0.0.1 on a connection of its own, and
  // returns the raw response (status line, headers, body). Every check a socket's request
  // passes applies (Host, cookie, Origin, limits, rate). For the fuzz target (fuzz/) and tests.
  std::string HandleRaw(const std::string& request);
  int port() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// 128 random bits from getrandom(2) (or /dev/urandom), as 32 lowercase hex digits.
std::string RandomToken();
// Compares without an early exit, so the time taken does not reveal a matching prefix.
bool ConstantTimeEqual(const std::string& a, const std::string& b);
// True for 127.0.0.0/8, ::1 and "localhost".
bool IsLoopbackHost(const std::string& host);

}  // namespace seer
