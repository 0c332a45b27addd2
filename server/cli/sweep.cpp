// hexplan sweep: the runs of a spec (cli/sweep_spec.h), each in a child process, recorded one
// line per run in DIR/records.jsonl as it ends, then the outputs written from the records.
#include "cli/sweep.h"

#include "cli/args.h"
#include "cli/commands.h"
#include "cli/provenance.h"
#include "cli/sweep_mpi.h"
#include "cli/sweep_records.h"
#include "io/files.h"
#include "plan/validate.h"

#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <fcntl.h>
#include <map>
#include <poll.h>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

namespace hexplan::cli {

namespace {

using Clock = std::chrono::steady_clock;
using io::InputError;
using io::json;

volatile std::sig_atomic_t g_interrupted = 0;
void on_interrupt(int) { g_interrupted = 1; }

// What a child needs to run any run of the spec: the robot, and the maps that are files or
// built-in names, read once before the children fork (families and random fields are drawn
// in the child: a few milliseconds each, and a study may have thousands of them).
struct RunContext {
  const SweepSpec* spec = nullptr;
  RobotGeometry robot;
  std::map<std::string, MapSpec> preloaded;  // by map key
  double hard_limit_s = 0;                   // a child still running after this is killed
  std::filesystem::path out;                 // the sweep folder (saved plans go to out/plans)
};

RunContext make_context(const SweepSpec& spec, const std::filesystem::path& out) {
  RunContext c;
  c.spec = &spec;
  c.out = out;
  c.robot = io::load_robot(spec.robot);
  for (const SweepMap& m : spec.maps)
    if (m.kind == SweepMap::Kind::Named || m.kind == SweepMap::Kind::File) c.preloaded[m.key] = m.load();
  c.hard_limit_s = spec.run_time_limit_s + 5.0;  // the planner stops itself at the limit
  return c;
}

void write_all(int fd, const std::string& text) {
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw std::runtime_error(std::string("write failed: ") + std::strerror(errno));
    done += static_cast<std::size_t>(n);
  }
}

// Plans one run in this (child) process and writes its record to fd.
[[noreturn]] void run_child(const RunContext& ctx, std::uint64_t index, int fd) {
  const SweepRun run = ctx.spec->run(index);
  SweepRecord r;
  r.index = index;
  r.id = run.id();
  try {
    const auto it = ctx.preloaded.find(run.map->key);
    const MapSpec map = it != ctx.preloaded.end() ? it->second : run.map->load();
    PlanRun pr(ctx.spec->request(run, map, ctx.robot));
    // Progress (advance over planning time) at each committed step, timed around iterate():
    // the time the planner spent, without this loop's bookkeeping.
    double busy = 0;
    std::size_t committed = 1;
    r.progress.push_back({0.0, 0.0});
    for (bool more = true; more;) {
      const auto a = Clock::now();
      more = pr.iterate();
      busy += std::chrono::duration<double>(Clock::now() - a).count();
      const auto& states = pr.committed();
      if (states.size() != committed) {
        committed = states.size();
        r.progress.push_back({busy, states.back().advance});
      }
    }
    const Plan plan = pr.plan();
    if (ctx.spec->save_plans) {
      // Saved, then checked as `hexplan check` would: parsed back from the file.
      r.plan = run.plan_file(ctx.spec->presets.size() > 1, ctx.spec->combos.size() > 1);
      const std::string text = io::plan_to_json(plan).dump(1) + "\n";
      io::write_file_atomic(ctx.out / r.plan, text);
      fill_from_plan(r, plan, check_plan(io::plan_from_json(io::parse_json(text, r.plan, 64))));
    } else {
      fill_from_plan(r, plan, check_plan(plan));
    }
    if (!method_info(plan.method).search) r.progress.clear();
  } catch (const std::exception& e) {
    r = refused_record(index, r.id, e.what());
  }
  try {
    write_all(fd, record_to_json(r, run).dump());
  } catch (...) {
    _exit(3);
  }
  _exit(0);
}

struct Child {
  std::uint64_t index = 0;
  pid_t pid = -1;
  int fd = -1;
  Clock::time_point start;
  std::string output;
};

Child start_child(const RunContext& ctx, std::uint64_t index) {
  int fds[2];
  if (::pipe(fds) != 0) throw std::runtime_error(std::string("pipe failed: ") + std::strerror(errno));
  std::fflush(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error(std::string("fork failed: ") + std::strerror(errno));
  if (pid == 0) {
    ::close(fds[0]);
    std::signal(SIGINT, SIG_IGN);  // the parent decides: it kills the children it abandons
    std::signal(SIGTERM, SIG_DFL);
    run_child(ctx, index, fds[1]);
  }
  ::close(fds[1]);
  return {index, pid, fds[0], Clock::now(), {}};
}

std::string signal_text(int sig) { return "killed by signal " + std::to_string(sig) + " (" + strsignal(sig) + ")"; }

// Reads what the child has written. True once it has ended, with its record: the one it
// wrote, or a crashed or timeout record.
bool service_child(Child& c, const RunContext& ctx, SweepRecord& out) {
  char buf[65536];
  bool eof = false;
  pollfd one{c.fd, POLLIN, 0};
  while (::poll(&one, 1, 0) > 0) {
    const ssize_t n = ::read(c.fd, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      eof = true;
      break;
    }
    c.output.append(buf, static_cast<std::size_t>(n));
  }
  const SweepRun run = ctx.spec->run(c.index);
  if (!eof) {
    if (std::chrono::duration<double>(Clock::now() - c.start).count() <= ctx.hard_limit_s) return false;
    ::kill(c.pid, SIGKILL);
    ::waitpid(c.pid, nullptr, 0);
    ::close(c.fd);
    char reason[96];
    std::snprintf(reason, sizeof reason, "killed after %.1f s (the run's limit plus 5 s)", ctx.hard_limit_s);
    out = failed_record(c.index, run.id(), "timeout", reason);
    return true;
  }
  int status = 0;
  ::waitpid(c.pid, &status, 0);
  ::close(c.fd);
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) {
    try {
      out = record_from_json(io::parse_json(c.output, "a run's result"), *ctx.spec);
    } catch (const std::exception&) {
      out = failed_record(c.index, run.id(), "crashed", "the run's result could not be read");
    }
  } else if (WIFSIGNALED(status)) {
    out = failed_record(c.index, run.id(), "crashed", signal_text(WTERMSIG(status)));
  } else {
    out = failed_record(c.index, run.id(), "crashed", "exited with code " + std::to_string(WEXITSTATUS(status)));
  }
  return true;
}

// Runs one run to its end in a child process (an MPI worker's loop).
SweepRecord run_isolated(const RunContext& ctx, std::uint64_t index) {
  Child c = start_child(ctx, index);
  SweepRecord r;
  while (!service_child(c, ctx, r)) {
    pollfd p{c.fd, POLLIN, 0};
    ::poll(&p, 1, 200);
  }
  return r;
}

std::string format_duration(double s) {
  char buf[32];
  if (s < 60) std::snprintf(buf, sizeof buf, "%.1f s", s);
  else if (s < 3600) std::snprintf(buf, sizeof buf, "%dm%02ds", static_cast<int>(s) / 60, static_cast<int>(s) % 60);
  else std::snprintf(buf, sizeof buf, "%dh%02dm", static_cast<int>(s) / 3600, static_cast<int>(s) / 60 % 60);
  return buf;
}

// Progress on stderr: a line rewritten in place on a terminal, a line every 30 s otherwise
// (a Slurm log).
class Progress {
public:
  Progress(std::string tool, std::uint64_t total, std::uint64_t skipped)
      : tool_(std::move(tool)), total_(total), skipped_(skipped), tty_(::isatty(2) == 1) {}
  void update(std::uint64_t done, bool force = false) {
    const double t = elapsed();
    if (!force && t - last_ < (tty_ ? 0.5 : 30.0)) return;
    last_ = t;
    const double rate = t > 0 ? static_cast<double>(done) / t : 0;
    const double left = rate > 0 ? static_cast<double>(total_ - done) / rate : 0;
    char skipped[64] = "";
    if (skipped_ > 0) std::snprintf(skipped, sizeof skipped, " (%llu already recorded)", static_cast<unsigned long long>(skipped_));
    std::fprintf(stderr, "%s%s: %llu/%llu runs%s, %.2f runs/s, %s elapsed, ~%s left%s", tty_ ? "\r" : "", tool_.c_str(),
                 static_cast<unsigned long long>(done), static_cast<unsigned long long>(total_), skipped, rate,
                 format_duration(t).c_str(), format_duration(left).c_str(), tty_ ? "   " : "\n");
  }
  void end() {
    if (tty_) std::fprintf(stderr, "\n");
  }
  double elapsed() const { return std::chrono::duration<double>(Clock::now() - t0_).count(); }

private:
  std::string tool_;
  std::uint64_t total_, skipped_;
  bool tty_;
  double last_ = -1e9;
  Clock::time_point t0_ = Clock::now();
};

// The runs left to do: this shard's, minus the recorded ones.
std::vector<std::uint64_t> runs_to_do(const SweepSpec& spec, const SweepOptions& o, const std::vector<bool>& recorded,
                                      std::uint64_t& in_shard) {
  std::vector<std::uint64_t> todo;
  in_shard = 0;
  for (std::uint64_t i = static_cast<std::uint64_t>(o.shard - 1); i < spec.run_count(); i += static_cast<std::uint64_t>(o.shards)) {
    ++in_shard;
    if (!recorded[i]) todo.push_back(i);
  }
  return todo;
}

// The loop of rank 0 (or of the only process): up to `jobs` children of its own, and, under
// MPI, every other rank, each handed the next run when it reports the last one.
void execute(const RunContext& ctx, const std::vector<std::uint64_t>& todo, int jobs, bool with_ranks, RecordLog& log,
             Progress& progress) {
  std::deque<std::uint64_t> queue(todo.begin(), todo.end());
  std::map<pid_t, Child> children;
  std::uint64_t done = 0;
  int ranks_running = with_ranks ? mpi::size() - 1 : 0;
  const auto record = [&](const SweepRecord& r) {
    log.append(r, ctx.spec->run(r.index));
    ++done;
    progress.update(done);
  };
  while ((!queue.empty() || !children.empty() || ranks_running > 0) && !g_interrupted) {
    while (!queue.empty() && static_cast<int>(children.size()) < jobs) {
      Child c = start_child(ctx, queue.front());
      queue.pop_front();
      children[c.pid] = c;
    }
    if (with_ranks) {
      int from = 0;
      std::string text;
      while (mpi::receive_result(from, text, children.empty() ? 100 : 0)) {
        if (!text.empty()) record(record_from_json(io::parse_json(text, "rank " + std::to_string(from) + "'s record"), *ctx.spec));
        if (!queue.empty()) {
          mpi::send_run(from, static_cast<std::int64_t>(queue.front()));
          queue.pop_front();
        } else {
          mpi::send_run(from, -1);
          --ranks_running;
        }
        if (g_interrupted) break;
      }
    }
    if (!children.empty()) {
      std::vector<pollfd> pfds;
      for (const auto& [pid, c] : children) pfds.push_back({c.fd, POLLIN, 0});
      ::poll(pfds.data(), pfds.size(), with_ranks ? 20 : 200);
    }
    for (auto it = children.begin(); it != children.end();) {
      SweepRecord r;
      if (service_child(it->second, ctx, r)) {
        record(r);
        it = children.erase(it);
      } else {
        ++it;
      }
    }
  }
  for (auto& [pid, c] : children) {  // interrupted: the runs in flight are not recorded
    ::kill(pid, SIGKILL);
    ::waitpid(pid, nullptr, 0);
    ::close(c.fd);
  }
  progress.update(done, true);
}

// An MPI rank other than 0: runs what rank 0 hands it until told to stop.
void worker_loop(const RunContext& ctx) {
  mpi::send_result("");
  for (std::int64_t index; (index = mpi::receive_run()) >= 0;) {
    if (static_cast<std::uint64_t>(index) >= ctx.spec->run_count()) throw std::logic_error("rank 0 sent a run past the spec");
    const SweepRecord r = run_isolated(ctx, static_cast<std::uint64_t>(index));
    mpi::send_result(record_to_json(r, ctx.spec->run(r.index)).dump());
  }
}

}  // namespace

int run_sweep(const SweepSpec& spec, const SweepOptions& o) {
  const bool under_mpi = mpi::launched_by_launcher();
  if (under_mpi && !mpi::built_with_mpi())
    throw InputError("", "started by an MPI launcher, but this hexplan was built without MPI: every rank would run the whole "
                         "sweep. Build with -DHEXPLAN_MPI=ON (docs/sweep.md), or run without mpirun.");
  RunContext ctx = make_context(spec, o.out);
  if (spec.save_plans) std::filesystem::create_directories(o.out / "plans");
  if (under_mpi) {
    mpi::init();
    if (mpi::rank() != 0) {
      std::signal(SIGINT, SIG_IGN);
      worker_loop(ctx);
      mpi::finalize();
      return 0;
    }
  }

  // Rank 0, or the only process: the folder, the records, the runs left.
  SweepFolder folder = open_sweep_folder(spec, o);
  std::uint64_t in_shard = 0;
  const std::vector<std::uint64_t> todo = runs_to_do(spec, o, folder.recorded, in_shard);
  const std::uint64_t skipped = in_shard - todo.size();

  struct sigaction sa {};
  sa.sa_handler = on_interrupt;
  sigemptyset(&sa.sa_mask);
  struct sigaction old_int {}, old_term {};
  sigaction(SIGINT, &sa, &old_int);
  sigaction(SIGTERM, &sa, &old_term);
  g_interrupted = 0;

  Progress progress(o.tool, todo.size(), skipped);
  execute(ctx, todo, o.jobs, under_mpi && mpi::size() > 1, folder.log, progress);
  progress.end();
  sigaction(SIGINT, &old_int, nullptr);
  sigaction(SIGTERM, &old_term, nullptr);

  const bool interrupted = g_interrupted != 0;
  folder.log.close();
  finish_sweep_folder(spec, o, folder, in_shard, progress.elapsed(), interrupted);
  if (under_mpi) {
    if (interrupted) mpi::abort(130);  // the other ranks may still be running a run
    mpi::finalize();
  }
  return interrupted ? 130 : 0;
}

namespace {

// --shard K/N, else Slurm's array variables, else 1/1.
void read_shard(const Args& args, SweepOptions& o) {
  const auto parse = [](const std::string& text, const std::string& field, int& k, int& n) {
    const auto slash = text.find('/');
    const auto whole = [&](const std::string& t) {
      if (t.empty() || t.size() > 7 || t.find_first_not_of("0123456789") != std::string::npos)
        throw InputError(field, "expects K/N with 1 <= K <= N <= 1000000, got \"" + text + "\"");
      return std::stoi(t);
    };
    if (slash == std::string::npos) throw InputError(field, "expects K/N with 1 <= K <= N <= 1000000, got \"" + text + "\"");
    k = whole(text.substr(0, slash));
    n = whole(text.substr(slash + 1));
    if (n < 1 || n > 1000000 || k < 1 || k > n)
      throw InputError(field, "expects K/N with 1 <= K <= N <= 1000000, got \"" + text + "\"");
  };
  if (args.has("shard")) {
    parse(args.get("shard"), "--shard", o.shard, o.shards);
    return;
  }
  const char* id = std::getenv("SLURM_ARRAY_TASK_ID");
  const char* count = std::getenv("SLURM_ARRAY_TASK_COUNT");
  if (!id && !count) return;
  if (!id || !count)
    throw InputError("SLURM_ARRAY_TASK_ID", "and SLURM_ARRAY_TASK_COUNT must be set together (or give --shard K/N)");
  const char* min = std::getenv("SLURM_ARRAY_TASK_MIN");
  const char* max = std::getenv("SLURM_ARRAY_TASK_MAX");
  const auto number = [](const char* v, const char* name) {
    const std::string t = v ? v : "";
    if (t.empty() || t.size() > 7 || t.find_first_not_of("0123456789") != std::string::npos)
      throw InputError(name, "must be a whole number, got \"" + t + "\"");
    return std::stoi(t);
  };
  const int task = number(id, "SLURM_ARRAY_TASK_ID"), tasks = number(count, "SLURM_ARRAY_TASK_COUNT");
  const int lo = min ? number(min, "SLURM_ARRAY_TASK_MIN") : 0;
  const int hi = max ? number(max, "SLURM_ARRAY_TASK_MAX") : lo + tasks - 1;
  if (hi - lo + 1 != tasks)
    throw InputError("SLURM_ARRAY_TASK_COUNT", "the job array " + std::to_string(lo) + "-" + std::to_string(hi) + " has " +
                                                   std::to_string(tasks) + " tasks: shards need a contiguous array "
                                                   "(--array=0-N, no step), or give --shard K/N");
  parse(std::to_string(task - lo + 1) + "/" + std::to_string(tasks), "SLURM_ARRAY_TASK_ID", o.shard, o.shards);
}

}  // namespace

int sweep_command(const Argv& argv) {
  const Args args(argv, {"out", "jobs", "shard", "format"}, {"resume", "no-figures"});
  if (args.positionals().size() != 1)
    throw InputError("", args.positionals().empty() ? "names no spec file (hexplan sweep SPEC.json --out DIR)"
                                                    : "takes one spec file, got \"" + args.positionals()[1] + "\" too");
  if (!args.has("out")) throw InputError("--out", "is required: the folder the records and outputs go to");
  SweepOptions o;
  o.out = args.get("out");
  const bool under_mpi = mpi::launched_by_launcher();
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  o.jobs = static_cast<int>(args.get_int("jobs", under_mpi ? 1 : cores, under_mpi ? 0 : 1, 256));
  o.resume = args.has("resume");
  o.figures = !args.has("no-figures");
  for (const std::string& f : split_list(args.get("format", "csv"))) {
    if (f == "ompl") o.ompl = true;
    else if (f != "csv") throw InputError("--format", "unknown format \"" + f + "\" (csv, ompl)");
  }
  read_shard(args, o);
  o.command_line = {"hexplan", "sweep"};
  o.command_line.insert(o.command_line.end(), argv.begin(), argv.end());
  const SweepSpec spec = load_sweep_spec(args.positionals()[0]);
  return run_sweep(spec, o);
}

int merge_command(const Argv& argv) {
  const Args args(argv, {"out", "format"}, {"no-figures"});
  if (args.positionals().empty()) throw InputError("", "names no sweep folder (hexplan merge DIR... --out DIR)");
  if (!args.has("out")) throw InputError("--out", "is required: the folder the merged result goes to");
  bool ompl = false;
  for (const std::string& f : split_list(args.get("format", "csv"))) {
    if (f == "ompl") ompl = true;
    else if (f != "csv") throw InputError("--format", "unknown format \"" + f + "\" (csv, ompl)");
  }
  std::vector<std::string> command = {"hexplan", "merge"};
  command.insert(command.end(), argv.begin(), argv.end());
  std::vector<std::filesystem::path> dirs(args.positionals().begin(), args.positionals().end());
  return merge_sweep_folders(dirs, args.get("out"), ompl, !args.has("no-figures"), command);
}

}  // namespace hexplan::cli
