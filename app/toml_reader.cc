// In the builds that compile toml++'s implementation into kytoon, this is the one source
// that does (TOML_IMPLEMENTATION, app/CMakeLists.txt: the other readers include its
// declarations only). Its parser states some preconditions as assertions that an input can
// break (a table header such as "[a.`"): they would abort a build without NDEBUG, and under
// NDEBUG clang takes them as assumptions to optimize with. Neither: the parser goes on to
// report such an input as a syntax error, as the packaged library does.
#ifdef TOML_IMPLEMENTATION
#include <toml++/impl/preprocessor.h>
#undef TOML_ASSERT_ASSUME
#define TOML_ASSERT_ASSUME(expr) static_assert(true)
#endif
#include "app/toml_reader.h"

#include <cmath>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <sstream>

#include "models/balloon_parameters.h"
#include "models/errors.h"

namespace kytoon::app {

int line_of(const toml::node& n) { return static_cast<int>(n.source().begin.line); }

std::string type_name(const toml::node& n) {
  std::ostringstream os;
  os << n.type();
  return os.str();
}

toml::table parse_toml(std::string_view text, const std::string& file) {
  try {
    return toml::parse(text, file);
  } catch (const toml::parse_error& e) {
    throw InputError(file, static_cast<int>(e.source().begin.line), "",
                     fmt::format("TOML syntax: {}", e.description()));
  }
}

void TomlReader::fail(const toml::node& n, const std::string& key, const std::string& what) const {
  throw InputError(file, line_of(n), key, what);
}

void TomlReader::check_keys(const toml::table& t, const std::string& where,
                            std::initializer_list<std::string_view> allowed) const {
  for (auto&& [k, v] : t) {
    bool ok = false;
    for (auto a : allowed) ok = ok || a == k.str();
    if (!ok) {
      const std::vector<std::string_view> names(allowed);
      throw InputError(file, static_cast<int>(k.source().begin.line),
                       where.empty() ? std::string(k.str()) : where + "." + std::string(k.str()),
                       fmt::format("unknown key; did you mean '{}'? (valid here: {})",
                                   models::nearest_word(k.str(), names), fmt::join(names, ", ")));
    }
  }
}

double TomlReader::number(const toml::node& n, const std::string& key) const {
  double x = 0.0;
  if (auto v = n.value_exact<double>()) x = *v;
  else if (auto i = n.value_exact<int64_t>()) x = static_cast<double>(*i);
  else fail(n, key, fmt::format("expected a number, got {}", type_name(n)));
  if (!std::isfinite(x)) fail(n, key, fmt::format("expected a finite number, got {}", x));
  return x;
}

double TomlReader::number_in(const toml::node& n, const std::string& key, double lo, double hi,
                             bool lo_open, std::string_view what) const {
  const double x = number(n, key);
  if (x < lo || (lo_open && x == lo) || x > hi)
    fail(n, key, fmt::format("expected {} in {}{:g}, {:g}], got {:g}", what, lo_open ? "(" : "[",
                             lo, hi, x));
  return x;
}

std::vector<double> TomlReader::numbers(const toml::node& n, const std::string& key,
                                        std::size_t max_size) const {
  const auto* a = n.as_array();
  if (!a) fail(n, key, fmt::format("expected an array of numbers, got {}", type_name(n)));
  if (a->size() > max_size)
    fail(n, key, fmt::format("expected at most {} numbers, got {}", max_size, a->size()));
  std::vector<double> v;
  for (std::size_t i = 0; i < a->size(); ++i)
    v.push_back(number(*a->get(i), fmt::format("{}[{}]", key, i)));
  return v;
}

std::string TomlReader::string(const toml::node& n, const std::string& key) const {
  if (auto s = n.value_exact<std::string>()) return *s;
  fail(n, key, fmt::format("expected a string, got {}", type_name(n)));
}

const toml::table& TomlReader::table(const toml::node& n, const std::string& key) const {
  if (const auto* t = n.as_table()) return *t;
  fail(n, key, fmt::format("expected a table, got {}", type_name(n)));
}

}  // namespace kytoon::app
