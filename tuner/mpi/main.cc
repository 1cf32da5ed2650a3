// ringtune-mpi: ringtune's evaluate, tune, compare and sanity over MPI ranks.
//
//   mpirun -n 4 ringtune-mpi tune builtin:paper_tune --out paper.json
//
// Every rank parses the same command line and runs the same command in lockstep with an
// MpiDistributor over MPI_COMM_WORLD (tuner/mpi/mpi_distributor.h); rank 0 alone reads stdin,
// prints and writes files, and the others' stdout and stderr go to /dev/null. The reports are
// ringtune's, byte for byte, but for wall_time_s and a "ranks" field.
//
// Ending. Every rank exits with rank 0's status. The ranks meet once more at the end, on a
// communicator of their own: if one rank failed alone (rank 0 could not write the journal,
// say) while the others wait in a collective, the meeting times out after kExitTimeout and
// the job is aborted with MPI_Abort and the failing status, rather than left hanging.
#include <fcntl.h>
#include <mpi.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <thread>

#include "tuner/cli/cli.h"
#include "tuner/mpi/mpi_distributor.h"

namespace {

constexpr std::chrono::seconds kExitTimeout{120};

/// Waits for every rank at `comm`'s barrier for at most kExitTimeout; false on a timeout.
bool MeetAll(MPI_Comm comm) {
  MPI_Request request;
  MPI_Ibarrier(comm, &request);
  const auto until = std::chrono::steady_clock::now() + kExitTimeout;
  for (;;) {
    int done = 0;
    MPI_Test(&request, &done, MPI_STATUS_IGNORE);
    if (done) return true;
    if (std::chrono::steady_clock::now() > until) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

}  // namespace

int main(int argc, char** argv) {
  int provided = 0;
  // FUNNELED: only the main thread calls MPI; OpenMP threads only simulate.
  if (MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided) != MPI_SUCCESS) {
    std::fprintf(stderr, "ringtune-mpi: MPI_Init_thread failed\n");
    return 1;
  }
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  MPI_Comm ending;
  MPI_Comm_dup(MPI_COMM_WORLD, &ending);
  // The others' stderr, kept for the one message a rank may have to give alone (the abort).
  const int own_stderr = ::dup(STDERR_FILENO);
  if (rank != 0) {
    const int null = ::open("/dev/null", O_WRONLY | O_CLOEXEC);
    if (null >= 0) {
      ::dup2(null, STDOUT_FILENO);
      ::dup2(null, STDERR_FILENO);
      ::close(null);
    }
  }
  int status = 1;
  {
    ringtune::MpiDistributor world(MPI_COMM_WORLD, 0);
    ringtune::CliRuntime runtime;
    runtime.distributor = &world;
    runtime.set_ranks_per_run = [&world](int k) { world.set_ranks_per_run(k); };
    runtime.program = "ringtune-mpi";
    status = ringtune::RunCli(argc, argv, runtime);
    std::fflush(stdout);
    std::fflush(stderr);
    if (!MeetAll(ending)) {
      ::dprintf(own_stderr >= 0 ? own_stderr : STDERR_FILENO,
                   "ringtune-mpi: rank %d ended with status %d while other ranks still wait in "
                   "the run; aborting the job\n",
                   rank, status);
      MPI_Abort(MPI_COMM_WORLD, status != 0 ? status : 1);
    }
    MPI_Bcast(&status, 1, MPI_INT, 0, ending);
  }
  MPI_Comm_free(&ending);
  MPI_Finalize();
  return status;
}
