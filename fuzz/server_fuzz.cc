// Fuzz target: the label server's request handling (human/server): request lines, routes,
// headers, cookies, query strings and JSON bodies, through httplib's parser and every check and
// handler of LabelServer, served from memory (LabelServer::HandleRaw). The store holds an open
// session of 8 pairs with frames; a login is made once, and every "@COOKIE@" in the input
// becomes its cookie, so that inputs reach the handlers behind the login. The rate limit is
// set out of the way. Every 400 inputs the session is closed and another published, so the
// label and undo paths keep finding unlabelled pairs.
#include <unistd.h>

#include <filesystem>
#include <memory>
#include <string>

#include "fuzz/fuzz_util.h"
#include "seer/human/clip.h"
#include "seer/human/label_store.h"
#include "seer/human/server.h"

namespace {

constexpr const char* kToken = "0123456789abcdef0123456789abcdef";

seer::Clip SmallClip(int frames, int shade) {
  std::vector<seer::Image> v;
  for (int k = 0; k < frames; ++k) {
    seer::Image im(8, 8);
    for (auto& b : im.rgb) b = static_cast<uint8_t>(shade + 10 * k);
    v.push_back(im);
  }
  return seer::MakeClip(v);
}

struct Fixture {
  std::string dir;
  std::unique_ptr<seer::LabelStore> store;
  std::unique_ptr<seer::LabelServer> server;
  std::string cookie;
  int64_t inputs = 0;

  Fixture() {
    const std::string base = std::filesystem::is_directory("/dev/shm") ? "/dev/shm" : "/tmp";
    dir = base + "/seer_fuzz_server_" + std::to_string(getpid());
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    store = std::make_unique<seer::LabelStore>(seer::LabelStore::Open(dir + "/labels.sqlite"));
    Publish();
    seer::LabelServerOptions o;
    o.store_path = dir + "/labels.sqlite";
    o.token = kToken;
    o.rate_per_s = 1e12;
    o.rate_burst = 1e12;
    server = std::make_unique<seer::LabelServer>(o);
    const std::string reply = server->HandleRaw(std::string("GET /login?token=") + kToken +
                                                " HTTP/1.1\r\nHost: 127.0.0.1:0\r\n\r\n");
    const size_t at = reply.find("seer_session=");
    if (at != std::string::npos) cookie = reply.substr(at + 13, 32);
  }
  ~Fixture() { std::filesystem::remove_all(dir); }

  void Publish() {
    if (auto open = store->OpenSession()) store->CloseSession(*open, 1.0);
    std::vector<seer::PairSpec> pairs;
    const int64_t base = static_cast<int64_t>(store->Sessions().size()) * 100;
    for (int i = 0; i < 8; ++i) {
      seer::PairSpec p;
      p.first = {base + 2 * i, 0, 3};
      p.second = {base + 2 * i + 1, 0, 3};
      p.swapped = i % 2 == 1;
      p.model_p = 0.25 + 0.05 * i;
      p.first_clip = SmallClip(3, 20 * i);
      p.second_clip = SmallClip(3, 200 - 20 * i);
      pairs.push_back(std::move(p));
    }
    store->PublishSession(static_cast<int64_t>(store->Sessions().size()), pairs, 1.0);
  }
};

Fixture& Get() {
  static Fixture f;
  return f;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  Fixture& f = Get();
  std::string request(reinterpret_cast<const char*>(data), size);
  for (size_t at = request.find("@COOKIE@"); at != std::string::npos;
       at = request.find("@COOKIE@", at)) {
    request.replace(at, 8, f.cookie);
    at += f.cookie.size();
  }
  seer::fuzz::Clean([&] { (void)f.server->HandleRaw(request); });
  if (++f.inputs % 400 == 0) f.Publish();
  return 0;
}
