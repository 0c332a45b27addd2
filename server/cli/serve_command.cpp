// `hexplan serve [--host 127.0.0.1] [--port 8080] [--maps-dir DIR]`: serves until SIGINT or
// SIGTERM, then stops within 2 s (streams end, runs are cancelled).
#include "cli/args.h"
#include "cli/commands.h"
#include "http/memory.h"
#include "http/server.h"

#include <pthread.h>
#include <signal.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <thread>

namespace hexplan::cli {

std::filesystem::path default_maps_dir() {
  if (const char* xdg = std::getenv("XDG_DATA_HOME"); xdg && *xdg) return std::filesystem::path(xdg) / "hexplan" / "maps";
  if (const char* home = std::getenv("HOME"); home && *home)
    return std::filesystem::path(home) / ".local" / "share" / "hexplan" / "maps";
  return std::filesystem::current_path() / "hexplan-maps";
}

std::string serve_details() {
  return "  --maps-dir: the folder of the user's saved maps (and their runs, in .runs/). Default: $XDG_DATA_HOME/hexplan/maps,\n"
         "  else $HOME/.local/share/hexplan/maps, else ./hexplan-maps; here: " +
         default_maps_dir().string() + "\n";
}

int serve_command(const Argv& argv) {
  // Before any thread starts: few malloc arenas and large blocks mapped on their own, so
  // the memory of big reads and ended runs goes back to the system (http/memory.h).
  http::configure_allocator();
  const Args args(argv, {"host", "port", "maps-dir"});
  if (!args.positionals().empty()) throw io::InputError(args.positionals()[0], "unexpected argument");
  http::ServerConfig config;
  config.host = args.get("host", "127.0.0.1");
  if (config.host.empty() || config.host.size() > 255) throw io::InputError("--host", "must be an address to listen on");
  config.port = static_cast<int>(args.get_int("port", 8080, 0, 65535));
  config.maps_dir = args.has("maps-dir") ? std::filesystem::path(args.get("maps-dir")) : default_maps_dir();

  // Signals go to one thread that stops the server; every other thread blocks them.
  sigset_t stop_signals;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGINT);
  sigaddset(&stop_signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);
  std::signal(SIGPIPE, SIG_IGN);

  http::Server server(config);
  try {
    server.bind();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hexplan serve: %s\n", e.what());
    return 1;
  }
  std::atomic<bool> done{false};
  std::thread stopper;  // runs server.stop(), joined once run() has returned
  std::thread signals([&] {
    const timespec tick{0, 100 * 1000 * 1000};
    while (!done) {
      const int sig = sigtimedwait(&stop_signals, nullptr, &tick);
      if (sig == SIGINT || sig == SIGTERM) {
        std::fprintf(stderr, "hexplan serve: stopping (%s)\n", sig == SIGINT ? "SIGINT" : "SIGTERM");
        // The stop is bounded whatever clients and runs do: what has not ended after
        // 1.5 s (a map still being built, an iteration still going, a handler stuck in
        // one) is abandoned. Nothing is lost: saved maps and plans are written atomically.
        stopper = std::thread([&server] { server.stop(); });
        for (int i = 0; i < 30 && !done; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(50));
        if (!done) {
          std::fprintf(stderr, "hexplan serve: stopped (abandoning work still in progress)\n");
          std::fflush(nullptr);
          std::_Exit(0);
        }
        return;
      }
    }
  });
  // The line ./run and the README promise once the server listens.
  std::printf("hexplan serve: ready at %s  (user maps: %s; Ctrl-C stops)\n", server.url().c_str(), config.maps_dir.c_str());
  std::fflush(stdout);
  server.run();
  done = true;
  signals.join();
  if (stopper.joinable()) stopper.join();
  server.stop();
  std::fprintf(stderr, "hexplan serve: stopped\n");
  return 0;
}

}  // namespace hexplan::cli
