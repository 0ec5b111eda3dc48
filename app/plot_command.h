// `kytoon plot DIR`: the report's root plots (programs VPLOT and RTLOCUS) from the tables of
// a sweep result. Composition only: read roots.csv, critical.csv and summary.json of each
// axis folder, hand plain data to render/root_plots.h.
//
// Inputs, per axis folder (docs/outputs.md):
//   roots.csv     V,re,im,mode: all 2n roots at each speed; `mode` is the tracked identity
//                 (long-1, long-1c = the conjugate partner of long-1, lat-2, ...). Rows are
//                 grouped by mode into branches in file order. A table without `mode` (older
//                 results) gives each root index at a speed its own branch, in the table's
//                 sorted order; the plot then follows sort order, not tracked modes.
//   critical.csv  mode,V,re,im,kind (kind oscillatory or divergence; may have no rows). If the
//                 file is absent, the critical speeds of summary.json are used.
//   summary.json  case.title: the case identification written in the plot titles.
// Outputs, in the same folder: speed_plot.png, speed_plot.svg, root_locus.png, root_locus.svg.
#pragma once

#include <filesystem>
#include <optional>
#include <ostream>
#include <string>
#include <utility>

#include "render/root_plots.h"

namespace kytoon::app {

struct PlotRequest {
  std::string dir;                                    // sweep result folder, or one axis folder
  bool symbol_cycling = false;                        // the report's symbols at every tenth speed
  std::optional<std::pair<double, double>> v_range;   // m/s; default: from the data
  std::optional<std::pair<double, double>> re_range;  // 1/s; default: bulk of the data
  std::optional<std::pair<double, double>> im_range;  // rad/s; default: bulk of the data
};

// Writes speed_plot.{png,svg} and root_locus.{png,svg} into every axis folder (longitudinal/,
// lateral/) found in DIR, also DIR/case-N/<axis>/, or into DIR itself if it is an axis
// folder; prints what it wrote to `out`. Throws kytoon::InputError if DIR holds no sweep
// result, a table is malformed or a range has lo >= hi; std::runtime_error if a file cannot
// be written.
void run_plot_command(const PlotRequest& request, std::ostream& out);

// The same for one axis folder (used by `kytoon sweep --plots` on its staging folder).
void write_axis_plots(const std::filesystem::path& axis_dir, const PlotRequest& options,
                      std::ostream& out);

// Reads an axis folder's tables into plot data (throws InputError as above). `out_notes`,
// when given, receives remarks such as a roots.csv without the mode column.
render::RootPlotData read_axis_plot_data(const std::filesystem::path& axis_dir,
                                         std::ostream* out_notes = nullptr);

}  // namespace kytoon::app
