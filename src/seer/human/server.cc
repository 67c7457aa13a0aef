#include "seer/human/server.h"

#include <arpa/inet.h>
#include <httplib.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/random.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <condition_variable>
#include <cstring>
#include <cstdio>
#include <deque>
#include <fstream>
#include <functional>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <sstream>

#include "seer/core/error.h"
#include "seer/human/label_store.h"
#include "seer/human/web_assets.h"

namespace seer {

namespace {

using nlohmann::json;

double Now() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

std::string Lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

// The headers every answer carries, whatever produced it (handler, rejection, error page).
void SecurityHeaders(httplib::Response& res) {
  if (res.has_header("Content-Security-Policy")) return;
  res.set_header("Content-Security-Policy",
                 "default-src 'self'; frame-ancestors 'none'; base-uri 'none'; form-action 'none'");
  res.set_header("X-Content-Type-Options", "nosniff");
  res.set_header("X-Frame-Options", "DENY");
  res.set_header("Referrer-Policy", "no-referrer");
  res.set_header("Cache-Control", "no-store");
}

void Reply(httplib::Response& res, int status, const json& body) {
  res.status = status;
  res.set_content(body.dump(), "application/json");
}

void Fail(httplib::Response& res, int status, const std::string& why) {
  Reply(res, status, json{{"error", why}});
}

// The cookie `name`'s value from a Cookie header, or "".
std::string CookieValue(const httplib::Request& req, const std::string& name) {
  const std::string header = req.get_header_value("Cookie");
  std::string value;
  size_t pos = 0;
  while (pos < header.size()) {
    size_t end = header.find(';', pos);
    if (end == std::string::npos) end = header.size();
    std::string part = header.substr(pos, end - pos);
    const size_t first = part.find_first_not_of(' ');
    part = first == std::string::npos ? "" : part.substr(first);
    if (part.compare(0, name.size() + 1, name + "=") == 0) value = part.substr(name.size() + 1);
    pos = end + 1;
  }
  return value;
}

// Nesting depth of a JSON text (brackets outside strings); submissions are flat objects, so
// anything deeper is refused before it reaches the parser.
int JsonDepth(const std::string& s) {
  int depth = 0, deepest = 0;
  bool in_string = false, escaped = false;
  for (char c : s) {
    if (in_string) {
      if (escaped) escaped = false;
      else if (c == '\\') escaped = true;
      else if (c == '"') in_string = false;
      continue;
    }
    if (c == '"') in_string = true;
    else if (c == '{' || c == '[') deepest = std::max(deepest, ++depth);
    else if (c == '}' || c == ']') --depth;
  }
  return deepest;
}

// Parses a submission strictly: one flat JSON object, valid UTF-8, no duplicate keys, exactly
// the keys in `required`. Returns nullopt with `why` set otherwise.
std::optional<json> ParseSubmission(const std::string& body,
                                    const std::set<std::string>& required, std::string* why) {
  if (JsonDepth(body) > 1) {
    *why = "the body must be one flat JSON object";
    return std::nullopt;
  }
  bool duplicate = false;
  std::set<std::string> seen;
  const json::parser_callback_t cb = [&](int depth, json::parse_event_t event, json& parsed) {
    if (event == json::parse_event_t::key && depth == 1) {
      if (!seen.insert(parsed.get<std::string>()).second) duplicate = true;
    }
    return true;
  };
  json j = json::parse(body, cb, /*allow_exceptions=*/false);
  if (j.is_discarded()) {
    *why = "the body is not valid JSON (or not valid UTF-8)";
    return std::nullopt;
  }
  if (!j.is_object()) {
    *why = "the body must be a JSON object";
    return std::nullopt;
  }
  if (duplicate) {
    *why = "duplicate key in the body";
    return std::nullopt;
  }
  for (auto it = j.begin(); it != j.end(); ++it) {
    if (!required.count(it.key())) {
      *why = "unknown key '" + it.key() + "'";
      return std::nullopt;
    }
  }
  for (const auto& k : required) {
    if (!j.contains(k)) {
      *why = "missing key '" + k + "'";
      return std::nullopt;
    }
  }
  return j;
}

// A pair id as submitted: a JSON integer in [1, 2^53), never a float, string or bool.
std::optional<int64_t> PairId(const json& v) {
  if (!v.is_number_integer()) return std::nullopt;
  if (v.is_number_unsigned()) {
    const uint64_t u = v.get<uint64_t>();
    if (u == 0 || u >= (1ull << 53)) return std::nullopt;
    return static_cast<int64_t>(u);
  }
  const int64_t i = v.get<int64_t>();
  if (i <= 0 || i >= (int64_t{1} << 53)) return std::nullopt;
  return i;
}

int StatusOf(StoreResult r) {
  switch (r) {
    case StoreResult::kOk: return 200;
    case StoreResult::kNoSuchPair: return 404;
    case StoreResult::kConflict:
    case StoreResult::kSessionClosed:
    case StoreResult::kNothingToUndo: return 409;
  }
  return 500;
}

std::string CsvNumber(double v) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.6f", v);
  return buf;
}

}  // namespace

std::string RandomToken() {
  unsigned char bytes[16];
  size_t got = 0;
  while (got < sizeof(bytes)) {
    const ssize_t n = getrandom(bytes + got, sizeof(bytes) - got, 0);
    if (n <= 0) break;
    got += static_cast<size_t>(n);
  }
  if (got < sizeof(bytes)) {
    std::ifstream urandom("/dev/urandom", std::ios::binary);
    if (!urandom.read(reinterpret_cast<char*>(bytes), sizeof(bytes))) {
      throw Error("cannot draw a random token: getrandom and /dev/urandom both failed");
    }
  }
  static const char* hex = "0123456789abcdef";
  std::string out;
  for (unsigned char b : bytes) {
    out += hex[b >> 4];
    out += hex[b & 15];
  }
  return out;
}

bool ConstantTimeEqual(const std::string& a, const std::string& b) {
  // Lengths are public (a token is always 32 hex digits); the contents are compared in full.
  unsigned char diff = a.size() == b.size() ? 0 : 1;
  const size_t n = std::max(a.size(), b.size());
  for (size_t i = 0; i < n; ++i) {
    const unsigned char x = i < a.size() ? a[i] : 0, y = i < b.size() ? b[i] : 0;
    diff |= x ^ y;
  }
  return diff == 0;
}

bool IsLoopbackHost(const std::string& host) {
  const std::string h = Lower(host);
  return h == "localhost" || h == "::1" || h == "[::1]" || h.rfind("127.", 0) == 0;
}

namespace {

// Set on the accepting thread while it turns away a connection over the limit (BoundedPool).
thread_local bool t_over_capacity = false;

// The connection limit. httplib 0.11.4's ThreadPool queues accepted connections without bound,
// so a flood of idle connections would pile up without end. This pool has `workers` threads
// and admits at most workers + max_queued connections at once (in service, finishing, or
// waiting for a worker); the accepting thread answers any further one itself, at once, with
// 503 (HttpServer below).
class BoundedPool : public httplib::TaskQueue {
 public:
  BoundedPool(int workers, int max_queued) : cap_(workers + max_queued) {
    for (int i = 0; i < workers; ++i) threads_.emplace_back([this] { Work(); });
  }
  void enqueue(std::function<void()> fn) override {
    {
      std::lock_guard<std::mutex> lock(mu_);
      if (admitted_ < cap_) {
        ++admitted_;
        jobs_.push_back(std::move(fn));
        cv_.notify_one();
        return;
      }
    }
    t_over_capacity = true;  // fn is httplib's process_and_close_socket(sock): the 503 path
    fn();
    t_over_capacity = false;
  }
  void shutdown() override {
    {
      std::lock_guard<std::mutex> lock(mu_);
      stop_ = true;
    }
    cv_.notify_all();
    for (auto& t : threads_) t.join();
  }

 private:
  void Work() {
    for (;;) {
      std::function<void()> fn;
      {
        std::unique_lock<std::mutex> lock(mu_);
        cv_.wait(lock, [this] { return stop_ || !jobs_.empty(); });
        if (jobs_.empty()) return;  // stopping, and nothing left to serve
        fn = std::move(jobs_.front());
        jobs_.pop_front();
      }
      fn();
      std::lock_guard<std::mutex> lock(mu_);
      --admitted_;
    }
  }

  const int cap_;
  int admitted_ = 0;
  bool stop_ = false;
  std::deque<std::function<void()>> jobs_;
  std::mutex mu_;
  std::condition_variable cv_;
  std::vector<std::thread> threads_;
};

// An accepted socket as httplib's Stream, with one deadline for everything the request sends:
// the request line, headers and body must all arrive within read_timeout of the connection's
// start. (httplib's own stream times each recv alone, so a client trickling a byte every few
// seconds would hold a worker indefinitely.) Each write may wait write_timeout.
class DeadlineStream : public httplib::Stream {
 public:
  DeadlineStream(int sock, double read_timeout_s, double write_timeout_s)
      : sock_(sock),
        deadline_(std::chrono::steady_clock::now() +
                  std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                      std::chrono::duration<double>(read_timeout_s))),
        write_timeout_ms_(static_cast<int>(write_timeout_s * 1000)) {}
  bool is_readable() const override { return Wait(POLLIN, RemainingMs()); }
  bool is_writable() const override { return Wait(POLLOUT, write_timeout_ms_); }
  ssize_t read(char* ptr, size_t size) override {
    if (!is_readable()) return -1;
    for (;;) {
      const ssize_t n = recv(sock_, ptr, size, 0);
      if (n < 0 && errno == EINTR) continue;
      return n;
    }
  }
  ssize_t write(const char* ptr, size_t size) override {
    if (!is_writable()) return -1;
    for (;;) {
      const ssize_t n = send(sock_, ptr, size, MSG_NOSIGNAL);
      if (n < 0 && errno == EINTR) continue;
      return n;
    }
  }
  void get_remote_ip_and_port(std::string& ip, int& port) const override {
    sockaddr_storage a{};
    socklen_t len = sizeof(a);
    if (getpeername(sock_, reinterpret_cast<sockaddr*>(&a), &len) == 0) Describe(a, ip, port);
  }
  void get_local_ip_and_port(std::string& ip, int& port) const override {
    sockaddr_storage a{};
    socklen_t len = sizeof(a);
    if (getsockname(sock_, reinterpret_cast<sockaddr*>(&a), &len) == 0) Describe(a, ip, port);
  }
  socket_t socket() const override { return sock_; }

 private:
  int RemainingMs() const {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline_ - std::chrono::steady_clock::now());
    return std::max<int>(0, static_cast<int>(left.count()));
  }
  bool Wait(short events, int timeout_ms) const {
    if (timeout_ms <= 0) return false;
    pollfd p{sock_, events, 0};
    for (;;) {
      const int r = poll(&p, 1, timeout_ms);
      if (r < 0 && errno == EINTR) continue;
      return r > 0 && (p.revents & (events | POLLHUP | POLLERR)) != 0;
    }
  }
  static void Describe(const sockaddr_storage& a, std::string& ip, int& port) {
    char buf[INET6_ADDRSTRLEN] = {};
    if (a.ss_family == AF_INET) {
      const auto& v4 = reinterpret_cast<const sockaddr_in&>(a);
      inet_ntop(AF_INET, &v4.sin_addr, buf, sizeof(buf));
      port = ntohs(v4.sin_port);
    } else if (a.ss_family == AF_INET6) {
      const auto& v6 = reinterpret_cast<const sockaddr_in6&>(a);
      inet_ntop(AF_INET6, &v6.sin6_addr, buf, sizeof(buf));
      port = ntohs(v6.sin6_port);
    }
    ip = buf;
  }

  int sock_;
  std::chrono::steady_clock::time_point deadline_;
  int write_timeout_ms_;
};

// httplib's server with one request per connection (a request refused before its body was read
// must not leave those bytes to be parsed as the next one) served through a DeadlineStream, the
// connections over the limit answered 503 (BoundedPool), and its one-request entry made
// reachable for HandleRaw. (process_and_close_socket is private in httplib::Server; a derived
// class may still override it, and httplib's accept loop calls it through the vtable.)
class HttpServer : public httplib::Server {
 public:
  double read_timeout_s = 5, write_timeout_s = 5;

  bool ProcessOne(httplib::Stream& stream) {
    bool closed = false;
    return process_request(stream, /*close_connection=*/true, closed, {});
  }

 private:
  bool process_and_close_socket(socket_t sock) override {
    bool ok = false;
    if (t_over_capacity) {
      static constexpr char kBusy[] =
          "HTTP/1.1 503 Service Unavailable\r\nRetry-After: 1\r\nContent-Length: 0\r\n"
          "X-Content-Type-Options: nosniff\r\nConnection: close\r\n\r\n";
      // On the accepting thread: never wait. The request already received is drained so
      // that the close sends a FIN after the answer, not a reset that could discard it.
      (void)send(sock, kBusy, sizeof(kBusy) - 1, MSG_NOSIGNAL | MSG_DONTWAIT);
      ::shutdown(sock, SHUT_WR);
      char sink[4096];
      while (recv(sock, sink, sizeof(sink), MSG_DONTWAIT) > 0) {
      }
    } else {
      DeadlineStream stream(sock, read_timeout_s, write_timeout_s);
      ok = ProcessOne(stream);
      ::shutdown(sock, SHUT_RDWR);
    }
    ::close(sock);
    return ok;
  }
};

// A connection in memory: reads the request bytes, collects the response bytes.
class MemoryStream : public httplib::Stream {
 public:
  MemoryStream(const std::string& in, int local_port) : in_(in), local_port_(local_port) {}
  bool is_readable() const override { return true; }
  bool is_writable() const override { return true; }
  ssize_t read(char* ptr, size_t size) override {
    const size_t n = std::min(size, in_.size() - pos_);
    std::memcpy(ptr, in_.data() + pos_, n);
    pos_ += n;
    return static_cast<ssize_t>(n);
  }
  ssize_t write(const char* ptr, size_t size) override {
    out_.append(ptr, size);
    return static_cast<ssize_t>(size);
  }
  void get_remote_ip_and_port(std::string& ip, int& port) const override {
    ip = "127.0.0.1";
    port = 40000;
  }
  void get_local_ip_and_port(std::string& ip, int& port) const override {
    ip = "127.0.0.1";
    port = local_port_;
  }
  socket_t socket() const override { return INVALID_SOCKET; }
  const std::string& out() const { return out_; }

 private:
  const std::string& in_;
  size_t pos_ = 0;
  int local_port_;
  std::string out_;
};

}  // namespace

struct LabelServer::Impl {
  LabelServerOptions opt;
  HttpServer http;
  std::unique_ptr<LabelStore> store;
  int port = 0;

  // Everything below, and every store access, is under `mu` (one SQLite connection).
  std::mutex mu;
  struct Login {
    std::string cookie;    // 128 random bits, hex
    std::string labeller;  // the labeller id every label of this login carries
    double last_seen = 0;
  };
  std::vector<Login> logins;
  // A pair handed out as the one to answer now is held for its login (hard); the prefetched
  // one is held softly: another login takes it when nothing else is left.
  struct Lease {
    std::string labeller;
    double until = 0;
    double shown_at = 0;  // when it was first handed out as the pair to answer now
    bool soft = false;
  };
  std::map<int64_t, Lease> leases;  // pair id → who holds it
  // Per session, a position before which every pair is answered or withdrawn (lowered by undo).
  std::map<int64_t, int64_t> low_water;
  // Whole-store figures (totals, gold consistency, model agreement), recomputed at most once a
  // second: they scan every label.
  json quality;
  double quality_at = 0;
  // The current session's counts, kept up to date by this server's own writes and re-read
  // from the store at least once a second (a trainer may publish or close meanwhile).
  int64_t counts_session = 0;
  LabelStore::Progress counts;
  double counts_at = 0;
  struct Bucket {
    double tokens = 0, at = 0;
  };
  std::map<std::string, Bucket> buckets;  // client address → token bucket
  std::mutex log_mu;
  std::ofstream access;

  static constexpr size_t kMaxLogins = 64;
  static constexpr const char* kCookie = "seer_session";

  std::set<std::string> AllowedHosts() const {
    const std::string own = opt.host.find(':') != std::string::npos && opt.host.front() != '['
                                ? "[" + opt.host + "]"
                                : opt.host;
    std::set<std::string> names = {"127.0.0.1", "localhost", "[::1]", Lower(own)};
    for (const auto& h : opt.extra_hosts) names.insert(Lower(h));
    std::set<std::string> out;
    for (const auto& n : names) {
      out.insert(n + ":" + std::to_string(port));
      if (port == 80) out.insert(n);  // browsers leave out the default port
    }
    return out;
  }

  // The login a request's cookie names, or nullptr (every cookie is compared in full).
  Login* FindLogin(const httplib::Request& req) {
    const std::string cookie = CookieValue(req, kCookie);
    if (cookie.size() != 32) return nullptr;
    Login* found = nullptr;
    for (auto& l : logins) {
      if (ConstantTimeEqual(l.cookie, cookie)) found = &l;
    }
    return found;
  }

  // Token bucket per client address: false when empty (the request gets 429).
  bool TakeToken(const std::string& addr) {
    const double now = Now();
    Bucket& b = buckets[addr];
    if (b.at == 0) b.tokens = opt.rate_burst;
    b.tokens = std::min(opt.rate_burst, b.tokens + (now - b.at) * opt.rate_per_s);
    b.at = now;
    if (b.tokens < 1) return false;
    b.tokens -= 1;
    return true;
  }

  // The checks every request passes before any handler runs; returns true when it answered.
  bool Screen(const httplib::Request& req, httplib::Response& res) {
    SecurityHeaders(res);
    {
      std::lock_guard<std::mutex> lock(mu);
      if (!TakeToken(req.remote_addr)) {
        res.set_header("Retry-After", "1");
        Fail(res, 429, "too many requests");
        return true;
      }
    }
    // Host allow-list against DNS rebinding.
    const auto hosts = AllowedHosts();
    if (req.get_header_value_count("Host") != 1 ||
        !hosts.count(Lower(req.get_header_value("Host")))) {
      Fail(res, 403, "Host not allowed");
      return true;
    }
    // Bodies: only with a Content-Length, never chunked, never over the limit.
    if (req.has_header("Transfer-Encoding")) {
      res.set_header("Connection", "close");
      Fail(res, 400, "chunked or encoded request bodies are not accepted");
      return true;
    }
    if (req.get_header_value_count("Content-Length") > 1) {
      res.set_header("Connection", "close");
      Fail(res, 400, "more than one Content-Length");
      return true;
    }
    if (req.method != "GET" && req.method != "POST" && req.method != "HEAD") {
      Fail(res, 405, "method not allowed");
      return true;
    }
    const std::string length = req.get_header_value("Content-Length");
    if (req.method == "POST") {
      if (length.empty() || length.size() > 9 ||
          length.find_first_not_of("0123456789") != std::string::npos) {
        res.set_header("Connection", "close");
        Fail(res, 411, "a POST needs a Content-Length");
        return true;
      }
      if (std::stoull(length) > opt.max_body_bytes) {
        res.set_header("Connection", "close");
        Fail(res, 413, "body too large");
        return true;
      }
      // Cross-site requests: the Origin must be this server, the body JSON.
      if (req.get_header_value("Origin") != "http://" + Lower(req.get_header_value("Host"))) {
        Fail(res, 403, "cross-origin POST");
        return true;
      }
      const std::string type = Lower(req.get_header_value("Content-Type"));
      if (type != "application/json" && type != "application/json; charset=utf-8") {
        Fail(res, 415, "Content-Type must be application/json");
        return true;
      }
    } else if (!length.empty() && length != "0") {
      res.set_header("Connection", "close");
      Fail(res, 400, "a GET carries no body");
      return true;
    }
    // Authentication: the login route takes the token; every other route needs the cookie.
    if (req.path == "/login") return false;
    std::lock_guard<std::mutex> lock(mu);
    Login* login = FindLogin(req);
    if (!login) {
      if (req.path == "/" && req.method == "GET") {
        res.status = 401;
        res.set_content("Not logged in: open the URL that `seer label serve` printed.\n",
                        "text/plain");
      } else {
        Fail(res, 401, "not logged in");
      }
      return true;
    }
    login->last_seen = Now();
    return false;
  }

  std::string LabellerOf(const httplib::Request& req) {
    Login* l = FindLogin(req);
    return l ? l->labeller : std::string();
  }

  void Log(const httplib::Request& req, const httplib::Response& res) {
    if (!access.is_open()) return;
    // The path only: never the query (it holds the token at login), never a header.
    std::lock_guard<std::mutex> lock(log_mu);
    char when[32];
    std::snprintf(when, sizeof(when), "%.3f", Now());
    access << when << ' ' << req.remote_addr << ' ' << req.method << ' ' << req.path << ' '
           << res.status << '\n';
    access.flush();
  }

  // GET /login?token=T: a valid token gets a fresh session cookie and a redirect to the page.
  void HandleLogin(const httplib::Request& req, httplib::Response& res) {
    // Exactly /login?token=<the token>: nothing else in the query.
    const std::string prefix = "/login?token=";
    const bool shaped = req.target.compare(0, prefix.size(), prefix) == 0;
    if (!shaped || !ConstantTimeEqual(req.target.substr(prefix.size()), opt.token)) {
      Fail(res, 403, "wrong or missing token");
      return;
    }
    Login l;
    l.cookie = RandomToken();
    l.labeller = "web-" + RandomToken().substr(0, 12);
    l.last_seen = Now();
    {
      std::lock_guard<std::mutex> lock(mu);
      if (logins.size() >= kMaxLogins) {
        // The login idle longest gives way.
        auto oldest = std::min_element(logins.begin(), logins.end(), [](auto& a, auto& b) {
          return a.last_seen < b.last_seen;
        });
        logins.erase(oldest);
      }
      logins.push_back(l);
    }
    res.set_header("Set-Cookie", std::string(kCookie) + "=" + l.cookie +
                                     "; HttpOnly; SameSite=Strict; Path=/");
    res.set_header("Location", "/");
    res.status = 303;
  }

  json PairJson(const StoredPair& p) {
    json j = {{"pair_id", p.id}, {"session_id", p.session_id}, {"position", p.position}};
    for (bool left : {true, false}) {
      // The left clip is segment 2 when the pair is swapped.
      const bool second = left == p.spec.swapped;
      const auto clip = store->PairClip(p.id, second);
      const SegmentRef& seg = second ? p.spec.second : p.spec.first;
      json side = {{"url", "/api/clip/" + std::to_string(p.id) + (left ? "/left" : "/right")},
                   {"frames", clip ? clip->frames : 0},
                   {"steps", seg.length}};
      if (clip) {
        side["width"] = clip->width;
        side["height"] = clip->height;
      }
      j[left ? "left" : "right"] = side;
    }
    return j;
  }

  json ProgressJson() {
    json j = {{"instruction", opt.instruction}, {"fps", opt.fps}};
    const auto sessions = store->Sessions();
    const auto open = store->OpenSession();
    const int64_t current = open ? *open : (sessions.empty() ? 0 : sessions.back());
    json s = {{"id", current},
              {"k", 0},
              {"n", static_cast<int64_t>(sessions.size())},
              {"open", open.has_value()}};
    if (current) {
      s["k"] = std::find(sessions.begin(), sessions.end(), current) - sessions.begin() + 1;
      if (counts_session != current || Now() - counts_at > 1.0) {
        counts = store->SessionProgress(current);
        counts_session = current;
        counts_at = Now();
      }
      const auto& p = counts;
      s["asked"] = p.asked;
      s["answered"] = p.answered;
      s["skips"] = p.skips;
      s["withdrawn"] = p.withdrawn;
    }
    j["session"] = s;
    const double now = Now();
    if (now - quality_at > 1.0) {
      const auto c = store->CountLabels();
      const auto g = store->GoldConsistency();
      const auto m = store->ModelAgreement();
      quality = {{"total",
                  {{"labels", c.labels}, {"skips", c.skips}, {"retractions", c.retractions}}},
                 {"gold", {{"compared", g.compared}, {"agreed", g.agreed}}},
                 {"model", {{"compared", m.compared}, {"agreed", m.agreed}}}};
      quality_at = now;
    }
    for (auto it = quality.begin(); it != quality.end(); ++it) j[it.key()] = it.value();
    return j;
  }

  // GET /api/next: the pair to answer now and the one after it (prefetched by the page), leased
  // to this login so that other logins get other pairs.
  void HandleNext(const httplib::Request& req, httplib::Response& res) {
    std::lock_guard<std::mutex> lock(mu);
    const std::string me = LabellerOf(req);
    // The login may have given way to a newer one since Screen saw it (logins are capped).
    if (me.empty()) return Fail(res, 401, "not logged in");
    json out = {{"progress", ProgressJson()}, {"pairs", json::array()}};
    const auto open = store->OpenSession();
    if (!open) {
      Reply(res, 200, out);
      return;
    }
    const double now = Now();
    for (auto it = leases.begin(); it != leases.end();) {
      it = it->second.until < now ? leases.erase(it) : std::next(it);
    }
    int64_t& from = low_water[*open];
    const auto candidates =
        store->Unlabelled(*open, static_cast<int64_t>(leases.size()) + 2, from);
    if (!candidates.empty()) from = candidates.front().position;
    // First the pairs free or already this login's; a softly held one only when none is left.
    std::vector<const StoredPair*> chosen;
    for (int pass = 0; pass < 2 && chosen.size() < 2; ++pass) {
      for (const auto& p : candidates) {
        if (chosen.size() == 2) break;
        if (std::find(chosen.begin(), chosen.end(), &p) != chosen.end()) continue;
        auto it = leases.find(p.id);
        const bool free = it == leases.end() || it->second.labeller == me;
        const bool stealable = it != leases.end() && it->second.soft;
        if (pass == 0 ? free : (stealable && chosen.empty())) chosen.push_back(&p);
      }
    }
    for (size_t i = 0; i < chosen.size(); ++i) {
      auto it = leases.find(chosen[i]->id);
      const bool mine_hard = it != leases.end() && it->second.labeller == me && !it->second.soft;
      Lease& lease = leases[chosen[i]->id];
      if (lease.labeller != me) lease = Lease{};
      lease.labeller = me;
      lease.until = now + opt.lease_s;
      lease.soft = i == 1 && !mine_hard;
      if (i == 0 && lease.shown_at == 0) lease.shown_at = now;
      out["pairs"].push_back(PairJson(*chosen[i]));
    }
    Reply(res, 200, out);
  }

  // POST /api/label {"pair_id": N, "choice": "left"|"right"|"equal"|"skip"}.
  void HandleLabel(const httplib::Request& req, httplib::Response& res) {
    std::string why;
    const auto body = ParseSubmission(req.body, {"pair_id", "choice"}, &why);
    if (!body) return Fail(res, 400, why);
    const auto pair_id = PairId((*body)["pair_id"]);
    if (!pair_id) return Fail(res, 400, "pair_id must be a positive integer");
    const json& c = (*body)["choice"];
    if (!c.is_string()) return Fail(res, 400, "choice must be a string");
    const std::string choice = c.get<std::string>();
    if (choice != "left" && choice != "right" && choice != "equal" && choice != "skip") {
      return Fail(res, 400, "choice must be one of left, right, equal, skip");
    }
    std::lock_guard<std::mutex> lock(mu);
    const std::string me = LabellerOf(req);
    // The login may have given way to a newer one since Screen saw it (logins are capped).
    if (me.empty()) return Fail(res, 401, "not logged in");
    const double now = Now();
    auto lease = leases.find(*pair_id);
    if (lease != leases.end() && lease->second.labeller != me && !lease->second.soft &&
        lease->second.until >= now) {
      return Fail(res, 409, "the pair is being answered in another login");
    }
    const double shown_at =
        lease != leases.end() && lease->second.labeller == me && lease->second.shown_at > 0
            ? lease->second.shown_at
            : now;
    int64_t label_id = 0;
    // "Given" means this 2xx: AddLabel has committed its transaction before the reply.
    const StoreResult r =
        store->AddLabel(*pair_id, me, ParseScreenChoice(choice), shown_at, now, &label_id);
    if (r != StoreResult::kOk) return Fail(res, StatusOf(r), ToString(r));
    if (lease != leases.end()) leases.erase(lease);
    if (const auto pair = store->Pair(*pair_id); pair && pair->session_id == counts_session) {
      ++counts.answered;
      if (choice == "skip") ++counts.skips;
    }
    Reply(res, 200, {{"label_id", label_id}, {"pair_id", *pair_id}, {"progress", ProgressJson()}});
  }

  // POST /api/undo {"pair_id": N}: retracts this login's label of the pair while its session is
  // open; the pair goes back to this login (lease) to be answered again.
  void HandleUndo(const httplib::Request& req, httplib::Response& res) {
    std::string why;
    const auto body = ParseSubmission(req.body, {"pair_id"}, &why);
    if (!body) return Fail(res, 400, why);
    const auto pair_id = PairId((*body)["pair_id"]);
    if (!pair_id) return Fail(res, 400, "pair_id must be a positive integer");
    std::lock_guard<std::mutex> lock(mu);
    const std::string me = LabellerOf(req);
    // The login may have given way to a newer one since Screen saw it (logins are capped).
    if (me.empty()) return Fail(res, 401, "not logged in");
    const double now = Now();
    const StoreResult r = store->Undo(*pair_id, me, now);
    if (r != StoreResult::kOk) return Fail(res, StatusOf(r), ToString(r));
    leases[*pair_id] = Lease{me, now + opt.lease_s, now, false};
    const auto pair = store->Pair(*pair_id);
    auto lw = low_water.find(pair->session_id);
    if (lw != low_water.end()) lw->second = std::min(lw->second, pair->position);
    quality_at = 0;
    counts_at = 0;
    Reply(res, 200, {{"pair_id", *pair_id}, {"progress", ProgressJson()}});
  }

  // GET /api/clip/<pair id>/<left|right>: the sprite sheet of the segment shown on that side.
  void HandleClip(const httplib::Request& req, httplib::Response& res) {
    int64_t pair_id = 0;
    try {
      pair_id = std::stoll(req.matches[1].str());
    } catch (const std::exception&) {
      return Fail(res, 404, "no such clip");
    }
    const bool left = req.matches[2].str() == "left";
    std::lock_guard<std::mutex> lock(mu);
    const auto pair = store->Pair(pair_id);
    if (!pair) return Fail(res, 404, "no such clip");
    const auto clip = store->PairClip(pair_id, left == pair->spec.swapped);
    if (!clip) return Fail(res, 404, "no such clip");
    res.status = 200;
    res.set_content(std::string(clip->png.begin(), clip->png.end()), "image/png");
  }

  // GET /api/export.csv: one row per active label, segments in the publisher's order.
  void HandleExportCsv(httplib::Response& res) {
    std::lock_guard<std::mutex> lock(mu);
    std::ostringstream o;
    o << "label_id,pair_id,session_id,position,first_episode,first_start,first_length,"
         "second_episode,second_start,second_length,swapped,gold_of,labeller,choice,preference,"
         "shown_at,answered_at\n";
    for (const auto& r : store->AllLabels()) {
      const auto& s = r.pair.spec;
      o << r.label.id << ',' << r.pair.id << ',' << r.pair.session_id << ',' << r.pair.position
        << ',' << s.first.episode_id << ',' << s.first.start << ',' << s.first.length << ','
        << s.second.episode_id << ',' << s.second.start << ',' << s.second.length << ','
        << (s.swapped ? 1 : 0) << ',' << (s.gold_of ? std::to_string(*s.gold_of) : "") << ','
        << r.label.labeller << ',' << ToString(r.label.choice) << ','
        << ToString(r.label.preference) << ',' << CsvNumber(r.label.shown_at) << ','
        << CsvNumber(r.label.answered_at) << '\n';
    }
    res.status = 200;
    res.set_header("Content-Disposition", "attachment; filename=\"labels.csv\"");
    res.set_content(o.str(), "text/csv");
  }

  // GET /api/export.json: Preference Transformer's label layout (indices, indices_2,
  // label_human with 0 = first, 1 = second, -1 = equal) as JSON; skips are left out.
  void HandleExportPt(httplib::Response& res) {
    std::lock_guard<std::mutex> lock(mu);
    json j = {{"format", "seer-pt-labels-1"},
              {"indices", json::array()},
              {"indices_2", json::array()},
              {"episodes", json::array()},
              {"episodes_2", json::array()},
              {"lengths", json::array()},
              {"label_human", json::array()}};
    for (const auto& r : store->AllLabels()) {
      const Preference p = r.label.preference;
      if (p == Preference::kSkip) continue;
      j["indices"].push_back(r.pair.spec.first.start);
      j["indices_2"].push_back(r.pair.spec.second.start);
      j["episodes"].push_back(r.pair.spec.first.episode_id);
      j["episodes_2"].push_back(r.pair.spec.second.episode_id);
      j["lengths"].push_back(r.pair.spec.first.length);
      j["label_human"].push_back(p == Preference::kFirst ? 0 : p == Preference::kSecond ? 1 : -1);
    }
    res.status = 200;
    res.set_header("Content-Disposition", "attachment; filename=\"labels_pt.json\"");
    res.set_content(j.dump(), "application/json");
  }

  void Asset(httplib::Response& res, const char* name, const char* type) {
    const WebAsset* a = FindWebAsset(name);
    if (!a) return Fail(res, 404, "not found");
    res.status = 200;
    res.set_content(std::string(reinterpret_cast<const char*>(a->data), a->size), type);
  }

  void Routes() {
    http.set_pre_routing_handler([this](const httplib::Request& req, httplib::Response& res) {
      return Screen(req, res) ? httplib::Server::HandlerResponse::Handled
                              : httplib::Server::HandlerResponse::Unhandled;
    });
    http.set_post_routing_handler(
        [](const httplib::Request&, httplib::Response& res) { SecurityHeaders(res); });
    http.set_error_handler([](const httplib::Request&, httplib::Response& res) {
      SecurityHeaders(res);
      if (res.body.empty()) {
        res.set_content(json{{"error", "HTTP " + std::to_string(res.status)}}.dump(),
                        "application/json");
      }
    });
    http.set_exception_handler(
        [](const httplib::Request&, httplib::Response& res, std::exception_ptr) {
          SecurityHeaders(res);
          Fail(res, 500, "internal error");
        });
    http.set_logger([this](const httplib::Request& req, const httplib::Response& res) {
      Log(req, res);
    });

    http.Get("/login", [this](const auto& req, auto& res) { HandleLogin(req, res); });
    http.Get("/", [this](const auto&, auto& res) {
      Asset(res, "index.html", "text/html; charset=utf-8");
    });
    http.Get("/app.js", [this](const auto&, auto& res) {
      Asset(res, "app.js", "text/javascript; charset=utf-8");
    });
    http.Get("/app.css", [this](const auto&, auto& res) {
      Asset(res, "app.css", "text/css; charset=utf-8");
    });
    http.Get("/api/next", [this](const auto& req, auto& res) { HandleNext(req, res); });
    http.Get("/api/progress", [this](const auto&, auto& res) {
      std::lock_guard<std::mutex> lock(mu);
      Reply(res, 200, ProgressJson());
    });
    http.Get(R"(/api/clip/([0-9]{1,15})/(left|right))",
             [this](const auto& req, auto& res) { HandleClip(req, res); });
    http.Get("/api/export.csv", [this](const auto&, auto& res) { HandleExportCsv(res); });
    http.Get("/api/export.json", [this](const auto&, auto& res) { HandleExportPt(res); });
    http.Post("/api/label", [this](const auto& req, auto& res) { HandleLabel(req, res); });
    http.Post("/api/undo", [this](const auto& req, auto& res) { HandleUndo(req, res); });
  }
};

LabelServer::LabelServer(LabelServerOptions options) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.opt = std::move(options);
  if (m.opt.token.empty()) m.opt.token = RandomToken();
  SEER_CHECK(m.opt.fps > 0 && m.opt.fps <= 240) << "label.fps must be in [1, 240]";
  m.store = std::make_unique<LabelStore>(LabelStore::Open(m.opt.store_path));
  if (!m.opt.access_log.empty()) {
    m.access.open(m.opt.access_log, std::ios::app);
    if (!m.access) throw Error("cannot open the access log '" + m.opt.access_log + "'");
  }
  // Limits: bodies, timeouts (a whole request within read_timeout_s: DeadlineStream),
  // connections (max_connections served at once, max_queued more waiting, any further one
  // answered 503: BoundedPool).
  m.http.set_payload_max_length(m.opt.max_body_bytes);
  // httplib sets these as the accepted socket's kernel timeouts (a bound on a send that blocks
  // after poll); DeadlineStream applies the request deadline itself.
  m.http.set_read_timeout(m.opt.read_timeout_s, 0);
  m.http.set_write_timeout(m.opt.read_timeout_s, 0);
  m.http.read_timeout_s = m.opt.read_timeout_s;
  m.http.write_timeout_s = m.opt.read_timeout_s;
  m.http.set_tcp_nodelay(true);
  const int workers = std::max(1, m.opt.max_connections);
  const int queued = std::max(0, m.opt.max_queued);
  m.http.new_task_queue = [workers, queued] { return new BoundedPool(workers, queued); };
  m.Routes();
}

LabelServer::~LabelServer() = default;

int LabelServer::Bind() {
  Impl& m = *impl_;
  const std::string host = m.opt.host == "[::1]" ? "::1" : m.opt.host;
  if (m.opt.port == 0) {
    m.port = m.http.bind_to_any_port(host);
    if (m.port <= 0) throw Error("cannot bind to " + m.opt.host + " (any port)");
  } else {
    if (!m.http.bind_to_port(host, m.opt.port)) {
      throw Error("cannot bind to " + m.opt.host + ":" + std::to_string(m.opt.port));
    }
    m.port = m.opt.port;
  }
  return m.port;
}

void LabelServer::Serve() { impl_->http.listen_after_bind(); }
void LabelServer::Stop() { impl_->http.stop(); }
int LabelServer::port() const { return impl_->port; }

std::string LabelServer::HandleRaw(const std::string& request) {
  MemoryStream stream(request, impl_->port);
  impl_->http.ProcessOne(stream);
  return stream.out();
}

std::string LabelServer::LoginUrl() const {
  const std::string host = impl_->opt.host.find(':') != std::string::npos &&
                                   impl_->opt.host.front() != '['
                               ? "[" + impl_->opt.host + "]"
                               : impl_->opt.host;
  return "http://" + host + ":" + std::to_string(impl_->port) + "/login?token=" +
         impl_->opt.token;
}

}  // namespace seer
