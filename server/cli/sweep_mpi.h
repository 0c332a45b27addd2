#pragma once
// The MPI side of `hexplan sweep` (docs/sweep.md "MPI"): rank 0 hands run indices to the other
// ranks as they free up and writes every output; the other ranks only run runs. Built with
// -DHEXPLAN_MPI=ON (Debian's Open MPI); without it, a sweep started by mpirun stops with a
// message saying so rather than running the whole sweep once per rank.
#include <cstdint>
#include <string>

namespace hexplan::cli::mpi {

// True when this process was started by mpirun / srun (the launcher's environment is set).
bool launched_by_launcher();
// True when this binary was built with MPI.
bool built_with_mpi();

void init();      // MPI_Init
void finalize();  // MPI_Finalize
[[noreturn]] void abort(int code);
int rank();
int size();

// Rank 0.
void send_run(int to, std::int64_t index);  // index -1: no more runs, the rank ends
// Waits up to `ms` for a message from any rank: true with the rank and its text (empty: the
// rank is ready for its first run; else the JSON record of the run it finished).
bool receive_result(int& from, std::string& text, int ms);

// Other ranks.
std::int64_t receive_run();                  // blocks; -1: no more runs
void send_result(const std::string& text);   // "" first (ready), then each record

}  // namespace hexplan::cli::mpi
