// bench: the paper's random-terrain experiment (§IV-A). Every run is a child process, so a
// run that crashes or overruns its time limit is recorded as such and the benchmark goes
// on; Ctrl-C writes what has finished.
#include "cli/args.h"
#include "cli/bench_report.h"
#include "cli/commands.h"
#include "io/files.h"
#include "plan/planner.h"

#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <poll.h>
#include <sstream>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

namespace hexplan::cli {

namespace {

volatile std::sig_atomic_t g_interrupted = 0;
void on_interrupt(int) { g_interrupted = 1; }

std::vector<std::string> split(const std::string& s) { return split_list(s); }

struct Job {
  int density, map_index;
  std::uint64_t map_seed;
  std::string method;
};

struct Child {
  std::size_t job;
  int fd;
  std::chrono::steady_clock::time_point start;
  std::string output;
};

// Runs one job in this (child) process and writes its row as JSON to fd.
[[noreturn]] void run_child(const Job& job, const PlanRequest& base, int fd) {
  PlanRequest rq = base;
  rq.method = *method_from_name(job.method);
  rq.seed = job.map_seed;
  rq.map.name = "random-" + std::to_string(job.density) + "-" + std::to_string(job.map_index);
  rq.map.random = RandomField{job.density, job.map_seed};
  const Plan plan = make_plan(rq);
  BenchRow r;
  r.density = job.density;
  r.map_index = job.map_index;
  r.map_seed = job.map_seed;
  r.method = job.method;
  r.status = status_name(plan.result.status);
  r.reason = plan.result.reason;
  if (plan.result.stop == StopReason::TimeLimit) r.status = "timeout";
  r.reached_goal = plan.result.reached_goal;
  r.advance = plan.result.advance;
  r.steps = plan.result.steps;
  r.avg_step_length = plan.result.avg_step_length;
  r.mean_margin = plan.result.mean_margin;
  r.planning_time_s = plan.result.planning_time_s;
  r.time_per_step_ms = plan.result.time_per_step_ms;
  r.nodes = plan.result.nodes;
  r.rollouts = plan.result.rollouts;
  const std::string text = row_to_json(r).dump();
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n <= 0) _exit(3);
    done += static_cast<std::size_t>(n);
  }
  _exit(0);
}

BenchRow failed_row(const Job& job, const std::string& status, const std::string& reason) {
  BenchRow r;
  r.density = job.density;
  r.map_index = job.map_index;
  r.map_seed = job.map_seed;
  r.method = job.method;
  r.status = status;
  r.reason = reason;
  return r;
}

std::string format_duration(double s) {
  char buf[32];
  if (s < 60) std::snprintf(buf, sizeof buf, "%.1f s", s);
  else std::snprintf(buf, sizeof buf, "%dm%02ds", static_cast<int>(s) / 60, static_cast<int>(s) % 60);
  return buf;
}

}  // namespace

int bench_command(const Argv& argv) {
  const Args args(argv, {"densities", "maps", "seed", "methods", "jobs", "preset", "set", "broken", "out", "run-time-limit"},
                  {"no-figures"});
  if (!args.positionals().empty()) throw io::InputError(args.positionals()[0], "unexpected argument");
  std::vector<int> densities;
  for (const std::string& d : split(args.get("densities", "300,350,400"))) {
    char* end = nullptr;
    const long v = std::strtol(d.c_str(), &end, 10);
    if (*end != '\0' || v < 0 || v > io::kMaxRandomCount)
      throw io::InputError("--densities", "expects foothold counts 0-" + std::to_string(io::kMaxRandomCount) +
                                              " separated by commas, got \"" + d + "\"");
    densities.push_back(static_cast<int>(v));
  }
  if (densities.empty()) throw io::InputError("--densities", "names no density");
  const int maps = static_cast<int>(args.get_int("maps", 20, 1, 999));
  const std::uint64_t seed = args.get_seed("seed", 1);
  if (seed > 9000000000000ULL) throw io::InputError("--seed", "must be at most 9e12 (map seeds are seed * 1e6 + ...)");
  std::vector<std::string> methods = split(args.get("methods", "tripod,wave,free-gait,fast-mcts-random,fast-mcts-expert,sliding-mcts"));
  for (const std::string& m : methods)
    if (!method_from_name(m)) throw io::InputError("--methods", "unknown method \"" + m + "\" (see `hexplan methods`)");
  if (methods.empty()) throw io::InputError("--methods", "names no method");
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  const int jobs = static_cast<int>(args.get_int("jobs", cores, 1, 64));
  const std::string limit_text = args.get("run-time-limit", "600");
  char* end = nullptr;
  const double run_limit = std::strtod(limit_text.c_str(), &end);
  if (*end != '\0' || !(run_limit >= 0.001 && run_limit <= 86400))
    throw io::InputError("--run-time-limit", "must be a number of seconds in [0.001, 86400]");
  PlanRequest base;
  base.robot = io::load_robot("elspider");
  base.broken = io::broken_from_text(args.get("broken"));
  // The paper's experiment by default, so its figures stay reproducible (docs/model.md §9).
  base.params = io::preset_from_text(args.get("preset", "paper"));
  apply_sets(base.params, args.all("set"));
  if (base.params.time_limit_s == 0 || base.params.time_limit_s > run_limit) base.params.time_limit_s = run_limit;
  const std::filesystem::path out = args.get("out", "out");
  std::filesystem::create_directories(out);

  std::vector<Job> queue;
  for (int d : densities)
    for (int i = 0; i < maps; ++i)
      for (const std::string& m : methods) queue.push_back({d, i, bench_map_seed(seed, d, i), m});

  struct sigaction sa {};
  sa.sa_handler = on_interrupt;
  sigemptyset(&sa.sa_mask);
  struct sigaction old_int {}, old_term {};
  sigaction(SIGINT, &sa, &old_int);
  sigaction(SIGTERM, &sa, &old_term);
  g_interrupted = 0;

  const auto t0 = std::chrono::steady_clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  std::vector<BenchRow> rows(queue.size());
  std::vector<bool> done(queue.size(), false);
  std::map<pid_t, Child> children;
  std::size_t next = 0, finished = 0;
  double last_report = -1;
  const double hard_limit = run_limit + 5.0;  // the planner stops itself at run_limit
  while ((next < queue.size() || !children.empty()) && !g_interrupted) {
    while (next < queue.size() && static_cast<int>(children.size()) < jobs) {
      int fds[2];
      if (::pipe(fds) != 0) throw std::runtime_error("pipe failed");
      std::fflush(nullptr);
      const pid_t pid = ::fork();
      if (pid < 0) throw std::runtime_error("fork failed");
      if (pid == 0) {
        ::close(fds[0]);
        std::signal(SIGINT, SIG_DFL);
        std::signal(SIGTERM, SIG_DFL);
        run_child(queue[next], base, fds[1]);
      }
      ::close(fds[1]);
      children[pid] = {next, fds[0], std::chrono::steady_clock::now(), {}};
      ++next;
    }
    std::vector<pollfd> pfds;
    for (const auto& [pid, c] : children) pfds.push_back({c.fd, POLLIN, 0});
    ::poll(pfds.data(), pfds.size(), 100);
    for (auto it = children.begin(); it != children.end();) {
      Child& c = it->second;
      char buf[4096];
      bool eof = false;
      pollfd one{c.fd, POLLIN, 0};
      while (::poll(&one, 1, 0) > 0) {
        const ssize_t n = ::read(c.fd, buf, sizeof buf);
        if (n <= 0) {
          eof = true;
          break;
        }
        c.output.append(buf, static_cast<std::size_t>(n));
      }
      const double age = std::chrono::duration<double>(std::chrono::steady_clock::now() - c.start).count();
      if (!eof && age > hard_limit) {
        ::kill(it->first, SIGKILL);
        ::waitpid(it->first, nullptr, 0);
        ::close(c.fd);
        rows[c.job] = failed_row(queue[c.job], "timeout", "killed after " + format_duration(hard_limit));
        done[c.job] = true;
        ++finished;
        it = children.erase(it);
        continue;
      }
      if (!eof) {
        ++it;
        continue;
      }
      int status = 0;
      ::waitpid(it->first, &status, 0);
      ::close(c.fd);
      const Job& job = queue[c.job];
      if (WIFEXITED(status) && WEXITSTATUS(status) == 0) {
        try {
          rows[c.job] = row_from_json(io::json::parse(c.output));
        } catch (const io::json::exception&) {
          rows[c.job] = failed_row(job, "crashed", "the run's result could not be read");
        }
      } else if (WIFSIGNALED(status)) {
        rows[c.job] = failed_row(job, "crashed", std::string("killed by signal ") + std::to_string(WTERMSIG(status)) +
                                                     " (" + strsignal(WTERMSIG(status)) + ")");
      } else {
        rows[c.job] = failed_row(job, "crashed", "exited with code " + std::to_string(WEXITSTATUS(status)));
      }
      done[c.job] = true;
      ++finished;
      it = children.erase(it);
    }
    if (elapsed() - last_report >= 0.5 || finished == queue.size()) {
      last_report = elapsed();
      const double left = finished > 0 ? elapsed() / finished * (queue.size() - finished) : 0.0;
      std::fprintf(stderr, "\rbench: %zu/%zu runs, %s elapsed, ~%s left   ", finished, queue.size(),
                   format_duration(elapsed()).c_str(), format_duration(left).c_str());
    }
  }
  for (auto& [pid, c] : children) {  // interrupted: the unfinished runs are dropped
    ::kill(pid, SIGKILL);
    ::waitpid(pid, nullptr, 0);
    ::close(c.fd);
  }
  sigaction(SIGINT, &old_int, nullptr);
  sigaction(SIGTERM, &old_term, nullptr);
  std::fprintf(stderr, "\n");

  std::vector<BenchRow> kept;
  for (std::size_t k = 0; k < rows.size(); ++k)
    if (done[k]) kept.push_back(rows[k]);
  io::json config = {{"densities", densities}, {"maps", maps}, {"seed", seed}, {"methods", methods},
                     {"jobs", jobs}, {"params", io::params_to_json(base.params)},
                     {"broken_legs", io::broken_to_json(base.broken)}, {"runs", kept.size()},
                     {"planned_runs", queue.size()}, {"interrupted", g_interrupted != 0},
                     {"wall_time_s", elapsed()}};
  const std::vector<BenchCell> cells = aggregate(kept, densities, methods);
  io::write_file_atomic(out / "runs.csv", runs_csv(kept));
  io::write_file_atomic(out / "summary.json", summary_json(cells, config).dump(1) + "\n");
  io::write_file_atomic(out / "summary.md", summary_md(cells, config));
  std::vector<std::string> figures;
  if (!args.has("no-figures") && !kept.empty()) figures = write_figures(out, kept, cells, densities, methods);
  std::fprintf(stderr, "bench: %zu of %zu runs in %s; wrote %s/runs.csv, summary.json, summary.md",
               kept.size(), queue.size(), format_duration(elapsed()).c_str(), out.string().c_str());
  for (const std::string& f : figures) std::fprintf(stderr, ", %s", f.c_str());
  std::fprintf(stderr, "%s\n", g_interrupted ? " (interrupted: unfinished runs left out)" : "");
  return g_interrupted ? 130 : 0;
}

}  // namespace hexplan::cli
