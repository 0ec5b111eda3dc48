// Runs of the kytoon executable from a test: the exit status, and what it printed on each
// stream (kept in files of a folder of the test).
#pragma once

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace kytoon::testing {

class CommandRun {
 public:
  // `executable` is KYTOON_EXECUTABLE; the streams go to `dir`/o.txt and `dir`/e.txt.
  CommandRun(std::string executable, std::filesystem::path dir)
      : executable_(std::move(executable)), dir_(std::move(dir)) {}
  // Runs `executable args` (args as a shell splits them); returns the exit status.
  int status(const std::string& args) const {
    const int s = std::system((executable_ + " " + args + " >" + (dir_ / "o.txt").string() +
                               " 2>" + (dir_ / "e.txt").string())
                                  .c_str());
    return WEXITSTATUS(s);
  }
  std::string out() const { return read(dir_ / "o.txt"); }
  std::string err() const { return read(dir_ / "e.txt"); }

 private:
  static std::string read(const std::filesystem::path& p) {
    std::ifstream in(p);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }
  std::string executable_;
  std::filesystem::path dir_;
};

}  // namespace kytoon::testing
