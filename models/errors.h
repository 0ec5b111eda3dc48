// The two kinds of failure kytoon reports to a user (STYLE.md item 6).
#pragma once

#include <stdexcept>
#include <string>

namespace kytoon {

// Bad input: a scenario, deck or command-line value that cannot be used. The message names
// the file, the line (0 when unknown), the key and what was expected. The command line
// turns it into exit code 2.
class InputError : public std::runtime_error {
 public:
  InputError(std::string file, int line, std::string key, const std::string& what)
      : std::runtime_error(compose(file, line, key, what)),
        file_(std::move(file)), line_(line), key_(std::move(key)), detail_(what) {}
  const std::string& file() const { return file_; }
  int line() const { return line_; }
  const std::string& key() const { return key_; }
  const std::string& detail() const { return detail_; }  // what was expected, without place

 private:
  static std::string compose(const std::string& file, int line, const std::string& key,
                             const std::string& what) {
    std::string s = file.empty() ? std::string("input") : file;
    if (line > 0) s.append(":").append(std::to_string(line));
    s.append(": ");
    if (!key.empty()) s.append(key).append(": ");
    s.append(what);
    return s;
  }
  std::string file_;
  int line_;
  std::string key_;
  std::string detail_;
};

// A computation that did not succeed on valid input (no convergence, singular matrix,
// non-finite result). The message says what failed and where (speed, axis). Exit code 1.
class NumericalError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace kytoon
