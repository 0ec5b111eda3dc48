#include "app/dynalist_files.h"

#include <cmath>

#include <fmt/format.h>

#include "app/output_files.h"
#include "app/version.h"
#include "models/errors.h"

namespace kytoon::app::dynalist {

namespace fs = std::filesystem;
using Complex = std::complex<double>;
using nlohmann::json;

namespace {

constexpr const char* kComponentKind = "dynalist component data";
constexpr const char* kModalKind = "dynalist modal data";
constexpr int kFormat = 1;
// Entries of one matrix in a data file: beyond any DYNALIST model (50 coordinates give
// 10^4), small enough to be read on any machine.
constexpr std::size_t kMaxEntries = 4'000'000;

json real_matrix(const Eigen::MatrixXd& a) {
  std::vector<double> v(a.data(), a.data() + a.size());
  return {{"rows", a.rows()}, {"cols", a.cols()}, {"data", v}};
}

json complex_matrix(const Eigen::MatrixXcd& a) {
  std::vector<double> re(static_cast<std::size_t>(a.size())), im(re.size());
  for (Eigen::Index i = 0; i < a.size(); ++i) {
    re[static_cast<std::size_t>(i)] = a.data()[i].real();
    im[static_cast<std::size_t>(i)] = a.data()[i].imag();
  }
  return {{"rows", a.rows()}, {"cols", a.cols()}, {"re", re}, {"im", im}};
}

// Reading: every failure names the file and the JSON path of the value.
struct Reader {
  fs::path file;

  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw InputError(file.string(), 0, key, what);
  }
  const json& at(const json& j, const std::string& name, const std::string& key) const {
    if (!j.is_object() || !j.contains(name)) fail(key + name, "missing");
    return j.at(name);
  }
  double number(const json& j, const std::string& key) const {
    if (!j.is_number()) fail(key, "expected a number");
    const double x = j.get<double>();
    if (!std::isfinite(x)) fail(key, "expected a finite number");
    return x;
  }
  int integer(const json& j, const std::string& key, int lo, int hi) const {
    if (!j.is_number_integer()) fail(key, "expected an integer");
    const auto v = j.get<long long>();
    if (v < lo || v > hi) fail(key, fmt::format("expected an integer from {} to {}", lo, hi));
    return static_cast<int>(v);
  }
  std::vector<double> numbers(const json& j, const std::string& key, std::size_t n) const {
    if (!j.is_array() || j.size() != n)
      fail(key, fmt::format("expected an array of {} numbers", n));
    std::vector<double> v(n);
    for (std::size_t i = 0; i < n; ++i) v[i] = number(j[i], fmt::format("{}[{}]", key, i));
    return v;
  }
  std::pair<Eigen::Index, Eigen::Index> shape(const json& j, const std::string& key) const {
    const int r = integer(at(j, "rows", key + "."), key + ".rows", 0, 1 << 20);
    const int c = integer(at(j, "cols", key + "."), key + ".cols", 0, 1 << 20);
    if (static_cast<std::size_t>(r) * static_cast<std::size_t>(c) > kMaxEntries)
      fail(key, fmt::format("{} x {} is more than the {} entries a matrix may have", r, c,
                            kMaxEntries));
    return {r, c};
  }
  Eigen::MatrixXd real(const json& j, const std::string& key, Eigen::Index rows = -1,
                       Eigen::Index cols = -1) const {
    const auto [r, c] = shape(j, key);
    if ((rows >= 0 && r != rows) || (cols >= 0 && c != cols))
      fail(key, fmt::format("expected a {} x {} matrix, found {} x {}", rows, cols, r, c));
    const auto v = numbers(at(j, "data", key + "."), key + ".data", static_cast<std::size_t>(r * c));
    return Eigen::Map<const Eigen::MatrixXd>(v.data(), r, c);
  }
  Eigen::MatrixXcd complex(const json& j, const std::string& key, Eigen::Index rows = -1,
                           Eigen::Index cols = -1) const {
    const auto [r, c] = shape(j, key);
    if ((rows >= 0 && r != rows) || (cols >= 0 && c != cols))
      fail(key, fmt::format("expected a {} x {} matrix, found {} x {}", rows, cols, r, c));
    const auto n = static_cast<std::size_t>(r * c);
    const auto re = numbers(at(j, "re", key + "."), key + ".re", n);
    const auto im = numbers(at(j, "im", key + "."), key + ".im", n);
    Eigen::MatrixXcd a(r, c);
    for (std::size_t i = 0; i < n; ++i) a.data()[i] = Complex(re[i], im[i]);
    return a;
  }
  void header(const json& j, const char* kind) const {
    if (!j.is_object() || !j.contains("kind") || j["kind"] != kind)
      fail("kind", fmt::format("expected a {} file written by kytoon dynalist", kind));
    if (!j.contains("format") || j["format"] != kFormat)
      fail("format", fmt::format("expected format {} (this kytoon reads that format)", kFormat));
  }
};

}  // namespace

const StoredComponent* ComponentDataFile::find(double name) const {
  for (const auto& c : components)
    if (std::round(c.component.name * 100) == std::round(name * 100)) return &c;
  return nullptr;
}

void ComponentDataFile::add_or_replace(StoredComponent c) {
  for (auto& old : components)
    if (std::round(old.component.name * 100) == std::round(c.component.name * 100)) {
      old = std::move(c);
      return;
    }
  components.push_back(std::move(c));
}

json to_json(const ComponentDataFile& f) {
  json list = json::array();
  for (const auto& s : f.components) {
    const linear::Component& c = s.component;
    list.push_back({{"name", c.name},
                    {"ncon", c.ncon},
                    {"nrigs", c.nrigs},
                    {"nfree", c.nfree},
                    {"mass", real_matrix(c.m)},
                    {"damping", real_matrix(c.c)},
                    {"stiffness", real_matrix(c.k)},
                    {"phi", real_matrix(c.phi)},
                    {"mode_numbers", c.numbers},
                    {"eigenvalues", complex_matrix(c.modes.lambda)},
                    {"right", complex_matrix(c.modes.right)},
                    {"left", complex_matrix(c.modes.left)},
                    {"conditioning", c.modes.conditioning}});
  }
  return {{"kind", kComponentKind}, {"format", kFormat}, {"kytoon", kVersion},
          {"components", list}};
}

json to_json(const ModalData& m) {
  const linear::ModalSystem& s = m.system;
  return {{"kind", kModalKind},
          {"format", kFormat},
          {"kytoon", kVersion},
          {"source", m.source},
          {"state_matrix", complex_matrix(s.state.s)},
          {"input_matrix", complex_matrix(s.state.b)},
          {"output_matrix", complex_matrix(s.state.c)},
          {"eigenvalues", complex_matrix(s.lambda)},
          {"right", complex_matrix(s.right)},
          {"left_t", complex_matrix(s.left_t)},
          {"modes_u", complex_matrix(s.modes_u)},
          {"conditioning", s.conditioning}};
}

ComponentDataFile read_component_data(const fs::path& file) {
  const json j = read_result_json(file, "--component-data", "a component data file");
  const Reader r{file};
  r.header(j, kComponentKind);
  const json& list = r.at(j, "components", "");
  if (!list.is_array()) r.fail("components", "expected an array");
  ComponentDataFile out;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const json& c = list[i];
    const std::string key = fmt::format("components[{}].", i);
    linear::Component comp;
    comp.name = r.number(r.at(c, "name", key), key + "name");
    if (!(std::abs(comp.name) < 1e6))
      r.fail(key + "name", "expected a component name below 1E6 in magnitude, such as 1.00");
    if (out.find(comp.name) != nullptr)
      r.fail(key + "name", fmt::format("component {:.2f} is on the file twice", comp.name));
    comp.ncon = r.integer(r.at(c, "ncon", key), key + "ncon", 0, 1 << 16);
    comp.nrigs = r.integer(r.at(c, "nrigs", key), key + "nrigs", 0, 1 << 16);
    comp.nfree = r.integer(r.at(c, "nfree", key), key + "nfree", 0, 1 << 16);
    const Eigen::Index n = comp.order();
    comp.m = r.real(r.at(c, "mass", key), key + "mass", n, n);
    comp.c = r.real(r.at(c, "damping", key), key + "damping", n, n);
    comp.k = r.real(r.at(c, "stiffness", key), key + "stiffness", n, n);
    comp.phi = r.real(r.at(c, "phi", key), key + "phi", -1, n);
    if (comp.phi.rows() > 1 << 16) r.fail(key + "phi", "expected at most 65536 u-coordinates");
    const Eigen::MatrixXcd lambda = r.complex(r.at(c, "eigenvalues", key), key + "eigenvalues", -1, 1);
    const Eigen::Index k = lambda.rows();
    comp.modes.lambda = lambda.col(0);
    comp.modes.right = r.complex(r.at(c, "right", key), key + "right", 2 * comp.nfree, k);
    comp.modes.left = r.complex(r.at(c, "left", key), key + "left", 2 * comp.nfree, k);
    comp.modes.conditioning = r.number(r.at(c, "conditioning", key), key + "conditioning");
    const json& numbers = r.at(c, "mode_numbers", key);
    if (!numbers.is_array() || static_cast<Eigen::Index>(numbers.size()) != k)
      r.fail(key + "mode_numbers", fmt::format("expected {} mode numbers", k));
    for (std::size_t m = 0; m < numbers.size(); ++m)
      comp.numbers.push_back(r.integer(numbers[m], fmt::format("{}mode_numbers[{}]", key, m), 1,
                                       2 * comp.nfree));
    out.components.push_back({std::move(comp), std::nullopt});
  }
  return out;
}

ModalData read_modal_data(const fs::path& file) {
  const json j = read_result_json(file, "--modal-data", "a modal data file");
  const Reader r{file};
  r.header(j, kModalKind);
  ModalData out;
  const json& source = r.at(j, "source", "");
  if (!source.is_string()) r.fail("source", "expected a text");
  out.source = source.get<std::string>();
  linear::ModalSystem& s = out.system;
  s.state.s = r.complex(r.at(j, "state_matrix", ""), "state_matrix");
  const Eigen::Index n = s.state.s.rows();
  if (s.state.s.cols() != n) r.fail("state_matrix", "expected a square matrix");
  s.state.b = r.complex(r.at(j, "input_matrix", ""), "input_matrix", n, -1);
  const Eigen::Index nu = s.state.b.cols();
  s.state.c = r.complex(r.at(j, "output_matrix", ""), "output_matrix", nu, n);
  s.lambda = r.complex(r.at(j, "eigenvalues", ""), "eigenvalues", n, 1).col(0);
  s.right = r.complex(r.at(j, "right", ""), "right", n, n);
  s.left_t = r.complex(r.at(j, "left_t", ""), "left_t");
  if (!(s.left_t.size() == 0 || (s.left_t.rows() == n && s.left_t.cols() == n)))
    r.fail("left_t", fmt::format("expected a {} x {} matrix or none", n, n));
  s.modes_u = r.complex(r.at(j, "modes_u", ""), "modes_u", nu, n);
  s.conditioning = r.number(r.at(j, "conditioning", ""), "conditioning");
  return out;
}

}  // namespace kytoon::app::dynalist
