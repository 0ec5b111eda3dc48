#include "app/classic_listing.h"

#include <array>
#include <cmath>
#include <fmt/format.h>
#include <numbers>

#include "app/output_files.h"

namespace kytoon::app {

using linear::Axis;

std::string fortran_g(double x, int w, int d) {
  std::string s;
  const double a = std::abs(x);
  if (x == 0.0) {
    s = "0.";
  } else if (a >= 0.1 && a < std::pow(10.0, d)) {
    const int before = static_cast<int>(std::floor(std::log10(a))) + 1;  // digits before '.'
    s = fmt::format("{:.{}f}", x, std::max(d - std::max(before, 0), 0));
    if (s.rfind("0.", 0) == 0) s.erase(0, 1);
    else if (s.rfind("-0.", 0) == 0) s.erase(1, 1);
  } else {
    s = fmt::format("{:.{}E}", x, d);
  }
  return s.size() >= static_cast<std::size_t>(w) ? " " + s
                                                 : std::string(w - s.size(), ' ') + s;
}

std::string_view cycling_symbol(std::size_t iv) {
  static constexpr std::array<std::string_view, 10> kSymbols = {
      "CIRCLE", "SQUARE", "DIAMOND", "TRIANGLE", "RT TRNGL",
      "QUADRANT", "DOG HOUSE", "FAN", "LNG DMND", "HOUSE"};
  if (iv == 0 || iv % 10 != 0) return "";
  return kSymbols[(iv / 10 - 1) % 10];
}

namespace {

std::string row(const std::vector<double>& values, int w, int d, int indent) {
  std::string s(static_cast<std::size_t>(indent), ' ');
  for (double v : values) s += fortran_g(v, w, d);
  return s + "\n";
}

std::string heading(const CaseConfig& c) { return fmt::format("\n\n\n {}\n\n\n", c.title); }

}  // namespace

void write_classic_listings(const CaseConfig& c, const linear::SweepResult& sweep,
                            const linear::AxisSweep& ax, const std::filesystem::path& dir) {
  const bool lon = ax.axis == Axis::longitudinal;
  const double deg = 180.0 / std::numbers::pi;

  std::string t11 = heading(c), t8 = heading(c), t30 = heading(c), t31 = heading(c),
              t32 = heading(c), t33 = heading(c);
  t11 += fmt::format(" ${}\n", lon ? "LONGDTA" : "LATDATA");
  for (const auto& info : models::parameter_table())
    if (info.groups & (lon ? models::kLongdta : models::kLatdata))
      t11 += fmt::format(" {} = {},\n", info.name == "DELCM" && !lon ? "DELCLM" : info.name,
                         models::get_parameter(c.params, info));
  t11 += " $END\n\n VELOCITY,(REAL(ROOT(I)),I=1,NPOS)\n SYMBOL,(IMAG(ROOT(I)),I=1,NPOS)\n";
  t8 += fmt::format("{:>62}\n\n              COMPLEX ROOT-REAL,IMAG    {}\n", "EIGENVECTORS",
                    lon ? "X/THETA,M/DEG-REAL,IMAG   Z/THETA,M/DEG-REAL,IMAG      THETA,DEG-REAL,IMAG"
                        : "Y/PSI, M/DEG-REAL,IMAG   PHI/PSI,DEG/DEG-REAL,IMAG      PSI,DEG-REAL,IMAG");
  t30 += "                    AERODYNAMIC COEFFICIENTS\n VELOCITY";
  for (auto n : linear::aero_columns(ax.axis)) t30 += fmt::format("{:>11}", n == "alpha_deg" ? "ALPHAD" : n);
  t31 += "                    TETHER SPRINGS\n VELOCITY";
  for (auto n : linear::spring_columns(ax.axis)) t31 += fmt::format("{:>11}", n);
  t32 += "                    TETHER CONDITIONS\n VELOCITY         X1         Z1       GAM0"
         "         T0       GAM1         T1   CAB DRAG";
  const std::string l = lon ? "XZT" : "YPS";
  t33 += "                    UNCOUPLED ROOTS\n       VEL";
  for (char q : l) t33 += fmt::format("        RL{}1        RL{}2", q, q);
  t33 += "\n                 ";
  for (char q : l) t33 += fmt::format("  IM{}1        IM{}2       ", q, q);
  t30 += "\n";
  t31 += "\n";
  t32 += "\n";
  t33 += "\n";

  for (std::size_t i = 0; i < ax.points.size(); ++i) {
    const auto& pt = ax.points[i];
    const auto& eq = sweep.equilibria[i];
    const std::string symbol(cycling_symbol(i + 1));
    for (const auto& d : sweep.diagnostics)
      if (d.speed == pt.V && (d.axis.empty() || d.axis == linear::axis_name(ax.axis)))
        t11 += fmt::format("\n {}\n\n", d.message);
    std::vector<double> re{pt.V}, im;
    for (const auto& m : pt.modes) re.push_back(m.root.real()), im.push_back(m.root.imag());
    t11 += "\n" + row(re, 16, 6, 2);
    t11 += fmt::format("        {:<10}", symbol) + row(im, 16, 6, 0);

    t8 += fmt::format("\n VELOCITY={}  {}\n", fortran_g(pt.V, 13, 5), symbol);
    for (const auto& m : pt.modes)
      t8 += row({m.root.real(), m.root.imag(), m.ratio(0).real(), m.ratio(0).imag(),
                 m.ratio(1).real(), m.ratio(1).imag(), 1.0, 0.0},
                13, 5, 12);

    std::vector<double> a{pt.V};
    a.insert(a.end(), pt.model.aero.begin(), pt.model.aero.end());
    t30 += row(a, 11, 4, 2);
    std::vector<double> k{pt.V};
    k.insert(k.end(), pt.model.springs.begin(), pt.model.springs.end());
    t31 += row(k, 11, 4, 2);
    const auto& t = eq.tether;
    t32 += row({pt.V, t.x1, t.z1, t.gamma0 * deg, t.T0, t.gamma1 * deg, t.T1,
                eq.cable.drag_per_length},
               11, 4, 2);
    std::vector<double> ure{pt.V}, uim;
    for (const auto& u : pt.uncoupled) ure.push_back(u.real()), uim.push_back(u.imag());
    t33 += "\n" + row(ure, 12, 4, 2) + row(uim, 12, 4, 14);
  }
  write_text_file(dir / "tape11.txt", t11);
  write_text_file(dir / "tape8.txt", t8);
  write_text_file(dir / "tape30.txt", t30);
  write_text_file(dir / "tape31.txt", t31);
  write_text_file(dir / "tape32.txt", t32);
  write_text_file(dir / "tape33.txt", t33);
}

}  // namespace kytoon::app
