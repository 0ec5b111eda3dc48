// `kytoon dynalist DECK`: runs a DYNALIST II deck (docs/dynalist.md): Segment 1 component
// modes, 2 truncation, 3 synthesis, 4 frequency, random and sinusoidal response, case after
// case, and writes the result folder of docs/outputs.md ("kytoon dynalist"). Composition
// only: the physics is in linear/ (complex modes, synthesis, frequency response, spectra)
// and models/ (the generated rail vehicles).
#pragma once

#include <optional>
#include <ostream>
#include <string>

namespace kytoon::app {

struct DynalistRequest {
  std::string deck;                           // the deck file
  std::optional<std::string> out;             // default kytoon-results/<deck name>
  bool force = false;                         // may replace a kytoon result of another kind
  std::optional<std::string> component_data;  // a component data file of an earlier run
  std::optional<std::string> modal_data;      // a modal data file of an earlier run
};

// Runs every case and prints a short summary to `out`. Throws InputError (bad deck or file:
// exit 2, nothing written) or NumericalError (exit 1, nothing written).
void run_dynalist_command(const DynalistRequest& request, std::ostream& out);

}  // namespace kytoon::app
