// The plot of a parameter study (study.png, study.svg; render/chart.h): each result column
// to draw in its own panel, against the parameter along x, one curve per value of a second
// parameter; for a study with random draws, the distribution of each result (a histogram
// with its mean and standard deviation).
#pragma once

#include <filesystem>
#include <string>

#include "app/csv_file.h"
#include "app/study_file.h"

namespace kytoon::app {

// The result columns a study draws when its [plot] names none: the critical speed of each
// axis, the fitted growth rate of each checked speed, the RMS pitch of a simulation.
std::vector<std::string> default_plot_results(const StudyDefinition& study,
                                              const std::vector<std::string>& columns);

// Writes stem.png and stem.svg from the rows of study.csv. Returns "" when written, else why
// nothing was drawn (no numeric result, an x parameter that is not a number); throws
// InputError for a [plot] result that is not a column of the study.
std::string write_study_plot(const StudyDefinition& study, const CsvFile& table,
                             const std::filesystem::path& stem);

}  // namespace kytoon::app
