#include "app/mpi_transport.h"

#include <cstdlib>
#include <dlfcn.h>
#include <filesystem>
#include <fmt/format.h>
#include <string>

#include "app/mpi_module.h"
#include "models/errors.h"

namespace kytoon::app {

namespace fs = std::filesystem;

namespace {

std::optional<int> env_int(const char* name) {
  const char* v = std::getenv(name);
  if (!v || !*v) return std::nullopt;
  char* end = nullptr;
  const long x = std::strtol(v, &end, 10);
  if (*end != '\0' || x < 0 || x > 1 << 24) return std::nullopt;
  return static_cast<int>(x);
}

[[noreturn]] void unavailable(const std::string& what) {
  throw InputError("command line", 0, "mpirun",
                   fmt::format("{}; this kytoon runs a study on MPI ranks with its module "
                               "libkytoon_mpi.so (built when OpenMPI is installed: Debian "
                               "libopenmpi-dev openmpi-bin, scripts/install-deps.sh)",
                               what));
}

}  // namespace

std::optional<LaunchedRank> launched_rank() {
  std::optional<int> rank = env_int("OMPI_COMM_WORLD_RANK"), size = env_int("OMPI_COMM_WORLD_SIZE");
  if (!rank || !size) {
    rank = env_int("PMI_RANK");
    size = env_int("PMI_SIZE");
  }
  if (!rank || !size) {
    rank = env_int("PMIX_RANK");
    size = env_int("PMIX_SIZE");
  }
  if (!rank || !size || *size <= 1 || *rank >= *size) return std::nullopt;
  return LaunchedRank{*rank, *size};
}

std::unique_ptr<MpiTransport> MpiTransport::open() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  void* handle = nullptr;
  std::string tried;
  for (const fs::path& p : {exe.parent_path() / "libkytoon_mpi.so",
                            exe.parent_path().parent_path() / "lib" / "kytoon" / "libkytoon_mpi.so"}) {
    if (ec) break;
    tried += (tried.empty() ? "" : ", ") + p.string();
    // Global, so that the MPI library's own plug-ins find its symbols.
    handle = ::dlopen(p.c_str(), RTLD_NOW | RTLD_GLOBAL);
    if (handle) break;
    if (fs::exists(p)) {
      const char* err = ::dlerror();
      unavailable(fmt::format("cannot load {}: {}", p.string(), err ? err : "unknown reason"));
    }
  }
  if (!handle) unavailable(fmt::format("started by mpirun, but no MPI module ({})", tried));
  const auto entry = reinterpret_cast<const KytoonMpiModule* (*)()>(::dlsym(handle, "kytoon_mpi_module"));
  if (!entry) unavailable("the MPI module has no entry point kytoon_mpi_module");
  const KytoonMpiModule* m = entry();
  if (!m || m->abi != kKytoonMpiAbi) unavailable("the MPI module is of another kytoon build");
  std::unique_ptr<MpiTransport> t(new MpiTransport());
  t->module_ = m;
  if (m->init(&t->rank_, &t->size_) != 0) {
    t->module_ = nullptr;
    unavailable("MPI_Init_thread failed or does not offer MPI_THREAD_FUNNELED");
  }
  return t;
}

MpiTransport::~MpiTransport() {
  if (module_) module_->finalize();
}

void MpiTransport::send(int dest, int tag, const std::string& data) {
  if (module_->send(dest, tag, data.data(), data.size()) != 0)
    throw NumericalError(fmt::format("MPI: rank {} could not send to rank {}", rank_, dest));
}

std::optional<MpiTransport::Message> MpiTransport::poll() {
  Message m;
  std::size_t bytes = 0;
  if (!module_->poll(&m.source, &m.tag, &bytes)) return std::nullopt;
  m.data.resize(bytes);
  if (module_->receive(m.source, m.tag, m.data.data(), bytes) != 0)
    throw NumericalError(fmt::format("MPI: rank {} could not receive from rank {}", rank_, m.source));
  return m;
}

void MpiTransport::abort(int code) {
  module_->abort(code);
  std::_Exit(code);  // MPI_Abort does not return
}

}  // namespace kytoon::app
