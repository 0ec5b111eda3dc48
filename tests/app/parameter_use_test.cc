// Which runs use which NAMELIST variables (app/parameter_use.h), checked against the models
// themselves: every variable is changed in turn, and the roots of an axis must move exactly
// when the rules say that axis's model reads it; then the messages of a refused --set and
// of an --axis the input has no data for.
#include "app/parameter_use.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <string>
#include <vector>

#include "app/namelist_deck.h"
#include "app/scenario_file.h"
#include "linear/sweep.h"
#include "models/equilibrium.h"
#include "models/errors.h"
#include "sim/linearization.h"
#include "sim/tethered_system.h"

namespace kytoon::app {
namespace {

using linear::Axis;
using Complex = std::complex<double>;

const models::AeroModel kAero = models::AeroModel::lrc_reference();
constexpr double kV = 20.0;  // m/s: trim 6 deg, every derivative and spring at work

// A change of 5 % plus a small step (the increments are 0 by default), inside every range.
models::BalloonParameters changed(const models::ParameterInfo& info) {
  models::BalloonParameters p;
  const double x = models::get_parameter(p, info);
  models::set_parameter(p, info, x * 1.05 + 0.01);
  return p;
}

bool speed_variable(const models::ParameterInfo& info) {
  return info.name == "VMIN" || info.name == "DELV" || info.name == "NVEL";
}

// Largest distance from a root of `a` to the nearest of `b`, relative to the largest |root|.
double moved(const std::vector<Complex>& a, const std::vector<Complex>& b) {
  double worst = 0.0, scale = 0.0;
  for (const Complex& x : a) {
    double nearest = INFINITY;
    for (const Complex& y : b) nearest = std::min(nearest, std::abs(x - y));
    worst = std::max(worst, nearest);
    scale = std::max(scale, std::abs(x));
  }
  return worst / scale;
}

// A variable read moves the roots by 8.4e-5 or more (measured: the least is WC, the cable's
// weight, on the lateral roots); one not read leaves them alone up to the eigensolver's
// rounding, at most 5e-15 relative (the nonlinear model's two axes share one 12 x 12
// eigenproblem; the linear module's are bitwise unchanged). The bounds sit two and more
// orders inside that gap; between them the test cannot decide, and fails.
constexpr double kMoved = 1e-7, kUnmoved = 1e-11;

void expect_reads(bool reads, double m, const std::string& what) {
  if (reads) EXPECT_GT(m, kMoved) << what << " should move the roots";
  else EXPECT_LT(m, kUnmoved) << what << " should leave the roots alone";
}

std::vector<Complex> linear_roots(const models::BalloonParameters& p, Axis axis) {
  Diagnostics d;
  const models::Equilibrium eq = models::solve_equilibrium(p, kAero, kV, d);
  const linear::SpeedPoint pt = linear::solve_speed_point(axis, p, kAero, eq, {}, d);
  return {pt.eigen.roots.begin(), pt.eigen.roots.end()};
}

// The linear module of an axis reads exactly the variables of its NAMELIST group.
TEST(ParameterUse, TheLinearModuleOfAnAxisReadsItsGroup) {
  for (const Axis axis : {Axis::longitudinal, Axis::lateral}) {
    const auto base = linear_roots(models::BalloonParameters{}, axis);
    for (const auto& info : models::parameter_table()) {
      if (speed_variable(info)) continue;
      const unsigned bit = axis == Axis::longitudinal ? models::kLongdta : models::kLatdata;
      expect_reads((info.groups & bit) != 0, moved(base, linear_roots(changed(info), axis)),
                   std::string(info.name) + " in the linear " + std::string(linear::axis_name(axis)) +
                       " module");
    }
  }
}

// The balloon's roots of each axis of the nonlinear model linearized (quasi-static tether).
std::vector<std::vector<Complex>> nonlinear_roots(const models::BalloonParameters& p,
                                                  sim::AddedMass added_mass) {
  sim::SystemConfig c;
  c.wind_speed = kV;
  c.segments = 8;  // the tether's discretization plays no part in what is read
  c.dynamics.added_mass = added_mass;
  sim::TetheredSystem system(p, kAero, c);
  const sim::Linearization lin = sim::linearize(system);
  std::vector<std::vector<Complex>> out(2);
  for (int k = 0; k < lin.size(); ++k)
    out[lin.axis_fraction(k, Axis::longitudinal, p.CBAR / 2) > 0.5 ? 0 : 1].push_back(
        lin.eigenvalues(k));
  return out;
}

TEST(ParameterUse, TheNonlinearModelReadsWhatTheRulesSay) {
  for (const sim::AddedMass am : {sim::AddedMass::report, sim::AddedMass::body}) {
    const auto base = nonlinear_roots(models::BalloonParameters{}, am);
    ASSERT_EQ(base[0].size(), 6u);
    ASSERT_EQ(base[1].size(), 6u);
    for (const auto& info : models::parameter_table()) {
      if (speed_variable(info)) continue;
      const auto roots = nonlinear_roots(changed(info), am);
      for (const Axis axis : {Axis::longitudinal, Axis::lateral}) {
        const std::size_t a = axis == Axis::longitudinal ? 0 : 1;
        expect_reads(nonlinear_model_reads(info, axis, am), moved(base[a], roots[a]),
                     std::string(info.name) + " in the nonlinear model's " +
                         std::string(linear::axis_name(axis)) + " motion with " +
                         (am == sim::AddedMass::body ? "body" : "report") + " added mass");
      }
    }
  }
}

const models::ParameterInfo& variable(const char* name) { return *models::find_parameter(name); }

TEST(ParameterUse, MessagesSayWhatTheRunDoesNotUse) {
  const ParameterUse longitudinal_sweep{{Axis::longitudinal}, {}, sim::AddedMass::report, true};
  EXPECT_EQ(unused_reason(variable("XXOI"), longitudinal_sweep, "decks/lrc-longitudinal.deck"),
            "a lateral ($LATDATA) variable; this run (lrc-longitudinal.deck, longitudinal) does "
            "not use it");
  EXPECT_EQ(unused_reason(variable("YYOI"), longitudinal_sweep, "x.deck"), "");
  EXPECT_EQ(unused_reason(variable("CLC"), longitudinal_sweep, "x.deck"), "");
  EXPECT_EQ(unused_reason(variable("NVEL"), longitudinal_sweep, "x.deck"), "");
  // Crosscheck of the lateral axis: the nonlinear model's lateral motion needs AXMASS only
  // with the body-axis added mass.
  const ParameterUse lateral_check{{Axis::lateral}, {Axis::lateral}, sim::AddedMass::report, true};
  EXPECT_NE(unused_reason(variable("YYOI"), lateral_check, "s.toml").find("a longitudinal ($LONGDTA)"),
            std::string::npos);
  EXPECT_NE(unused_reason(variable("AXMASS"), lateral_check, "s.toml"), "");
  ParameterUse body = lateral_check;
  body.added_mass = sim::AddedMass::body;
  EXPECT_EQ(unused_reason(variable("AXMASS"), body, "s.toml"), "");
  // simulate: the nonlinear model in both axes, its own speed.
  const ParameterUse simulate{{}, {Axis::longitudinal, Axis::lateral}, sim::AddedMass::report, false};
  EXPECT_EQ(unused_reason(variable("XXOI"), simulate, "x.deck"), "");
  EXPECT_EQ(unused_reason(variable("RATIOKY"), simulate, "x.deck"),
            "a lateral ($LATDATA) variable; this run (x.deck, longitudinal and lateral) does not "
            "use it (the nonlinear model does not read it; the linear module's equations do)");
  EXPECT_NE(unused_reason(variable("VMIN"), simulate, "x.deck").find("--speed"), std::string::npos);

  try {
    check_overrides_used({"CLC=70", "xxoi=20"}, longitudinal_sweep, "lrc-longitudinal.deck");
    FAIL() << "XXOI accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "--set: XXOI: a lateral ($LATDATA) variable; this run (lrc-longitudinal.deck, "
              "longitudinal) does not use it")
        << e.what();
  }
}

TEST(ParameterUse, AnAxisTheInputHasNoDataFor) {
  const auto deck = read_card_deck("LONGITUDINAL CASE\n $LONGDTA VMIN=1., NVEL=5, DELV=1.$\n", "l.deck");
  EXPECT_EQ(run_axes(deck.front(), std::nullopt), std::vector<Axis>{Axis::longitudinal});
  EXPECT_EQ(run_axes(deck.front(), std::string("longitudinal")), std::vector<Axis>{Axis::longitudinal});
  try {
    run_axes(deck.front(), std::string("both"));
    FAIL() << "both accepted on a $LONGDTA deck";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "l.deck");
    EXPECT_EQ(e.key(), "--axis");
    const std::string what = e.what();
    EXPECT_NE(what.find("no lateral data ($LATDATA)"), std::string::npos) << what;
    EXPECT_NE(what.find("$LONGDTA case (its group at line 2)"), std::string::npos) << what;
  }
  const auto scenario = read_scenario("title = \"t\"\naxes = \"lateral\"\n", "s.toml");
  try {
    run_axes(scenario.front(), std::string("longitudinal"));
    FAIL() << "longitudinal accepted on a lateral scenario";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("lateral axis only (axes at line 2)"), std::string::npos)
        << e.what();
  }
  // A scenario without `axes` has both.
  const auto both = read_scenario("title = \"t\"\n", "s.toml");
  EXPECT_EQ(run_axes(both.front(), std::string("both")).size(), 2u);
}

}  // namespace
}  // namespace kytoon::app
