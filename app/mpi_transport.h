// MPI for a parameter study, loaded only when the process was started by mpirun (or srun):
// kytoon's MPI module (app/mpi_module.h) is opened from beside the executable, so that no
// other command loads MPI, and a kytoon built without MPI says so when mpirun starts it.
#pragma once

#include <memory>
#include <optional>
#include <string>

struct KytoonMpiModule;

namespace kytoon::app {

// The rank and size the launcher gave this process (OMPI_COMM_WORLD_*, PMI_*, PMIX_RANK with
// its size), or nothing when it was not started by an MPI launcher or alone (size 1).
struct LaunchedRank {
  int rank = 0, size = 1;
};
std::optional<LaunchedRank> launched_rank();

class MpiTransport {
 public:
  // Opens the module and initialises MPI. Throws InputError (exit 2) if the module or MPI
  // cannot be loaded, naming what to install.
  static std::unique_ptr<MpiTransport> open();
  ~MpiTransport();  // MPI_Finalize
  MpiTransport(const MpiTransport&) = delete;
  MpiTransport& operator=(const MpiTransport&) = delete;

  int rank() const { return rank_; }
  int size() const { return size_; }

  struct Message {
    int source = 0, tag = 0;
    std::string data;
  };
  void send(int dest, int tag, const std::string& data);
  std::optional<Message> poll();  // a waiting message, received; nothing if none waits
  [[noreturn]] void abort(int code);

 private:
  MpiTransport() = default;
  const KytoonMpiModule* module_ = nullptr;
  int rank_ = 0, size_ = 1;
};

}  // namespace kytoon::app
