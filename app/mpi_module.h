// The C interface of kytoon's MPI module (libkytoon_mpi.so, app/mpi_module.cc): the few MPI
// calls a parameter study makes, behind plain functions, so that the kytoon executable never
// links MPI itself and loads it only when mpirun started it (app/mpi_transport.h).
#pragma once

#include <cstddef>

extern "C" {

struct KytoonMpiModule {
  int abi;  // kKytoonMpiAbi of the module's build
  // MPI_Init_thread (funneled: only the calling thread makes MPI calls), then the rank and
  // the number of ranks of MPI_COMM_WORLD. 0 on success.
  int (*init)(int* rank, int* size);
  void (*finalize)();
  void (*abort)(int code);  // MPI_Abort: ends every rank
  // A message of `bytes` bytes with `tag` to `dest` (blocking until its buffer may be reused).
  int (*send)(int dest, int tag, const char* data, std::size_t bytes);
  // Whether a message is waiting (non-blocking), and its source, tag and size.
  int (*poll)(int* source, int* tag, std::size_t* bytes);
  // Receives the message poll announced into `data` (room for `bytes`).
  int (*receive)(int source, int tag, char* data, std::size_t bytes);
};

// The module's entry point (dlsym name "kytoon_mpi_module").
const KytoonMpiModule* kytoon_mpi_module();
}

inline constexpr int kKytoonMpiAbi = 1;
