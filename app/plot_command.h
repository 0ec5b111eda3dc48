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
// Outputs: speed_plot.png, speed_plot.svg, root_locus.png, root_locus.svg per axis folder,
// beside the sweep, not inside it (its next run replaces it whole): in `--out` (default
// `<sweep folder>-plots`), with the sweep's layout (longitudinal/, case-N-<slug>/lateral/, ...).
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
  std::optional<std::string> out;                     // default <sweep folder>-plots
  bool force = false;  // may replace a kytoon result of another kind in `out`
};

// The largest magnitude of a --v-range, --re-range or --im-range bound (m/s, 1/s, rad/s).
inline constexpr double kMaxPlotRange = 1e6;

// Draws speed_plot.{png,svg} and root_locus.{png,svg} of every axis folder (longitudinal/,
// lateral/) found in DIR, also DIR/case-N-<slug>/<axis>/, or of DIR itself if it is an axis folder,
// into the plot folder (above); every plot is staged and the folder written only when all
// succeeded. Prints what it wrote to `out`. Throws kytoon::InputError if DIR holds no sweep
// result, a table is malformed, a range is not finite with lo < hi within kMaxPlotRange, or
// the plot folder holds something else than earlier plots. A `kytoon simulate` result (or
// one case folder of it) goes to app/simulation_plot.h instead: its time histories. A folder
// that is neither is refused, naming both kinds.
void run_plot_command(const PlotRequest& request, std::ostream& out);

// The plots of one axis folder into that folder (used by `kytoon sweep --plots` on its
// staging folder).
void write_axis_plots(const std::filesystem::path& axis_dir, const PlotRequest& options,
                      std::ostream& out);

// The plots of the axis folder `axis_dir` into `plot_dir`; the lines printed to `out` name
// `shown_dir` (the folder the plots will have once committed).
void write_axis_plots(const std::filesystem::path& axis_dir,
                      const std::filesystem::path& plot_dir,
                      const std::filesystem::path& shown_dir, const PlotRequest& options,
                      std::ostream& out);

// Reads an axis folder's tables into plot data (throws InputError as above). `out_notes`,
// when given, receives remarks such as a roots.csv without the mode column.
render::RootPlotData read_axis_plot_data(const std::filesystem::path& axis_dir,
                                         std::ostream* out_notes = nullptr);

}  // namespace kytoon::app
