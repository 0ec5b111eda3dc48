// Tape-style listings that can be laid beside the 1973 report: tape 11 (roots with Im >= 0
// and the symbol cycling of every tenth speed), tape 8 (modal ratios, printed exactly as the
// report: lateral phi/psi in rad per deg), tapes 30 to 33, in the report's FORTRAN formats
// (G16.6, G13.5, G11.4, G12.4) as the CDC 6600 printed them.
#pragma once

#include <filesystem>
#include <string>

#include "app/case_config.h"
#include "linear/sweep.h"

namespace kytoon::app {

// FORTRAN Gw.d output as on the CDC: fixed form with d significant digits and no leading
// zero when 0.1 <= |x| < 10^d, else x.xxxxxxE+nn with d+1 digits; right-justified in w.
std::string fortran_g(double x, int w, int d);

// The report's plotting-symbol name for the iv-th speed (1-based): blank except every tenth
// speed, which cycles CIRCLE, SQUARE, DIAMOND, ...
std::string_view cycling_symbol(std::size_t iv);

// Writes tape11.txt, tape8.txt, tape30.txt, tape31.txt, tape32.txt, tape33.txt into `dir`.
void write_classic_listings(const CaseConfig& c, const linear::SweepResult& sweep,
                            const linear::AxisSweep& axis, const std::filesystem::path& dir);

}  // namespace kytoon::app
