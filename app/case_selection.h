// Several cases in one input (a scenario's [[case]] tables, a deck's stacked identification
// cards and groups, the case folders of a sweep or simulation result): the names of their
// folders, the choice of one case or all of them by `--case N|TITLE|all`, and the index
// summary.json of a result with one folder per case (docs/outputs.md).
#pragma once

#include <cstddef>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "app/case_config.h"

namespace kytoon::app {

// Longest slug of a case title, characters.
inline constexpr std::size_t kMaxSlugLength = 40;

// The title as a folder name: lower-case ASCII letters and digits kept (upper-case ASCII
// letters lowered), every other run of characters one '-', no '-' at either end, at most
// kMaxSlugLength characters ("Short cable (30 m)" -> "short-cable-30-m"). Empty if the title
// has no ASCII letter or digit.
std::string case_slug(std::string_view title);

// The folder of case `number` (1-based): "case-N-<slug>", or "case-N" for an empty slug.
std::string case_folder_name(std::size_t number, std::string_view title);

// The case number of a folder named by case_folder_name (also the "case-N" of earlier
// versions); nothing for any other name.
std::optional<std::size_t> case_folder_number(std::string_view folder);

// What identifies a case to a user.
struct CaseLabel {
  std::string title;
  std::string source;  // the file the case came from
  int line = 0;        // its line there (0: unknown)
  std::string folder;  // of a result: the case's folder relative to the result ("" for the
                       // result itself)
};
std::vector<CaseLabel> case_labels(const std::vector<CaseConfig>& cases);

// The cases as a list for messages: a line per case (each starting with a newline) with its
// number, slug and title.
std::string case_listing(const std::vector<CaseLabel>& cases);

// The cases a command runs.
struct CaseChoice {
  bool all = false;                  // --case all: every case, each into its own folder
  std::vector<std::size_t> indices;  // 0-based, in the input's order
  std::string note;                  // the line saying which case a run with several cases
                                     // uses when --case was not given; else empty
};

// `choice` (the value of --case): a case number 1 .. n, a case's title (case-insensitive),
// its slug or its folder name, or "all"; nothing: case 1 (with a note when there are
// several). `input` names the input in messages. Throws InputError (command line, --case)
// for anything else, listing the cases (number, slug, title).
CaseChoice choose_cases(const std::vector<CaseLabel>& cases, const std::optional<std::string>& choice,
                        const std::string& input);

// One entry of the index of a result with case folders: folder, title, source, line.
nlohmann::json case_index_entry(const std::string& folder, const CaseLabel& label);

// Writes the index `dir`/summary.json: {"cases": entries}.
void write_case_index(const std::filesystem::path& dir, const nlohmann::json& entries);

// The cases of a result folder of kytoon sweep or simulate (written with case folders):
// the entries of its index summary.json, each folder checked to exist, or, for a folder
// without an index, one case (folder "") titled by its summary.json's case title when it
// has one. Throws InputError naming the index if it is malformed.
std::vector<CaseLabel> result_cases(const std::filesystem::path& dir);

}  // namespace kytoon::app
