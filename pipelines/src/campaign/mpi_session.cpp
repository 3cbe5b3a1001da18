#include "mpi_session.hpp"

#include <cstdlib>

#include "twcore/error.hpp"

#ifdef TWMOCK_WITH_MPI
// The C API only: OpenMPI's deprecated C++ bindings need a library we do not link.
#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>
#endif

namespace pipelines {

bool launched_by_mpirun() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK"})
    if (std::getenv(v) != nullptr) return true;
  return false;
}

MpiWorld mpi_world() {
  MpiWorld w;
#ifdef TWMOCK_WITH_MPI
  int initialised = 0, finalised = 0;
  MPI_Initialized(&initialised);
  MPI_Finalized(&finalised);
  if (initialised && !finalised) {
    w.active = true;
    MPI_Comm_rank(MPI_COMM_WORLD, &w.rank);
    MPI_Comm_size(MPI_COMM_WORLD, &w.size);
  }
#endif
  return w;
}

double mpi_max(double value) {
#ifdef TWMOCK_WITH_MPI
  if (mpi_world().size > 1) {
    double out = value;
    if (MPI_Allreduce(&value, &out, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD) != MPI_SUCCESS)
      throw twcore::Error("MPI_Allreduce failed");
    return out;
  }
#endif
  return value;
}

MpiSession::MpiSession(bool force) {
#ifdef TWMOCK_WITH_MPI
  if (!force && !launched_by_mpirun()) return;
  int initialised = 0;
  MPI_Initialized(&initialised);
  if (initialised) return;
  // Threads are only used inside a rank, never to call MPI: FUNNELED.
  int provided = 0;
  if (MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided) != MPI_SUCCESS)
    throw twcore::Error("MPI_Init_thread failed");
  active_ = true;
#else
  (void)force;
#endif
}

MpiSession::~MpiSession() {
#ifdef TWMOCK_WITH_MPI
  if (active_) MPI_Finalize();
#endif
}

}  // namespace pipelines
