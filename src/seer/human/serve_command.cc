#include "seer/human/serve_command.h"

#include <pthread.h>
#include <signal.h>

#include <cstdio>
#include <filesystem>
#include <thread>

#include "seer/core/error.h"

namespace seer {

std::string LabelStorePath(const std::string& run_dir) {
  return (std::filesystem::path(run_dir) / "labels.sqlite").string();
}

int LabelServeCommand(const std::string& run_dir, LabelServerOptions options) {
  std::error_code ec;
  if (!std::filesystem::is_directory(run_dir, ec)) {
    throw Error("seer label serve: run directory '" + run_dir + "' does not exist");
  }
  if (options.store_path.empty()) options.store_path = LabelStorePath(run_dir);
  if (options.access_log.empty()) {
    options.access_log = (std::filesystem::path(run_dir) / "label_access.log").string();
  }
  if (!IsLoopbackHost(options.host)) {
    std::fprintf(stderr,
                 "WARNING: serving on %s, not loopback: anyone who can reach this address and "
                 "learns the URL can label. Prefer the default 127.0.0.1 and an SSH tunnel "
                 "(ssh -L 8000:localhost:8000 HOST). Add the name you browse to with "
                 "--allow-host.\n",
                 options.host.c_str());
  }
  // SIGINT / SIGTERM go to one waiting thread (blocked everywhere else, including the server's
  // workers, which inherit this mask), which stops the server.
  sigset_t stop_signals;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGINT);
  sigaddset(&stop_signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);

  LabelServer server(options);
  server.Bind();
  std::printf("seer label serve: %s\nOpen this URL once in your browser (it holds the login "
              "token; it is not shown again):\n  %s\n",
              options.store_path.c_str(), server.LoginUrl().c_str());
  std::fflush(stdout);

  std::thread waiter([&] {
    int sig = 0;
    sigwait(&stop_signals, &sig);
    server.Stop();
  });
  server.Serve();
  // Serve returned (stopped, or the listening socket failed): release the waiter.
  pthread_kill(waiter.native_handle(), SIGTERM);
  waiter.join();
  std::printf("seer label serve: stopped\n");
  return 0;
}

}  // namespace seer
