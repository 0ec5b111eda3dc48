// The report's card decks, read as they were written: for each case an 80-column
// identification card, then a NAMELIST group $LONGDTA ... $ or $LATDATA ... $ (also closed
// by $END or &END, or written &LONGDTA ... /), FORTRAN real literals (1., .5, 0.1E+01, 1.D0),
// several cases stacked in one file. The literal scanner, parse_fortran_real, is in
// app/fortran_text.h.
//
// As in the FORTRAN programs, values persist from one case to the next of the same group:
// the DATA statements set the LRC reference values once, and each NAMELIST read changes
// only the variables it names.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "app/case_config.h"
#include "app/fortran_text.h"  // parse_fortran_real

namespace kytoon::app {

// Parses a deck. `file` names the source in messages. Throws InputError (file, line, key,
// what was expected) on an unknown variable, a malformed number, a non-integer NVEL, a
// missing or unterminated group.
std::vector<CaseConfig> read_card_deck(std::string_view text, const std::string& file);

}  // namespace kytoon::app
