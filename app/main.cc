// The kytoon command line. Exit codes: 0 success, 2 bad input, 1 numerical failure.
#include <CLI/CLI.hpp>
#include <iostream>

#include "app/sweep_command.h"
#include "app/version.h"
#include "models/errors.h"

int main(int argc, char** argv) {
  CLI::App app{
      "kytoon: linear stability of a balloon tethered in a wind, after the 1973 NASA report\n"
      "(Bennett, Bland, Redd: programs STABTY/STBLTY2), with Neumark's flying-cable tether.\n"};
  app.set_version_flag("--version", std::string("kytoon ") + kytoon::app::kVersion);
  app.require_subcommand(1);
  app.footer(
      "Exit codes: 0 success, 2 bad input (the message names file, line and key), 1 numerical\n"
      "failure (the message says what failed and at which speed). Documentation: docs/.");

  kytoon::app::SweepRequest sweep;
  std::string axis;
  auto* cmd = app.add_subcommand(
      "sweep",
      "Longitudinal and/or lateral stability over a range of wind speeds: trim, tether,\n"
      "all 2n characteristic roots, modal ratios, uncoupled roots, critical speeds.");
  cmd->add_option("INPUT", sweep.input,
                  "scenario file (.toml, see docs/scenario.md) or a card deck of the report\n"
                  "(identification card + $LONGDTA/$LATDATA NAMELIST, any other extension)")
      ->required();
  cmd->add_option("--axis", axis,
                  "longitudinal, lateral or both (default: what the input asks; a $LONGDTA\n"
                  "deck is longitudinal, a $LATDATA deck lateral, a scenario both)")
      ->check(CLI::IsMember({"longitudinal", "lateral", "both"}));
  cmd->add_option("--out", sweep.out,
                  "result folder (default kytoon-results/<input name>); replaced only if it\n"
                  "is empty or an earlier kytoon result");
  cmd->add_option("--set", sweep.sets,
                  "NAME=VALUE: override a NAMELIST variable of the report for every case,\n"
                  "e.g. --set CLC=100. --set SHR=.36 (repeatable)")
      ->allow_extra_args(false);
  cmd->add_flag("--classic", sweep.classic,
                "also write the report's tape-style listings (tape11.txt, tape8.txt,\n"
                "tape30.txt ... tape33.txt) in each axis folder");
  cmd->footer(
      "Writes, per case and axis: roots.csv, modes.csv, tether.csv, aero.csv, springs.csv,\n"
      "uncoupled.csv, summary.json (columns and units: docs/outputs.md).");

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  }
  if (!axis.empty()) sweep.axis = axis;
  try {
    if (*cmd) kytoon::app::run_sweep_command(sweep, std::cout);
    return 0;
  } catch (const kytoon::InputError& e) {
    std::cerr << "kytoon: error: " << e.what() << "\n";
    return 2;
  } catch (const kytoon::NumericalError& e) {
    std::cerr << "kytoon: numerical failure: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "kytoon: failure: " << e.what() << "\n";
    return 1;
  }
}
