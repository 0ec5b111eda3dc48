// Reading kytoon's TOML inputs (scenario files, study files): parsing with the syntax error
// as an InputError, and the checks of keys and values whose failures are InputErrors naming
// the file, the line and the key. Included by the readers' sources only.
#pragma once

#include <cstdint>
#include <initializer_list>
#include <string>
#include <string_view>
#include <toml++/toml.h>
#include <vector>

namespace kytoon::app {

// The line of a node in its file.
int line_of(const toml::node& n);
// "string", "table", ... as TOML names a node's type.
std::string type_name(const toml::node& n);
// The document; a syntax error is an InputError naming the file and its line.
toml::table parse_toml(std::string_view text, const std::string& file);

struct TomlReader {
  const std::string& file;

  [[noreturn]] void fail(const toml::node& n, const std::string& key, const std::string& what) const;
  // Every key of `t` must be one of `allowed`; an unknown one is named with the nearest.
  void check_keys(const toml::table& t, const std::string& where,
                  std::initializer_list<std::string_view> allowed) const;
  // A finite number (TOML also allows inf and nan, which no input of kytoon means).
  double number(const toml::node& n, const std::string& key) const;
  // A finite number in [lo, hi] (or (lo, hi] when lo_open), with its unit in messages.
  double number_in(const toml::node& n, const std::string& key, double lo, double hi,
                   bool lo_open, std::string_view what) const;
  // An array of at most `max_size` finite numbers.
  std::vector<double> numbers(const toml::node& n, const std::string& key,
                              std::size_t max_size) const;
  std::string string(const toml::node& n, const std::string& key) const;
  const toml::table& table(const toml::node& n, const std::string& key) const;
};

}  // namespace kytoon::app
