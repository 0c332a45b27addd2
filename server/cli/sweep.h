#pragma once
// `hexplan sweep` and `hexplan merge` (docs/sweep.md): the runs of a spec, each in a child
// process (a crash or an overrun is recorded and the sweep goes on), on --jobs processes or on
// the ranks of an MPI job; resumable, shardable, and merged back into one result.
#include "cli/sweep_spec.h"
#include "io/json_codec.h"

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace hexplan::cli {

struct SweepOptions {
  std::filesystem::path out;
  int jobs = 1;               // child processes at once (rank 0's own, under MPI)
  bool resume = false;        // skip the runs DIR already records
  bool replace = false;       // `hexplan bench`: start DIR's records afresh (bench always overwrote)
  int shard = 1, shards = 1;  // this process runs the runs whose index % shards == shard - 1
  bool ompl = false;          // also write OMPL benchmark logs (ompl/*.log)
  bool figures = true;        // report "bench": the PNG figures
  std::vector<std::string> command_line;
  std::string tool = "sweep";  // the name progress lines and messages start with
};

// Runs the sweep; returns the exit code (0 done, 130 interrupted: what finished is kept).
int run_sweep(const SweepSpec& spec, const SweepOptions& options);

}  // namespace hexplan::cli
