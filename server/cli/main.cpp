// hexplan: the command line of the planner, the renderer and the server.
#include "cli/commands.h"
#include "io/json_codec.h"
#include "terrain/families.h"

#include <cstdio>
#include <exception>
#include <iostream>

namespace {

struct Command {
  const char* name;
  const char* usage;
  int (*run)(const hexplan::cli::Argv&);
  std::string (*details)() = nullptr;  // more on `hexplan NAME --help`, after the usage line
};

// `hexplan map --help`: the generators, and the terrain families with their ranges.
std::string map_details() {
  std::string text =
    "  random: the paper's random field (12.5 m x 5 m, start (0, 0), goal (8, 0)), N points uniform from seed S.\n"
    "  family: a map of a terrain family drawn from seed S (docs/families.md), named family-NAME-seedS\n"
    "  (--name renames it); its description states the drawn values. It loads with `hexplan plan --map FILE`.\n"
    "  Families:\n";
  for (const std::string& f : hexplan::family_names()) {
    char line[256];
    std::snprintf(line, sizeof line, "    %-16s %s\n", f.c_str(), hexplan::family_summary(f).c_str());
    text += line;
  }
  return text;
}

std::string faults_details() {
  return
    "  Built-in maps (--maps, default flat,segmented,hole,trenches,bricks): fault sets singles,pairs; writes\n"
    "  faults.csv, faults.md, faults.svg and plans/.\n"
    "  Terrain families (--family NAME[,NAME...] --count N [--first-seed S], instead of --maps): N maps of each\n"
    "  family, terrain seeds S..S+N-1 (S = 1 by default); fault sets singles,opposite by default, and the healthy\n"
    "  robot always, as the reference. Each run that misses the goal is classified: healthy-fails (the healthy\n"
    "  robot misses it too on that terrain with that method and planner seed), impossible (proven: the robot\n"
    "  cannot stand at the start, or docs/model.md 7.4's stance argument, the proof in the CSV), or planner.\n"
    "  Writes families.csv (a row per run), families-summary.csv, families.md and plans/; prints the summary\n"
    "  tables on stdout (docs/families.md).\n"
    "  --sets: singles (each leg alone), opposite (L1+L4, L2+L5, L3+L6), pairs (all 15), none (the healthy robot).\n"
    "  --fault-steps K[,K...] or A-B: each fault set strikes at each listed step (as `plan --fault 3@K`), default 0.\n"
    "  Every plan is saved and re-checked as `hexplan check` does; an invalid plan makes the command exit 1.\n";
}

std::string sweep_details() {
  return
    "  Runs every run of SPEC (docs/sweep.md: maps, methods, seeds, faults, presets, a parameter grid; their cross\n"
    "  product), each in a child process, --jobs at once (default: one per core). Each run's record is appended to\n"
    "  DIR/records.jsonl as it ends; at the end DIR gets outcomes.csv, results.csv, summary.md (and ompl/*.log with\n"
    "  --format csv,ompl). Ctrl-C keeps what finished; --resume runs what DIR does not record yet.\n"
    "  --shard K/N runs the runs whose index is K-1 modulo N; inside a Slurm job array the shard is read from\n"
    "  SLURM_ARRAY_TASK_ID / SLURM_ARRAY_TASK_COUNT. Under mpirun (a build with -DHEXPLAN_MPI=ON) rank 0 hands runs\n"
    "  to the other ranks as they free up and runs --jobs (default 1) of its own.\n";
}

std::string merge_details() {
  return
    "  Joins sweep folders of one spec and one hexplan version (shards, or a resumed run) into --out, refusing a\n"
    "  folder of another spec or version with the reason. Names the runs that are duplicated (the first folder's\n"
    "  record is kept) and missing; exits 1 when runs are missing (the merged folder is written all the same).\n";
}

const Command kCommands[] = {
    {"plan", "plan --map NAME|PATH --method M [--seed N] [--preset extended|paper] [--broken 2,5] [--fault LEG[@STEP]]... [--set name=value]... [--robot NAME|PATH] [--tree] [--out FILE]",
     hexplan::cli::plan_command},
    {"map", "map random --count N --seed S [--name NAME] [--out FILE] | map family NAME --seed S [--name NAME] [--out FILE]",
     hexplan::cli::map_command, map_details},
    {"methods", "methods [--json]", hexplan::cli::methods_command},
    {"params", "params [--json]", hexplan::cli::params_command},
    {"check", "check PLAN.json", hexplan::cli::check_command},
    {"render", "render --plan FILE [--view top|3d|gait|tree|sheet] [--step K] [--size WxH] --out FILE.png", hexplan::cli::render_command},
    {"serve", "serve [--host 127.0.0.1] [--port 8080] [--maps-dir DIR]", hexplan::cli::serve_command,
     hexplan::cli::serve_details},
    {"bench", "bench [--densities 300,350,400] [--maps 20] [--seed S] [--methods a,b] [--jobs N] [--preset paper|extended] [--set name=value]... [--broken 2,5] [--out DIR]",
     hexplan::cli::bench_command},
    {"faults", "faults [--maps flat,segmented,hole,trenches,bricks | --family NAME[,NAME...] --count N [--first-seed S]] [--sets singles,opposite,pairs,none] [--fault-steps K[,K...]|A-B] [--methods sliding-mcts] [--seeds N] [--jobs N] [--preset extended|paper] [--set name=value]... [--out DIR]",
     hexplan::cli::faults_command, faults_details},
    {"sweep", "sweep SPEC.json --out DIR [--jobs N] [--resume] [--shard K/N] [--format csv,ompl] [--no-figures]",
     hexplan::cli::sweep_command, sweep_details},
    {"merge", "merge DIR... --out DIR [--format csv,ompl] [--no-figures]", hexplan::cli::merge_command, merge_details},
};

void usage(std::FILE* to) {
  std::fprintf(to, "hexplan %s: free fault-tolerant gait and MCTS footstep planning for hexapods\n\nusage:\n", HEXPLAN_VERSION);
  for (const Command& c : kCommands) std::fprintf(to, "  hexplan %s\n", c.usage);
  std::fprintf(to, "  hexplan --version\n");
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h" || std::string(argv[1]) == "help") {
    usage(argc < 2 ? stderr : stdout);
    return argc < 2 ? 2 : 0;
  }
  const std::string name = argv[1];
  if (name == "--version") {
    std::printf("hexplan %s\n", HEXPLAN_VERSION);  // CMake's project(VERSION)
    return 0;
  }
  hexplan::cli::Argv args(argv + 2, argv + argc);
  for (const Command& c : kCommands) {
    if (name != c.name) continue;
    for (const std::string& a : args)
      if (a == "--help" || a == "-h") {
        std::printf("usage: hexplan %s\n", c.usage);
        if (c.details) std::printf("%s", c.details().c_str());
        return 0;
      }
    try {
      return c.run(args);
    } catch (const hexplan::io::InputError& e) {
      std::fprintf(stderr, "hexplan %s: %s\n", c.name, e.what());
      return 2;
    } catch (const std::invalid_argument& e) {
      std::fprintf(stderr, "hexplan %s: %s\n", c.name, e.what());
      return 2;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "hexplan %s: error: %s\n", c.name, e.what());
      return 1;
    }
  }
  std::fprintf(stderr, "hexplan: unknown command \"%s\"\n", name.c_str());
  usage(stderr);
  return 2;
}
