#pragma once
// MPI for `twmock run`: initialised only when the process was launched by
// mpirun (OMPI_COMM_WORLD_SIZE, PMI_SIZE or PMIX_RANK in the environment) and
// twmock was built with MPI, so that a plain `twmock run` never pays for, or
// prints anything about, MPI. The only MPI state is MPI's own; the runner
// asks mpi_world() for the rank and size.
namespace pipelines {

struct MpiWorld {
  int rank = 0;
  int size = 1;
  bool active = false;  // MPI_Init was called (by an MpiSession)
};

// Rank and size of MPI_COMM_WORLD when MPI is initialised, else {0, 1, false}.
MpiWorld mpi_world();

// The largest of `value` over the ranks (`value` itself without MPI).
double mpi_max(double value);

// True if the environment says we run under an MPI launcher.
bool launched_by_mpirun();

class MpiSession {
 public:
  // Calls MPI_Init if built with MPI and launched_by_mpirun() (or force).
  explicit MpiSession(bool force = false);
  ~MpiSession();  // MPI_Finalize if it initialised MPI
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
  bool active() const { return active_; }

 private:
  bool active_ = false;
};

}  // namespace pipelines
