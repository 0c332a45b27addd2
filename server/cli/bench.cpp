// bench: the paper's random-terrain experiment (issue 5).
#include "cli/args.h"
#include "cli/commands.h"

namespace hexplan::cli {

int bench_command(const Argv&) { throw io::InputError("bench", "is not built yet"); }

}  // namespace hexplan::cli
