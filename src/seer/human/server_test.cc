// Tests for human/server: the happy path (login, next, label, 409 on a repeat, undo, exports,
// clips by side), hostile requests (ecosystem.md §3.4 W2–W4, W8: each gets a 4xx, the store's
// dump is unchanged and the server stays up), the rate limit, the token kept out of the access
// log, a scripted stand-in labeller feeding a publisher through HTTP, and a load test (8
// clients × 1000 labels: none lost, none duplicated).
#include "seer/human/server.h"

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <httplib.h>
#include <netinet/in.h>
#include <poll.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <regex>
#include <set>
#include <sstream>
#include <thread>

#include "seer/human/clip.h"
#include "seer/human/feedback_session.h"
#include "seer/human/label_store.h"

namespace seer {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr const char* kToken = "0123456789abcdef0123456789abcdef";

double Now() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

// A TCP connection to 127.0.0.1:port; -1 when it cannot connect.
int Connect(int port) {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<uint16_t>(port));
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) != 0) {
    close(fd);
    return -1;
  }
  return fd;
}

// One request over a fresh socket, bytes as given; returns the whole answer ("" on no answer).
std::string Raw(int port, const std::string& request, int timeout_ms = 3000) {
  const int fd = Connect(port);
  if (fd < 0) return "";
  timeval tv{timeout_ms / 1000, (timeout_ms % 1000) * 1000};
  setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof(tv));
  setsockopt(fd, SOL_SOCKET, SO_SNDTIMEO, &tv, sizeof(tv));
  size_t sent = 0;
  while (sent < request.size()) {
    const ssize_t n = send(fd, request.data() + sent, request.size() - sent, MSG_NOSIGNAL);
    if (n <= 0) break;  // the server may close early (e.g. 413): read what it said
    sent += static_cast<size_t>(n);
  }
  std::string out;
  char buf[4096];
  for (;;) {
    const ssize_t n = recv(fd, buf, sizeof(buf), 0);
    if (n <= 0) break;
    out.append(buf, static_cast<size_t>(n));
  }
  close(fd);
  return out;
}

int StatusOf(const std::string& response) {
  if (response.compare(0, 9, "HTTP/1.1 ") != 0 && response.compare(0, 9, "HTTP/1.0 ") != 0) {
    return 0;
  }
  return std::atoi(response.c_str() + 9);
}

std::string BodyOf(const std::string& response) {
  const size_t p = response.find("\r\n\r\n");
  return p == std::string::npos ? "" : response.substr(p + 4);
}

std::string HeaderOf(const std::string& response, const std::string& name) {
  const std::string key = "\r\n" + name + ": ";
  const size_t p = response.find(key);
  if (p == std::string::npos) return "";
  const size_t e = response.find("\r\n", p + key.size());
  return response.substr(p + key.size(), e - p - key.size());
}

class ServerTest : public testing::Test {
 protected:
  void SetUp() override {
    // Fsyncs are cheap in /dev/shm; the load test commits thousands of labels.
    const fs::path base = fs::is_directory("/dev/shm") ? fs::path("/dev/shm")
                                                       : fs::temp_directory_path();
    dir_ = base / ("seer_server_" + std::to_string(getpid()) + "_" +
                   testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    path_ = (dir_ / "labels.sqlite").string();
    log_ = (dir_ / "access.log").string();
  }
  void TearDown() override {
    StopServer();
    fs::remove_all(dir_);
  }

  static Clip SolidClip(uint8_t level, int frames = 3) {
    std::vector<Image> v;
    for (int k = 0; k < frames; ++k) {
      Image im(4, 4);
      for (auto& b : im.rgb) b = level;
      im.pixel(0, 0)[0] = static_cast<uint8_t>(k);
      v.push_back(im);
    }
    return MakeClip(v);
  }

  // Publishes a session of n pairs (odd positions swapped; clips only when asked).
  int64_t Publish(int n, bool clips = false) {
    LabelStore store = LabelStore::Open(path_);
    std::vector<PairSpec> pairs;
    for (int i = 0; i < n; ++i) {
      PairSpec p;
      p.first = {2 * i, 0, 3};
      p.second = {2 * i + 1, 0, 3};
      p.swapped = i % 2 == 1;
      if (clips) {
        p.first_clip = SolidClip(10);
        p.second_clip = SolidClip(200);
      }
      pairs.push_back(std::move(p));
    }
    return store.PublishSession(100, pairs, Now());
  }

  void StartServer(double rate = 1e6, double burst = 1e6, int max_connections = 16,
                   int max_queued = 48) {
    LabelServerOptions o;
    o.max_connections = max_connections;
    o.max_queued = max_queued;
    o.store_path = path_;
    o.token = kToken;
    o.access_log = log_;
    o.rate_per_s = rate;
    o.rate_burst = burst;
    o.instruction = "stand on the hind legs";
    o.read_timeout_s = 1;
    server_ = std::make_unique<LabelServer>(o);
    port_ = server_->Bind();
    thread_ = std::thread([this] { server_->Serve(); });
    for (int i = 0; i < 200 && StatusOf(Get("/login")) == 0; ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }
  void StopServer() {
    if (!server_) return;
    server_->Stop();
    thread_.join();
    server_.reset();
  }

  std::string Host() const { return "127.0.0.1:" + std::to_string(port_); }
  std::string Origin() const { return "http://" + Host(); }

  // Requests with the usual headers; `extra` adds raw header lines ("Name: value\r\n").
  std::string Get(const std::string& target, const std::string& cookie = "",
                  const std::string& extra = "") {
    std::string r = "GET " + target + " HTTP/1.1\r\nHost: " + Host() + "\r\n";
    if (!cookie.empty()) r += "Cookie: seer_session=" + cookie + "\r\n";
    return Raw(port_, r + extra + "Connection: close\r\n\r\n");
  }
  std::string Post(const std::string& target, const std::string& body, const std::string& cookie,
                   const std::string& extra = "", bool origin = true, bool type = true) {
    std::string r = "POST " + target + " HTTP/1.1\r\nHost: " + Host() + "\r\n";
    if (!cookie.empty()) r += "Cookie: seer_session=" + cookie + "\r\n";
    if (origin) r += "Origin: " + Origin() + "\r\n";
    if (type) r += "Content-Type: application/json\r\n";
    r += "Content-Length: " + std::to_string(body.size()) + "\r\n";
    return Raw(port_, r + extra + "Connection: close\r\n\r\n" + body);
  }

  std::string Login() {
    const std::string r = Get(std::string("/login?token=") + kToken);
    EXPECT_EQ(StatusOf(r), 303) << r;
    const std::string cookie = HeaderOf(r, "Set-Cookie");
    EXPECT_NE(cookie.find("HttpOnly"), std::string::npos);
    EXPECT_NE(cookie.find("SameSite=Strict"), std::string::npos);
    const size_t eq = cookie.find('='), semi = cookie.find(';');
    return cookie.substr(eq + 1, semi - eq - 1);
  }

  std::string DumpHash() {
    LabelStore store = LabelStore::Open(path_);
    return std::to_string(std::hash<std::string>()(store.Dump()));
  }

  fs::path dir_;
  std::string path_, log_;
  std::unique_ptr<LabelServer> server_;
  std::thread thread_;
  int port_ = 0;
};

// HandleRaw (the fuzz target's entry) answers as a socket does: the same checks, the same store.
TEST_F(ServerTest, HandleRawAnswersAsASocket) {
  Publish(2, /*clips=*/true);
  StartServer();
  const std::string host = "Host: " + Host() + "\r\n";
  const std::string login = server_->HandleRaw(std::string("GET /login?token=") + kToken +
                                               " HTTP/1.1\r\n" + host + "\r\n");
  ASSERT_EQ(StatusOf(login), 303) << login;
  const std::string set = HeaderOf(login, "Set-Cookie");
  const std::string cookie = set.substr(set.find('=') + 1, 32);
  // Without the cookie: refused; with it: the open session's first pair.
  EXPECT_EQ(StatusOf(server_->HandleRaw("GET /api/next HTTP/1.1\r\n" + host + "\r\n")), 401);
  const std::string next = server_->HandleRaw("GET /api/next HTTP/1.1\r\n" + host +
                                              "Cookie: seer_session=" + cookie + "\r\n\r\n");
  ASSERT_EQ(StatusOf(next), 200) << next;
  EXPECT_NE(next.find("\"pair_id\":1"), std::string::npos) << next;
  // A label through HandleRaw is in the store, and a socket's repeat of it is refused (409).
  const std::string body = R"({"pair_id":1,"choice":"left"})";
  const std::string post = "POST /api/label HTTP/1.1\r\n" + host + "Cookie: seer_session=" +
                           cookie + "\r\nOrigin: " + Origin() +
                           "\r\nContent-Type: application/json\r\nContent-Length: " +
                           std::to_string(body.size()) + "\r\n\r\n" + body;
  EXPECT_EQ(StatusOf(server_->HandleRaw(post)), 200);
  EXPECT_EQ(StatusOf(Post("/api/label", body, cookie)), 409);
  // A wrong Host is refused as on a socket; garbage gets a 400, not a crash.
  EXPECT_EQ(StatusOf(server_->HandleRaw("GET / HTTP/1.1\r\nHost: evil.example\r\n\r\n")), 403);
  EXPECT_EQ(StatusOf(server_->HandleRaw("\x01\x02 nonsense\r\n\r\n")), 400);
}

// The address a listening TCP socket on `port` is bound to, from the kernel's table
// (little-endian hex: 0100007F is 127.0.0.1, 00000000 any); "" when none listens there.
std::string ListeningAddress(int port) {
  std::ifstream tcp("/proc/net/tcp");
  std::string line, address;
  char port_hex[8];
  std::snprintf(port_hex, sizeof(port_hex), "%04X", port);
  while (std::getline(tcp, line)) {
    std::istringstream in(line);
    std::string slot, local, remote, state;
    in >> slot >> local >> remote >> state;
    if (state == "0A" && local.size() > 5 && local.substr(local.size() - 4) == port_hex) {
      address = local.substr(0, local.size() - 5);
    }
  }
  return address;
}

// By default the server listens on 127.0.0.1 only (ecosystem.md §3.3): the kernel's table of
// listening TCP sockets shows the bound port on the loopback address, and the printed URL
// names it. `host` (--host) moves it, and the Host allow-list takes the bound host.
TEST_F(ServerTest, ListensOnLoopbackByDefault) {
  ASSERT_TRUE(fs::exists("/proc/net/tcp"));
  LabelServerOptions o;
  o.store_path = path_;
  {
    LabelServer server(o);
    const int port = server.Bind();
    EXPECT_EQ(server.LoginUrl().rfind("http://127.0.0.1:" + std::to_string(port) + "/login?token=", 0),
              0u)
        << server.LoginUrl();
    EXPECT_EQ(ListeningAddress(port), "0100007F");  // never 00000000 (any address)
  }
  o.host = "127.0.0.2";
  o.token = kToken;
  LabelServer other(o);
  const int port = other.Bind();
  EXPECT_EQ(ListeningAddress(port), "0200007F");
  EXPECT_EQ(other.LoginUrl().rfind("http://127.0.0.2:", 0), 0u) << other.LoginUrl();
  const std::string login = other.HandleRaw(std::string("GET /login?token=") + kToken +
                                            " HTTP/1.1\r\nHost: 127.0.0.2:" +
                                            std::to_string(port) + "\r\n\r\n");
  EXPECT_EQ(StatusOf(login), 303) << login;
}

TEST_F(ServerTest, TokenAndComparison) {
  const std::string a = RandomToken(), b = RandomToken();
  EXPECT_EQ(a.size(), 32u);
  EXPECT_NE(a, b);
  EXPECT_EQ(a.find_first_not_of("0123456789abcdef"), std::string::npos);
  EXPECT_TRUE(ConstantTimeEqual(a, a));
  EXPECT_FALSE(ConstantTimeEqual(a, b));
  EXPECT_FALSE(ConstantTimeEqual(a, a.substr(0, 31)));
  EXPECT_FALSE(ConstantTimeEqual("", a));
  EXPECT_TRUE(IsLoopbackHost("127.0.0.1"));
  EXPECT_TRUE(IsLoopbackHost("::1"));
  EXPECT_FALSE(IsLoopbackHost("0.0.0.0"));
}

TEST_F(ServerTest, LabelUndoRepeatAndExports) {
  const int64_t session = Publish(4, /*clips=*/true);
  StartServer();
  const std::string c = Login();

  // The page and its files carry the security headers.
  const std::string page = Get("/", c);
  EXPECT_EQ(StatusOf(page), 200);
  EXPECT_EQ(HeaderOf(page, "Content-Security-Policy").rfind("default-src 'self'", 0), 0u);
  EXPECT_EQ(HeaderOf(page, "X-Content-Type-Options"), "nosniff");
  EXPECT_EQ(StatusOf(Get("/app.js", c)), 200);
  EXPECT_EQ(StatusOf(Get("/app.css", c)), 200);

  // Next: the first pair and the prefetched second, never the swap or any return.
  const std::string next_body = BodyOf(Get("/api/next", c));
  const json next = json::parse(next_body);
  ASSERT_EQ(next["pairs"].size(), 2u);
  EXPECT_FALSE(next["pairs"][0].contains("swapped"));
  EXPECT_EQ(next_body.find("reward"), std::string::npos) << next_body;
  EXPECT_EQ(next_body.find("return"), std::string::npos) << next_body;
  EXPECT_EQ(next["progress"]["instruction"], "stand on the hind legs");
  EXPECT_EQ(next["progress"]["session"]["asked"], 4);
  const int64_t p0 = next["pairs"][0]["pair_id"], p1 = next["pairs"][1]["pair_id"];

  // Clips by side: pair 1 is swapped, so its left clip is segment 2.
  LabelStore store = LabelStore::Open(path_);
  const std::string left1 = BodyOf(Get("/api/clip/" + std::to_string(p1) + "/left", c));
  EXPECT_EQ(std::vector<uint8_t>(left1.begin(), left1.end()), store.PairClip(p1, true)->png);
  const std::string left0 = BodyOf(Get("/api/clip/" + std::to_string(p0) + "/left", c));
  EXPECT_EQ(std::vector<uint8_t>(left0.begin(), left0.end()), store.PairClip(p0, false)->png);

  // Label, repeat (409), undo, label again; "right" on the swapped pair means segment 1.
  const auto label = [&](int64_t id, const std::string& choice) {
    return StatusOf(Post("/api/label", json{{"pair_id", id}, {"choice", choice}}.dump(), c));
  };
  EXPECT_EQ(label(p0, "left"), 200);
  EXPECT_EQ(label(p0, "left"), 409);
  EXPECT_EQ(StatusOf(Post("/api/undo", json{{"pair_id", p0}}.dump(), c)), 200);
  EXPECT_EQ(StatusOf(Post("/api/undo", json{{"pair_id", p0}}.dump(), c)), 409);
  EXPECT_EQ(label(p0, "equal"), 200);
  EXPECT_EQ(label(p1, "right"), 200);
  // Another login neither undoes this one's label nor takes its leased pairs.
  const std::string other = Login();
  EXPECT_EQ(StatusOf(Post("/api/undo", json{{"pair_id", p1}}.dump(), other)), 409);

  const auto labels = store.SessionLabels(session);
  ASSERT_EQ(labels.size(), 2u);
  EXPECT_EQ(labels[0].preference, Preference::kEqual);
  EXPECT_EQ(labels[1].preference, Preference::kFirst);
  EXPECT_EQ(labels[0].labeller, labels[1].labeller);
  EXPECT_EQ(labels[0].labeller.rfind("web-", 0), 0u);
  EXPECT_EQ(store.CountLabels().retractions, 1);

  // Exports: CSV (header + 2 rows) and PT's layout (0 = first, -1 = equal).
  const std::string csv = BodyOf(Get("/api/export.csv", c));
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 3);
  const json pt = json::parse(BodyOf(Get("/api/export.json", c)));
  EXPECT_EQ(pt["label_human"], json({-1, 0}));
  EXPECT_EQ(pt["indices_2"].size(), 2u);

  // A closed session takes no labels and no undo.
  store.CloseSession(session, Now());
  EXPECT_EQ(StatusOf(Post("/api/undo", json{{"pair_id", p1}}.dump(), c)), 409);
  const int64_t p2 = p1 + 1;
  EXPECT_EQ(label(p2, "left"), 409);
  EXPECT_TRUE(json::parse(BodyOf(Get("/api/next", c)))["pairs"].empty());

  // The token never reaches the access log.
  StopServer();
  std::ifstream in(log_);
  const std::string logged((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(logged.find("/api/label"), std::string::npos);
  EXPECT_EQ(logged.find(kToken), std::string::npos);
  EXPECT_EQ(logged.find(c), std::string::npos);
}

// ≥ 50 hostile requests in four classes (W2 auth, W3 Host/Origin, W4 malformed submissions,
// W8 path traversal): each gets a 4xx, the store is unchanged, the server stays up.
TEST_F(ServerTest, HostileRequestsAreRefused) {
  Publish(6, /*clips=*/true);
  StartServer();
  const std::string c = Login();
  const json next = json::parse(BodyOf(Get("/api/next", c)));
  const int64_t p0 = next["pairs"][0]["pair_id"], p1 = next["pairs"][1]["pair_id"];
  ASSERT_EQ(StatusOf(Post("/api/label", json{{"pair_id", p0}, {"choice", "left"}}.dump(), c)),
            200);
  const std::string before = DumpHash();
  const std::string host = "Host: " + Host() + "\r\n";
  const std::string pid = std::to_string(p1);

  struct Case {
    std::string klass, name;
    std::function<std::string()> send;
  };
  std::vector<Case> cases;
  const auto add = [&](const std::string& k, const std::string& n, std::function<std::string()> f) {
    cases.push_back({k, n, std::move(f)});
  };

  // W2: every route without a login, with a wrong cookie, with the token in the wrong place.
  const std::vector<std::string> get_routes = {
      "/", "/app.js", "/app.css", "/api/next", "/api/progress", "/api/clip/" + pid + "/left",
      "/api/export.csv", "/api/export.json"};
  for (const auto& r : get_routes) {
    add("W2", "no cookie GET " + r, [=, this] { return Get(r); });
    add("W2", "wrong cookie GET " + r, [=, this] { return Get(r, RandomToken()); });
  }
  const std::string body = json{{"pair_id", p1}, {"choice", "left"}}.dump();
  for (const std::string& r : std::vector<std::string>{"/api/label", "/api/undo"}) {
    const std::string b = r == "/api/label" ? body : json{{"pair_id", p0}}.dump();
    add("W2", "no cookie POST " + r, [=, this] { return Post(r, b, ""); });
    add("W2", "wrong cookie POST " + r, [=, this] { return Post(r, b, RandomToken()); });
    add("W2", "token as cookie POST " + r, [=, this] { return Post(r, b, kToken); });
  }
  add("W2", "token as query", [=, this] { return Get(std::string("/api/next?token=") + kToken); });
  add("W2", "token in Authorization", [=, this] {
    return Get("/api/next", "", std::string("Authorization: token ") + kToken + "\r\n");
  });
  add("W2", "wrong token at login", [=, this] { return Get("/login?token=" + RandomToken()); });
  add("W2", "no token at login", [=, this] { return Get("/login"); });
  add("W2", "token twice at login", [=, this] {
    return Get(std::string("/login?token=") + kToken + "&token=" + kToken);
  });
  add("W2", "truncated token", [=, this] {
    return Get(std::string("/login?token=") + std::string(kToken).substr(0, 31));
  });

  // W3: Host allow-list (DNS rebinding) and Origin on POST.
  const auto with_host = [=, this](const std::string& h) {
    return Raw(port_, "GET /api/progress HTTP/1.1\r\n" + h + "Cookie: seer_session=" + c +
                          "\r\nConnection: close\r\n\r\n");
  };
  add("W3", "evil Host", [=] { return with_host("Host: evil.example\r\n"); });
  add("W3", "evil Host with port", [=, this] {
    return with_host("Host: evil.example:" + std::to_string(port_) + "\r\n");
  });
  add("W3", "wrong port", [=] { return with_host("Host: 127.0.0.1:1\r\n"); });
  add("W3", "no Host", [=] { return with_host(""); });
  add("W3", "two Hosts", [=] { return with_host(host + "Host: evil.example\r\n"); });
  add("W3", "localhost suffix", [=, this] {
    return with_host("Host: localhost.evil.example:" + std::to_string(port_) + "\r\n");
  });
  add("W3", "cross-origin POST", [=, this] {
    return Post("/api/label", body, c, "Origin: http://evil.example\r\n", /*origin=*/false);
  });
  add("W3", "POST without Origin", [=, this] {
    return Post("/api/label", body, c, "", /*origin=*/false);
  });
  add("W3", "null Origin", [=, this] {
    return Post("/api/label", body, c, "Origin: null\r\n", false);
  });
  add("W3", "Origin of another port", [=, this] {
    return Post("/api/label", body, c, "Origin: http://127.0.0.1:1\r\n", false);
  });
  add("W3", "https Origin", [=, this] {
    return Post("/api/label", body, c, "Origin: https://" + Host() + "\r\n", false);
  });
  add("W3", "form POST (text/plain)", [=, this] {
    return Post("/api/label", body, c, "Content-Type: text/plain\r\n", true, /*type=*/false);
  });
  add("W3", "urlencoded POST", [=, this] {
    return Post("/api/label", "pair_id=" + pid + "&choice=left", c,
                "Content-Type: application/x-www-form-urlencoded\r\n", true, false);
  });

  // W4: malformed submissions.
  const auto bad = [&](const std::string& n, const std::string& b) {
    add("W4", n, [=, this] { return Post("/api/label", b, c); });
  };
  bad("pair_id as string", R"({"pair_id": ")" + pid + R"(", "choice": "left"})");
  bad("pair_id as float", R"({"pair_id": )" + pid + R"(.5, "choice": "left"})");
  bad("pair_id as exponent", R"({"pair_id": 1e1, "choice": "left"})");
  bad("pair_id as bool", R"({"pair_id": true, "choice": "left"})");
  bad("pair_id null", R"({"pair_id": null, "choice": "left"})");
  bad("pair_id array", R"({"pair_id": [)" + pid + R"(], "choice": "left"})");
  bad("pair_id object", R"({"pair_id": {"id": )" + pid + R"(}, "choice": "left"})");
  bad("negative pair_id", R"({"pair_id": -1, "choice": "left"})");
  bad("zero pair_id", R"({"pair_id": 0, "choice": "left"})");
  bad("huge pair_id", R"({"pair_id": 18446744073709551615, "choice": "left"})");
  bad("beyond 2^64 pair_id", R"({"pair_id": 1844674407370955161500, "choice": "left"})");
  bad("unknown pair_id", R"({"pair_id": 999999, "choice": "left"})");
  bad("answered pair_id", json{{"pair_id", p0}, {"choice", "right"}}.dump());
  bad("choice upper case", R"({"pair_id": )" + pid + R"(, "choice": "LEFT"})");
  bad("choice empty", R"({"pair_id": )" + pid + R"(, "choice": ""})");
  bad("choice up", R"({"pair_id": )" + pid + R"(, "choice": "up"})");
  bad("choice trailing space", R"({"pair_id": )" + pid + R"(, "choice": "left "})");
  bad("choice number", R"({"pair_id": )" + pid + R"(, "choice": 0})");
  bad("choice null", R"({"pair_id": )" + pid + R"(, "choice": null})");
  bad("choice with NUL", "{\"pair_id\": " + pid + ", \"choice\": \"left\\u0000\"}");
  bad("labeller in body", R"({"pair_id": )" + pid + R"(, "choice": "left", "labeller": "x"})");
  bad("user_id in body", R"({"pair_id": )" + pid + R"(, "choice": "left", "user_id": 1})");
  bad("missing choice", R"({"pair_id": )" + pid + "}");
  bad("missing pair_id", R"({"choice": "left"})");
  bad("empty object", "{}");
  bad("empty body", "");
  bad("not JSON", "pair_id=" + pid + "&choice=left");
  bad("top-level array", "[" + pid + ", \"left\"]");
  bad("top-level string", "\"left\"");
  bad("duplicate key", R"({"pair_id": )" + pid + R"(, "choice": "equal", "choice": "left"})");
  bad("trailing garbage", R"({"pair_id": )" + pid + R"(, "choice": "left"} x)");
  bad("two objects", R"({"pair_id": )" + pid + R"(, "choice": "left"}{})");
  bad("comment", R"({"pair_id": )" + pid + R"(, /* c */ "choice": "left"})");
  bad("NaN", R"({"pair_id": NaN, "choice": "left"})");
  bad("single quotes", "{'pair_id': " + pid + ", 'choice': 'left'}");
  bad("invalid UTF-8", "{\"pair_id\": " + pid + ", \"choice\": \"le\xff\xfe\"}");
  bad("overlong UTF-8", "{\"pair_id\": " + pid + ", \"choice\": \"\xc0\xafleft\"}");
  bad("deep nesting", std::string(5000, '[') + std::string(5000, ']'));
  bad("nested value", R"({"pair_id": )" + pid + R"(, "choice": {"a": {"b": "left"}}})");
  add("W4", "10 MB body", [=, this] {
    return Post("/api/label", std::string(10 << 20, ' ') + body, c);
  });
  add("W4", "17 KiB body", [=, this] {
    return Post("/api/label", body + std::string(17 << 10, ' '), c);
  });
  add("W4", "chunked body", [=, this] {
    return Raw(port_, "POST /api/label HTTP/1.1\r\n" + host + "Cookie: seer_session=" + c +
                          "\r\nOrigin: " + Origin() +
                          "\r\nContent-Type: application/json\r\nTransfer-Encoding: chunked\r\n"
                          "Connection: close\r\n\r\n" +
                          "10\r\n" + body.substr(0, 16) + "\r\n0\r\n\r\n");
  });
  add("W4", "endless chunked body", [=, this] {
    std::string chunks;
    for (int i = 0; i < 2000; ++i) chunks += "400\r\n" + std::string(1024, 'x') + "\r\n";
    return Raw(port_, "POST /api/label HTTP/1.1\r\n" + host + "Cookie: seer_session=" + c +
                          "\r\nOrigin: " + Origin() +
                          "\r\nContent-Type: application/json\r\nTransfer-Encoding: chunked\r\n"
                          "\r\n" + chunks);
  });
  add("W4", "chunked and Content-Length", [=, this] {
    return Post("/api/label", body, c, "Transfer-Encoding: chunked\r\n");
  });
  add("W4", "two Content-Lengths", [=, this] {
    return Post("/api/label", body, c, "Content-Length: 3\r\n");
  });
  add("W4", "no Content-Length", [=, this] {
    return Raw(port_, "POST /api/label HTTP/1.1\r\n" + host + "Cookie: seer_session=" + c +
                          "\r\nOrigin: " + Origin() +
                          "\r\nContent-Type: application/json\r\nConnection: close\r\n\r\n" + body);
  });
  add("W4", "negative Content-Length", [=, this] {
    return Raw(port_, "POST /api/label HTTP/1.1\r\n" + host + "Cookie: seer_session=" + c +
                          "\r\nOrigin: " + Origin() +
                          "\r\nContent-Type: application/json\r\nContent-Length: -5\r\n"
                          "Connection: close\r\n\r\n" + body);
  });
  add("W4", "short body for its Content-Length", [=, this] {
    return Raw(port_, "POST /api/label HTTP/1.1\r\n" + host + "Cookie: seer_session=" + c +
                          "\r\nOrigin: " + Origin() +
                          "\r\nContent-Type: application/json\r\nContent-Length: 200\r\n"
                          "Connection: close\r\n\r\n" + body, 8000);
  });
  add("W4", "undo never labelled", [=, this] {
    return Post("/api/undo", json{{"pair_id", p1}}.dump(), c);
  });
  add("W4", "undo unknown pair", [=, this] {
    return Post("/api/undo", R"({"pair_id": 424242})", c);
  });
  add("W4", "undo with labeller", [=, this] {
    return Post("/api/undo", json{{"pair_id", p0}, {"labeller", "web-x"}}.dump(), c);
  });
  add("W4", "undo pair_id string", [=, this] {
    return Post("/api/undo", json{{"pair_id", std::to_string(p0)}}.dump(), c);
  });
  add("W4", "PUT label", [=, this] {
    return Raw(port_, "PUT /api/label HTTP/1.1\r\n" + host + "Cookie: seer_session=" + c +
                          "\r\nContent-Length: 0\r\nConnection: close\r\n\r\n");
  });
  add("W4", "DELETE label", [=, this] {
    return Raw(port_, "DELETE /api/label HTTP/1.1\r\n" + host + "Cookie: seer_session=" + c +
                          "\r\nConnection: close\r\n\r\n");
  });
  add("W4", "POST to a GET route", [=, this] { return Post("/api/next", body, c); });
  add("W4", "GET with a body", [=, this] {
    return Get("/api/next", c, "Content-Length: 5\r\n");
  });
  add("W4", "huge header", [=, this] {
    return Get("/api/next", c, "X-Junk: " + std::string(20000, 'a') + "\r\n");
  });
  add("W4", "huge URI", [=, this] { return Get("/api/next?" + std::string(20000, 'a'), c); });
  add("W4", "garbage request line", [=, this] {
    return Raw(port_, "\x16\x03\x01garbage\r\n\r\n");
  });

  // W8: media only by pair id; no path reaches the file system.
  for (const std::string& t : std::vector<std::string>{
           "/api/clip/../../etc/passwd", "/api/clip/%2e%2e%2f%2e%2e%2fetc%2fpasswd",
        "/api/clip/" + pid + "/..%2f..%2fetc%2fpasswd", "/api/clip/" + pid + "/left/../../x",
        "/..%2f..%2fetc/passwd", "/etc/passwd", "//etc/passwd", "/app.js/../../etc/passwd",
        "/api/clip/%2fetc%2fpasswd/left", "/api/clip/-1/left", "/api/clip/" + pid + "/up",
        "/api/clip/999999/left", "/api/clip/" + pid + "/left%00.png",
        "/api/clip/..\\..\\etc\\passwd", "/api/clip/" + pid + "/left/", "/labels.sqlite",
        "/api/../labels.sqlite", "/%2e%2e/labels.sqlite"}) {
    add("W8", "GET " + t, [=, this] { return Get(t, c); });
  }

  std::map<std::string, int> per_class;
  for (const auto& k : cases) {
    const std::string r = k.send();
    const int status = StatusOf(r);
    EXPECT_TRUE(status >= 400 && status < 500) << k.klass << " " << k.name << ": " << status
                                               << "\n" << r.substr(0, 300);
    if (k.klass == "W8") {
      EXPECT_EQ(status, 404) << k.name;
    }
    ++per_class[k.klass];
    // Still up after each.
    ASSERT_EQ(StatusOf(Get("/api/progress", c)), 200) << "down after " << k.name;
  }
  EXPECT_GE(cases.size(), 50u);
  std::printf("hostile requests: %zu (W2 %d, W3 %d, W4 %d, W8 %d), all 4xx\n", cases.size(),
              per_class["W2"], per_class["W3"], per_class["W4"], per_class["W8"]);
  for (const char* k : {"W2", "W3", "W4", "W8"}) EXPECT_GE(per_class[k], 3) << k;
  EXPECT_EQ(DumpHash(), before);
  // Same-origin POST with a login still works afterwards (W3's positive case).
  EXPECT_EQ(StatusOf(Post("/api/label", body, c)), 200);
}

TEST_F(ServerTest, RateLimitAnswers429) {
  Publish(2);
  StartServer(/*rate=*/0.01, /*burst=*/5);
  // The login takes a token out of the bucket of 5 too (plus the readiness probe).
  int ok = 0, limited = 0;
  for (int i = 0; i < 12; ++i) {
    const int s = StatusOf(Get("/api/progress"));
    if (s == 429) ++limited;
    else ++ok;
  }
  EXPECT_LE(ok, 5);
  EXPECT_GE(limited, 7);
}

// The connection limit and the whole-request deadline (ecosystem.md §3.3): 4 workers and 1
// place in the queue, taken by 5 connections that each trickle their headers a byte every
// 50 ms. A sixth is answered 503 at once. Each trickler is cut off about read_timeout_s (1 s)
// after a worker took it (the queued one ≈ 1 s later), long before its 10 s of headers end (a
// per-recv timeout would never fire). Then the server answers as before.
TEST_F(ServerTest, ConnectionLimitAndSlowClientsAreCutOff) {
  StartServer(1e6, 1e6, /*max_connections=*/4, /*max_queued=*/1);
  constexpr int kSlow = 5;
  std::vector<double> held(kSlow, -1);
  std::vector<std::thread> slow;
  for (int i = 0; i < kSlow; ++i) {
    slow.emplace_back([this, i, &held] {
      const int fd = Connect(port_);
      if (fd < 0) return;
      const auto t0 = std::chrono::steady_clock::now();
      const std::string request = "GET /api/progress HTTP/1.1\r\nHost: " + Host() +
                                  "\r\nX-Slow: " + std::string(200, 'a') + "\r\n\r\n";
      for (char byte : request) {
        if (send(fd, &byte, 1, MSG_NOSIGNAL) != 1) break;
        pollfd p{fd, POLLIN, 0};
        if (poll(&p, 1, 50) > 0) break;  // the server answered or closed
      }
      held[i] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      close(fd);
    });
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const std::string busy = Raw(port_, "GET /login HTTP/1.1\r\nHost: " + Host() +
                                          "\r\nConnection: close\r\n\r\n");
  EXPECT_EQ(StatusOf(busy), 503) << busy;
  EXPECT_EQ(HeaderOf(busy, "Retry-After"), "1");
  for (auto& t : slow) t.join();
  for (double h : held) {
    EXPECT_GE(h, 0.8);  // held to the deadline...
    EXPECT_LT(h, 5.0);  // ...and not to the end of its headers (≥ 10 s)
  }
  Login();  // the slots are free again: the server answers as before
}

// The publisher side as the trainer will drive it: publish, wait until every pair is answered
// (or a timeout), close, read the labels; a scripted stand-in answers through HTTP by a rule
// that knows each pair's hidden quality, seeing only the screen order.
TEST_F(ServerTest, StandInLabellerThroughHttp) {
  StartServer();
  std::map<int64_t, std::pair<int, int>> quality;  // pair id → (segment 1, segment 2)
  int64_t session = 0;
  {
    LabelStore store = LabelStore::Open(path_);
    std::vector<PairSpec> pairs;
    for (int i = 0; i < 20; ++i) {
      PairSpec p;
      p.first = {i, 0, 3};
      p.second = {100 + i, 0, 3};
      p.swapped = (i * 7) % 3 == 0;
      pairs.push_back(p);
    }
    session = store.PublishSession(500, pairs, Now());
    for (const auto& p : store.SessionPairs(session)) {
      quality[p.id] = {static_cast<int>(p.position % 3), static_cast<int>((p.position * 2) % 3)};
    }
  }
  const std::string c = Login();
  std::thread stand_in([&] {
    LabelStore view = LabelStore::Open(path_);
    for (;;) {
      const json next = json::parse(BodyOf(Get("/api/next", c)));
      if (next["pairs"].empty()) break;
      const int64_t id = next["pairs"][0]["pair_id"];
      const bool swapped = view.Pair(id)->spec.swapped;  // the rule's knowledge of the screen
      auto [q1, q2] = quality[id];
      const int left = swapped ? q2 : q1, right = swapped ? q1 : q2;
      const std::string choice = left > right ? "left" : left < right ? "right" : "equal";
      ASSERT_EQ(StatusOf(Post("/api/label", json{{"pair_id", id}, {"choice", choice}}.dump(), c)),
                200);
    }
  });
  // The publisher waits for the session to be answered, then closes it.
  LabelStore store = LabelStore::Open(path_);
  const CollectedSession got = CollectSession(store, session, /*timeout_s=*/60, nullptr, 0.02);
  stand_in.join();
  EXPECT_FALSE(got.timed_out);
  EXPECT_EQ(got.withdrawn, 0);
  const auto& labels = got.labels;
  ASSERT_EQ(labels.size(), 20u);
  for (const auto& l : labels) {
    auto [q1, q2] = quality[l.pair_id];
    const Preference want = q1 > q2 ? Preference::kFirst
                            : q1 < q2 ? Preference::kSecond
                                      : Preference::kEqual;
    EXPECT_EQ(l.preference, want) << "pair " << l.pair_id;
  }
}

// pref.human_timeout: a session not fully answered in time is closed; its unanswered pairs are
// withdrawn, the answered ones kept, and a late answer gets 409.
TEST_F(ServerTest, TimeoutWithdrawsUnansweredPairs) {
  const int64_t session = Publish(5);
  StartServer();
  const std::string c = Login();
  const json next = json::parse(BodyOf(Get("/api/next", c)));
  const int64_t p0 = next["pairs"][0]["pair_id"], p1 = next["pairs"][1]["pair_id"];
  ASSERT_EQ(StatusOf(Post("/api/label", json{{"pair_id", p0}, {"choice", "skip"}}.dump(), c)),
            200);
  LabelStore store = LabelStore::Open(path_);
  const CollectedSession got = CollectSession(store, session, /*timeout_s=*/0.3, nullptr, 0.05);
  EXPECT_TRUE(got.timed_out);
  ASSERT_EQ(got.labels.size(), 1u);
  EXPECT_EQ(got.labels[0].preference, Preference::kSkip);
  EXPECT_EQ(got.asked, 5);
  EXPECT_EQ(got.withdrawn, 4);
  EXPECT_EQ(StatusOf(Post("/api/label", json{{"pair_id", p1}, {"choice", "left"}}.dump(), c)),
            409);
  EXPECT_TRUE(json::parse(BodyOf(Get("/api/next", c)))["pairs"].empty());
}

// W5: 8 clients × 1000 labels over keep-alive connections, each also replaying every 50th label
// (a double click): exactly one label per pair, every acknowledged label stored, replays 409.
TEST_F(ServerTest, LoadEightClientsThousandLabelsEach) {
  constexpr int kClients = 8;
  const int kEach = std::getenv("SEER_LOAD_EACH") ? std::atoi(std::getenv("SEER_LOAD_EACH")) : 1000;
  Publish(kClients * kEach);
  StartServer();
  std::vector<std::string> cookies;
  for (int i = 0; i < kClients; ++i) cookies.push_back(Login());
  std::vector<std::vector<int64_t>> acked(kClients);
  std::atomic<int> errors{0}, replays_409{0};
  std::vector<std::thread> threads;
  for (int i = 0; i < kClients; ++i) {
    threads.emplace_back([&, i] {
      httplib::Client cli("127.0.0.1", port_);
      cli.set_keep_alive(true);
      cli.set_tcp_nodelay(true);
      const httplib::Headers h = {{"Cookie", "seer_session=" + cookies[i]},
                                  {"Origin", Origin()}};
      const char* choices[] = {"left", "right", "equal", "skip"};
      while (static_cast<int>(acked[i].size()) < kEach) {
        auto r = cli.Get("/api/next", h);
        if (!r || r->status != 200) {
          ++errors;
          return;
        }
        const json next = json::parse(r->body);
        if (next["pairs"].empty()) {  // the rest are held by other clients right now
          std::this_thread::sleep_for(std::chrono::milliseconds(2));
          continue;
        }
        const int64_t id = next["pairs"][0]["pair_id"];
        const std::string b =
            json{{"pair_id", id}, {"choice", choices[(id + i) % 4]}}.dump();
        auto p = cli.Post("/api/label", h, b, "application/json");
        if (!p) {
          ++errors;
          return;
        }
        if (p->status != 200) continue;  // e.g. the pair's lease moved on; ask again
        acked[i].push_back(id);
        // Every 50th acknowledged label is sent once more, as a double click would: 409.
        if (acked[i].size() % 50 == 0) {
          auto again = cli.Post("/api/label", h, b, "application/json");
          if (again && again->status == 409) ++replays_409;
        }
      }
    });
  }
  for (auto& t : threads) t.join();
  EXPECT_EQ(errors.load(), 0);
  EXPECT_EQ(replays_409.load(), kClients * (kEach / 50));
  LabelStore store = LabelStore::Open(path_);
  const auto rows = store.AllLabels();
  ASSERT_EQ(rows.size(), static_cast<size_t>(kClients * kEach));
  std::set<std::pair<int64_t, std::string>> stored, expected;
  std::set<int64_t> pair_ids;
  for (const auto& r : rows) {
    stored.insert({r.pair.id, r.label.labeller});
    pair_ids.insert(r.pair.id);
  }
  EXPECT_EQ(pair_ids.size(), rows.size());  // none duplicated
  std::map<int64_t, std::string> stored_by;  // pair id → labeller
  for (const auto& r : rows) stored_by[r.pair.id] = r.label.labeller;
  std::map<std::string, std::string> labeller_of;  // cookie → labeller, from the stored rows
  for (int i = 0; i < kClients; ++i) {
    ASSERT_EQ(acked[i].size(), static_cast<size_t>(kEach));
    for (int64_t id : acked[i]) {
      // Every acknowledged label is stored, under one labeller per client.
      auto it = stored_by.find(id);
      ASSERT_NE(it, stored_by.end());
      auto [pos, fresh] = labeller_of.emplace(cookies[i], it->second);
      EXPECT_EQ(pos->second, it->second);
    }
  }
  std::set<std::string> labellers;
  for (auto& [k, v] : labeller_of) labellers.insert(v);
  EXPECT_EQ(labellers.size(), static_cast<size_t>(kClients));
}

// W7 / crashes: the server process is killed with SIGKILL at 20 random moments while a client
// labels as fast as it can; after each restart every acknowledged label is in the store.
TEST_F(ServerTest, KillNineKeepsEveryAcknowledgedLabel) {
  Publish(3000);
  std::mt19937 rng(7);
  std::set<int64_t> acked;
  for (int round = 0; round < 20; ++round) {
    // Start `label serve` in a child process; its first lines hold the URL (port and token).
    int out[2];
    ASSERT_EQ(pipe(out), 0);
    const pid_t pid = fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      dup2(out[1], 1);
      close(out[0]);
      execl(SEER_LABEL_FIXTURE, SEER_LABEL_FIXTURE, "label", "serve", dir_.c_str(), "--port",
            "0", "--rate", "100000", static_cast<char*>(nullptr));
      _exit(127);
    }
    close(out[1]);
    std::string text;
    std::smatch m;
    const std::regex url(R"(http://127\.0\.0\.1:(\d+)/login\?token=([0-9a-f]{32}))");
    char buf[256];
    while (!std::regex_search(text, m, url)) {
      const ssize_t n = read(out[0], buf, sizeof(buf));
      ASSERT_GT(n, 0) << "no URL from the server: " << text;
      text.append(buf, static_cast<size_t>(n));
    }
    const int port = std::stoi(m[1].str());
    const std::string token = m[2].str();
    // Label until the kill; only 2xx answers count as given.
    std::atomic<bool> stop{false};
    std::thread client([&] {
      httplib::Client cli("127.0.0.1", port);
      cli.set_keep_alive(true);
      cli.set_connection_timeout(1, 0);
      cli.set_read_timeout(1, 0);
      auto login = cli.Get(("/login?token=" + token).c_str());
      if (!login || login->status != 303) return;
      const std::string set = login->get_header_value("Set-Cookie");
      const httplib::Headers h = {{"Cookie", set.substr(0, set.find(';'))},
                                  {"Origin", "http://127.0.0.1:" + std::to_string(port)}};
      while (!stop) {
        auto r = cli.Get("/api/next", h);
        if (!r || r->status != 200) return;
        const json next = json::parse(r->body);
        if (next["pairs"].empty()) return;
        const int64_t id = next["pairs"][0]["pair_id"];
        auto p = cli.Post("/api/label", h, json{{"pair_id", id}, {"choice", "left"}}.dump(),
                          "application/json");
        if (!p) return;
        if (p->status == 200) acked.insert(id);
      }
    });
    std::this_thread::sleep_for(std::chrono::milliseconds(100 + rng() % 300));
    kill(pid, SIGKILL);
    int status = 0;
    waitpid(pid, &status, 0);
    stop = true;
    client.join();
    close(out[0]);
    EXPECT_TRUE(WIFSIGNALED(status));
  }
  LabelStore store = LabelStore::Open(path_);
  std::set<int64_t> stored;
  for (const auto& r : store.AllLabels()) stored.insert(r.pair.id);
  EXPECT_GT(acked.size(), 20u);
  for (int64_t id : acked) {
    EXPECT_TRUE(stored.count(id)) << "acknowledged label of pair " << id << " lost";
  }
  std::printf("kill -9: %zu acknowledged labels over 20 kills, %zu stored, none lost\n",
              acked.size(), stored.size());
}

}  // namespace
}  // namespace seer
