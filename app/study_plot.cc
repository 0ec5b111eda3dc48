#include "app/study_plot.h"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <map>

#include "models/balloon_parameters.h"
#include "models/errors.h"
#include "render/chart.h"

namespace kytoon::app {

namespace {

// The numbers of a column (NaN where a cell is empty: no value, or a failed case).
std::vector<double> column_numbers(const CsvFile& t, std::size_t col) {
  std::vector<double> out;
  for (const auto& r : t.rows) {
    const std::string& s = r[col];
    char* end = nullptr;
    const double x = s.empty() ? NAN : std::strtod(s.c_str(), &end);
    out.push_back(!s.empty() && end && *end == '\0' ? x : NAN);
  }
  return out;
}

// A readable axis label of a result column: "longitudinal.critical_speed" -> "longitudinal
// critical speed (m/s)".
std::string result_label(const std::string& column) {
  std::string s = column;
  std::replace(s.begin(), s.end(), '_', ' ');
  std::replace(s.begin(), s.end(), '.', ' ');
  const auto ends = [&](const char* tail) {
    const std::string t(tail);
    return column.size() >= t.size() && column.compare(column.size() - t.size(), t.size(), t) == 0;
  };
  if (ends("critical_speed") || ends("least_stable_V")) return s + " (m/s)";
  if (ends("_re")) return s + " (1/s)";
  if (ends("_im")) return s + " (rad/s)";
  if (column.find("_deg.") != std::string::npos) return s + " (deg)";
  if (column.find("tension") != std::string::npos) return s + " (N)";
  return s;
}

// A parameter with its unit: "CLC (m)".
std::string parameter_label(const StudyParameter& p) {
  if (p.namelist)
    if (const auto* info = models::find_parameter(p.name); info && info->unit != "-")
      return fmt::format("{} ({})", p.name, info->unit);
  return p.name;
}

// Why a result cell may be empty.
std::string missing_reason(const std::string& column) {
  if (column.find("critical") != std::string::npos)
    return "no branch becomes unstable within the sweep's speeds, or the case failed";
  return "the case failed, or the quantity has no value there";
}

}  // namespace

std::vector<std::string> default_plot_results(const StudyDefinition& study,
                                              const std::vector<std::string>& columns) {
  std::vector<std::string> out;
  const auto tail = [](const std::string& c, const std::string& t) {
    return c.size() >= t.size() && c.compare(c.size() - t.size(), t.size(), t) == 0;
  };
  for (const auto& c : columns) {
    switch (study.compute.kind) {
      case StudyCompute::Kind::critical_speeds:
        if (tail(c, ".critical_speed")) out.push_back(c);
        break;
      case StudyCompute::Kind::crosscheck:
        if (tail(c, ".fitted_re")) out.push_back(c);
        break;
      case StudyCompute::Kind::simulation:
        if (c == "pitch_deg.rms") out.push_back(c);
        break;
    }
  }
  return out;
}

std::string write_study_plot(const StudyDefinition& study, const CsvFile& t,
                             const std::filesystem::path& stem) {
  std::vector<std::string> results =
      study.plot.results.empty() ? default_plot_results(study, t.header) : study.plot.results;
  std::vector<std::size_t> cols;
  for (const auto& r : results) {
    const std::size_t c = t.column(r);
    if (c >= t.header.size())
      throw InputError(study.file, 0, "plot.results",
                       fmt::format("'{}' is not a column of study.csv ({})", r,
                                   fmt::join(t.header, ", ")));
    cols.push_back(c);
  }
  if (cols.empty()) return "no result to draw";
  bool random = false;
  for (const auto& p : study.parameters) random = random || p.draw.has_value();

  render::Figure fig;
  fig.title = study.title;
  const std::size_t n = t.rows.size();
  if (random) {
    // The distribution of each result over the draws.
    fig.subtitle = n == study.samples
                       ? fmt::format("{} cases: random draws (seed {})", n, study.seed)
                       : fmt::format("{} cases: {} random draws at each of {} grid points (seed {})",
                                     n, study.samples, n / study.samples, study.seed);
    for (std::size_t k = 0; k < cols.size(); ++k) {
      std::vector<double> v;
      for (double x : column_numbers(t, cols[k]))
        if (std::isfinite(x)) v.push_back(x);
      render::Panel p;
      p.x.label = result_label(results[k]);
      p.y = {"cases", std::nullopt, 6, true};
      p.y.range = std::nullopt;
      if (v.empty()) {
        p.caption = fmt::format("{}: no case has a value", results[k]);
        p.x.range = render::Range{0, 1};
        p.y.range = render::Range{0, 1};
        fig.panels.push_back(std::move(p));
        continue;
      }
      double mean = 0;
      for (double x : v) mean += x;
      mean /= static_cast<double>(v.size());
      double var = 0;
      for (double x : v) var += (x - mean) * (x - mean);
      const double sd = v.size() > 1 ? std::sqrt(var / static_cast<double>(v.size() - 1)) : 0.0;
      const auto [lo_it, hi_it] = std::minmax_element(v.begin(), v.end());
      double lo = *lo_it, hi = *hi_it;
      if (!(hi > lo)) {
        lo -= 0.5;
        hi += 0.5;
      }
      // Bins: about the square root of the count, 5 .. 40.
      const int bins = std::clamp(static_cast<int>(std::lround(std::sqrt(static_cast<double>(v.size())))), 5, 40);
      const double w = (hi - lo) / bins;
      std::vector<double> count(static_cast<std::size_t>(bins), 0.0);
      for (double x : v)
        count[static_cast<std::size_t>(std::clamp(static_cast<int>((x - lo) / w), 0, bins - 1))] += 1;
      render::Series s;
      s.name = "";
      s.colour = render::series_colour(0);
      s.x.push_back(lo);
      s.y.push_back(0);
      for (int b = 0; b < bins; ++b) {
        s.x.push_back(lo + b * w);
        s.y.push_back(count[static_cast<std::size_t>(b)]);
        s.x.push_back(lo + (b + 1) * w);
        s.y.push_back(count[static_cast<std::size_t>(b)]);
      }
      s.x.push_back(hi);
      s.y.push_back(0);
      p.series.push_back(std::move(s));
      p.rules.push_back({true, mean, render::kUnstableTint, 1.6, {6, 4}});
      p.caption = fmt::format("{}: {} of {} cases with a value; mean {:.4g}, standard deviation "
                              "{:.3g}, range {:.4g} .. {:.4g} (dashed: the mean)",
                              results[k], v.size(), n, mean, sd, *lo_it, *hi_it);
      fig.panels.push_back(std::move(p));
    }
    fig.share_x = false;
    fig.legend_place = render::LegendPlace::none;
  } else {
    // Each result against the x parameter, a curve per value of the series parameter.
    std::size_t xi = study.parameters.size(), si = study.parameters.size();
    for (std::size_t j = 0; j < study.parameters.size(); ++j) {
      if (study.plot.x.empty() ? xi == study.parameters.size() : study.parameters[j].name == study.plot.x) xi = j;
    }
    for (std::size_t j = 0; j < study.parameters.size(); ++j)
      if (j != xi && (study.plot.series.empty() ? si == study.parameters.size()
                                                 : study.parameters[j].name == study.plot.series))
        si = j;
    const auto& px = study.parameters[xi];
    if (!std::holds_alternative<double>(px.values.front()))
      return fmt::format("the parameter along x, {}, is not a number", px.name);
    const std::vector<double> x = column_numbers(t, 1 + xi);
    std::vector<std::string> series_key(n);
    std::vector<std::string> order;
    if (si < study.parameters.size())
      for (std::size_t r = 0; r < n; ++r) {
        series_key[r] = t.rows[r][1 + si];
        if (std::find(order.begin(), order.end(), series_key[r]) == order.end())
          order.push_back(series_key[r]);
      }
    if (order.empty()) order.push_back("");
    fig.subtitle = fmt::format("{} cases; {} along x{}", n, px.name,
                               si < study.parameters.size()
                                   ? fmt::format(", a curve for each {}", study.parameters[si].name)
                                   : "");
    for (std::size_t k = 0; k < cols.size(); ++k) {
      const std::vector<double> y = column_numbers(t, cols[k]);
      render::Panel p;
      p.x.label = parameter_label(px);
      p.y.label = result_label(results[k]);
      for (std::size_t g = 0; g < order.size(); ++g) {
        std::vector<std::pair<double, double>> pts;
        for (std::size_t r = 0; r < n; ++r)
          if (series_key[r] == order[g]) pts.push_back({x[r], y[r]});
        std::stable_sort(pts.begin(), pts.end(),
                         [](const auto& a, const auto& b) { return a.first < b.first; });
        render::Series s;
        s.name = order[g].empty() ? "" : fmt::format("{} = {}", study.parameters[si].name, order[g]);
        s.colour = render::series_colour(g);
        s.marker = render::nasa_symbol(static_cast<int>(g) + 1);
        s.marker_size = 9;
        for (const auto& [a, b] : pts) {
          s.x.push_back(a);
          s.y.push_back(b);
        }
        p.series.push_back(std::move(s));
      }
      const auto missing = static_cast<std::size_t>(
          std::count_if(y.begin(), y.end(), [](double v) { return !std::isfinite(v); }));
      if (missing == n) {
        p.caption = fmt::format("{}: no case has a value", results[k]);
        p.y.range = render::Range{0, 1};
      } else if (missing > 0) {
        p.caption = fmt::format("{}: {} of {} cases without a value (a gap: {})", results[k],
                                missing, n, missing_reason(results[k]));
      }
      fig.panels.push_back(std::move(p));
    }
    fig.share_x = true;
    if (order.size() <= 1) fig.legend_place = render::LegendPlace::none;
  }
  fig.height = std::clamp(360 + 360 * static_cast<int>(fig.panels.size()), 700, 1800);
  render::write_figure(fig, stem);
  return "";
}

}  // namespace kytoon::app
