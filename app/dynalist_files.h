// DYNALIST II's data files in kytoon's format (JSON, every number in full precision):
// - the component data file (C.D.F., the 1973 program's TAPE 10 / 11): the components of
//   Segment 1 (matrices, PHI, the kept modes with their Segment-1 numbers), looked up by
//   COMNAM in Segment 3 and truncated by Segment 2;
// - the modal data file (M.D.F., TAPE 12): a first-order system with its modes, all that
//   Segment 4 needs besides the forces and the frequencies.
// Layout: docs/outputs.md, "kytoon dynalist".
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "linear/component_synthesis.h"
#include "models/rail_vehicle.h"

namespace kytoon::app::dynalist {

// What a generated component (IGEN = 1 or 2) adds: the wheel-rail input of each wheelset,
// used by Segment 4's IGEN. Kept in memory only: as in the 1973 program, a component read
// back from a file has lost it.
struct GeneratedInputs {
  int igen = 0;
  std::vector<models::WheelsetInput> wheelsets;
};

struct StoredComponent {
  linear::Component component;
  std::optional<GeneratedInputs> generated;
};

struct ComponentDataFile {
  std::vector<StoredComponent> components;  // in the order they were added
  // The component named `name` (F6.2 rounding), nullptr if none.
  const StoredComponent* find(double name) const;
  // Adds `c`, or replaces the component of the same name in place.
  void add_or_replace(StoredComponent c);
};

// Modal data: a first-order system on u-coordinates and what it came from.
struct ModalData {
  std::string source;                 // "system" or e.g. "component 1.00"
  linear::ModalSystem system;
  // For each u-coordinate: its part (0-based) and its number within the part; with the
  // parts' names and generated inputs (empty when read from a file).
  std::vector<int> part_of_u, local_u;
  std::vector<double> part_names;
  std::vector<std::optional<GeneratedInputs>> part_inputs;
};

nlohmann::json to_json(const ComponentDataFile& f);
nlohmann::json to_json(const ModalData& m);
// Throw InputError(file, 0, key, ...) naming what is wrong.
ComponentDataFile read_component_data(const std::filesystem::path& file);
ModalData read_modal_data(const std::filesystem::path& file);

inline constexpr const char* kComponentDataName = "component-data.json";
inline constexpr const char* kModalDataName = "modal-data.json";

}  // namespace kytoon::app::dynalist
