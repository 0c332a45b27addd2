#include "cli/sweep_mpi.h"

#include <chrono>
#include <cstdlib>
#include <stdexcept>
#include <thread>
#include <vector>

#ifdef HEXPLAN_WITH_MPI
#include <mpi.h>
#endif

namespace hexplan::cli::mpi {

bool launched_by_launcher() {
  // Open MPI's mpirun, and PMI-based launchers (Slurm's srun, MPICH's hydra).
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK"})
    if (std::getenv(v)) return true;
  return false;
}

#ifdef HEXPLAN_WITH_MPI

namespace {
constexpr int kTagRun = 1;     // rank 0 -> worker: one int64 index
constexpr int kTagResult = 2;  // worker -> rank 0: the record's text ("" = ready)
}  // namespace

bool built_with_mpi() { return true; }
void init() { MPI_Init(nullptr, nullptr); }
void finalize() { MPI_Finalize(); }
void abort(int code) {
  MPI_Abort(MPI_COMM_WORLD, code);
  std::_Exit(code);
}
int rank() {
  int r = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &r);
  return r;
}
int size() {
  int s = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &s);
  return s;
}

void send_run(int to, std::int64_t index) {
  MPI_Send(&index, 1, MPI_INT64_T, to, kTagRun, MPI_COMM_WORLD);
}

bool receive_result(int& from, std::string& text, int ms) {
  // MPI_Iprobe in a loop with short sleeps: rank 0 also watches its own child processes and
  // Ctrl-C, so it must not block in MPI_Recv.
  const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(ms);
  while (true) {
    int flag = 0;
    MPI_Status st;
    MPI_Iprobe(MPI_ANY_SOURCE, kTagResult, MPI_COMM_WORLD, &flag, &st);
    if (flag) {
      int n = 0;
      MPI_Get_count(&st, MPI_CHAR, &n);
      std::vector<char> buf(static_cast<std::size_t>(n) + 1);
      MPI_Recv(buf.data(), n, MPI_CHAR, st.MPI_SOURCE, kTagResult, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      from = st.MPI_SOURCE;
      text.assign(buf.data(), static_cast<std::size_t>(n));
      return true;
    }
    if (std::chrono::steady_clock::now() >= until) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
}

std::int64_t receive_run() {
  std::int64_t index = -1;
  MPI_Recv(&index, 1, MPI_INT64_T, 0, kTagRun, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  return index;
}

void send_result(const std::string& text) {
  MPI_Send(text.data(), static_cast<int>(text.size()), MPI_CHAR, 0, kTagResult, MPI_COMM_WORLD);
}

#else  // built without MPI: every entry point but the two queries is a logic error

namespace {
[[noreturn]] void unavailable() { throw std::logic_error("hexplan was built without MPI (-DHEXPLAN_MPI=ON)"); }
}  // namespace

bool built_with_mpi() { return false; }
void init() { unavailable(); }
void finalize() { unavailable(); }
void abort(int code) { std::_Exit(code); }
int rank() { return 0; }
int size() { return 1; }
void send_run(int, std::int64_t) { unavailable(); }
bool receive_result(int&, std::string&, int) { unavailable(); }
std::int64_t receive_run() { unavailable(); }
void send_result(const std::string&) { unavailable(); }

#endif

}  // namespace hexplan::cli::mpi
