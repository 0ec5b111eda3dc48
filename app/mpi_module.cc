// kytoon's MPI module: the MPI calls of app/mpi_module.h on MPI_COMM_WORLD.
#include "app/mpi_module.h"

#include <climits>
#include <mpi.h>

namespace {

int init(int* rank, int* size) {
  int provided = 0;
  if (MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided) != MPI_SUCCESS) return 1;
  MPI_Comm_rank(MPI_COMM_WORLD, rank);
  MPI_Comm_size(MPI_COMM_WORLD, size);
  return provided >= MPI_THREAD_FUNNELED ? 0 : 2;
}

void finalize() { MPI_Finalize(); }

[[noreturn]] void abort_all(int code) {
  MPI_Abort(MPI_COMM_WORLD, code);
  __builtin_unreachable();
}

int send(int dest, int tag, const char* data, std::size_t bytes) {
  if (bytes > static_cast<std::size_t>(INT_MAX)) return 1;
  return MPI_Send(data, static_cast<int>(bytes), MPI_CHAR, dest, tag, MPI_COMM_WORLD) != MPI_SUCCESS;
}

int poll(int* source, int* tag, std::size_t* bytes) {
  int flag = 0;
  MPI_Status st;
  MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st);
  if (!flag) return 0;
  int n = 0;
  MPI_Get_count(&st, MPI_CHAR, &n);
  *source = st.MPI_SOURCE;
  *tag = st.MPI_TAG;
  *bytes = static_cast<std::size_t>(n);
  return 1;
}

int receive(int source, int tag, char* data, std::size_t bytes) {
  return MPI_Recv(data, static_cast<int>(bytes), MPI_CHAR, source, tag, MPI_COMM_WORLD,
                  MPI_STATUS_IGNORE) != MPI_SUCCESS;
}

const KytoonMpiModule kModule{kKytoonMpiAbi, init, finalize, abort_all, send, poll, receive};

}  // namespace

extern "C" __attribute__((visibility("default"))) const KytoonMpiModule* kytoon_mpi_module() {
  return &kModule;
}
