#pragma once
// The subcommands of the `hexplan` binary. Each takes its arguments (after the command
// name) and returns the process exit code: 0 success, 1 a negative answer (e.g. an
// invalid plan for `check`), 2 bad input.
#include <filesystem>
#include <string>
#include <vector>

namespace hexplan::cli {

using Argv = std::vector<std::string>;

int plan_command(const Argv& args);
int map_command(const Argv& args);
int methods_command(const Argv& args);
int params_command(const Argv& args);
int check_command(const Argv& args);
int render_command(const Argv& args);  // server/render
int serve_command(const Argv& args);   // server/http
// The default --maps-dir of `serve` ($XDG_DATA_HOME/hexplan/maps, else
// $HOME/.local/share/hexplan/maps, else ./hexplan-maps), and its --help text naming it.
std::filesystem::path default_maps_dir();
std::string serve_details();
int bench_command(const Argv& args);   // server/cli/bench
int faults_command(const Argv& args);  // server/cli/faults
int sweep_command(const Argv& args);   // server/cli/sweep
int merge_command(const Argv& args);   // server/cli/sweep

}  // namespace hexplan::cli
