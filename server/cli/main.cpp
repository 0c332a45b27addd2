// hexplan: the command line of the planner, the renderer and the server.
#include "cli/commands.h"
#include "io/json_codec.h"

#include <cstdio>
#include <exception>
#include <iostream>

namespace {

struct Command {
  const char* name;
  const char* usage;
  int (*run)(const hexplan::cli::Argv&);
};

const Command kCommands[] = {
    {"plan", "plan --map NAME|PATH --method M [--seed N] [--preset extended|paper] [--broken 2,5] [--fault LEG[@STEP]]... [--set name=value]... [--robot NAME|PATH] [--tree] [--out FILE]",
     hexplan::cli::plan_command},
    {"map", "map random --count N --seed S [--name NAME] [--out FILE]", hexplan::cli::map_command},
    {"methods", "methods [--json]", hexplan::cli::methods_command},
    {"params", "params [--json]", hexplan::cli::params_command},
    {"check", "check PLAN.json", hexplan::cli::check_command},
    {"render", "render --plan FILE [--view top|3d|gait|tree|sheet] [--step K] [--size WxH] --out FILE.png", hexplan::cli::render_command},
    {"serve", "serve [--host 127.0.0.1] [--port 8080] [--maps-dir DIR]", hexplan::cli::serve_command},
    {"bench", "bench [--densities 300,350,400] [--maps 20] [--seed S] [--methods a,b] [--jobs N] [--preset paper|extended] [--set name=value]... [--broken 2,5] [--out DIR]",
     hexplan::cli::bench_command},
    {"faults", "faults [--maps flat,segmented,hole,trenches,bricks] [--methods sliding-mcts] [--seeds N] [--jobs N] [--preset extended|paper] [--set name=value]... [--out DIR]",
     hexplan::cli::faults_command},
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
