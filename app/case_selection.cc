#include "app/case_selection.h"

#include <algorithm>
#include <fmt/format.h>
#include <system_error>

#include "app/output_files.h"
#include "models/errors.h"

namespace kytoon::app {

namespace fs = std::filesystem;

namespace {

bool is_ascii_alnum(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9');
}

std::string ascii_lower(std::string_view s) {
  std::string out(s);
  for (char& c : out)
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  return out;
}

std::string_view trimmed(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

// "1, 2 and 3".
std::string number_list(const std::vector<std::size_t>& indices) {
  std::string s;
  for (std::size_t i = 0; i < indices.size(); ++i)
    s += fmt::format("{}{}", i == 0 ? "" : i + 1 == indices.size() ? " and " : ", ", indices[i] + 1);
  return s;
}

}  // namespace

std::string case_listing(const std::vector<CaseLabel>& cases) {
  std::size_t width = 0;
  for (const auto& c : cases) width = std::max(width, case_slug(c.title).size());
  std::string s;
  for (std::size_t i = 0; i < cases.size(); ++i)
    s += fmt::format("\n  {:>3}  {:<{}}  '{}'", i + 1, case_slug(cases[i].title), width, cases[i].title);
  return s;
}

std::string case_slug(std::string_view title) {
  std::string slug;
  bool gap = false;
  for (const char c : title) {
    if (is_ascii_alnum(c)) {
      if (gap && !slug.empty()) slug += '-';
      gap = false;
      slug += (c >= 'A' && c <= 'Z') ? static_cast<char>(c - 'A' + 'a') : c;
    } else {
      gap = true;
    }
  }
  if (slug.size() > kMaxSlugLength) slug.resize(kMaxSlugLength);
  while (!slug.empty() && slug.back() == '-') slug.pop_back();
  return slug;
}

std::string case_folder_name(std::size_t number, std::string_view title) {
  const std::string slug = case_slug(title);
  return slug.empty() ? fmt::format("case-{}", number) : fmt::format("case-{}-{}", number, slug);
}

std::optional<std::size_t> case_folder_number(std::string_view folder) {
  if (folder.substr(0, 5) != "case-") return std::nullopt;
  folder.remove_prefix(5);
  const std::size_t end = std::min(folder.find('-'), folder.size());
  const std::string_view digits = folder.substr(0, end);
  if (digits.empty() || digits.size() > 9 || digits.front() == '0' ||
      !std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; }))
    return std::nullopt;
  if (end < folder.size()) {  // "-<slug>": what case_slug() writes
    const std::string_view slug = folder.substr(end + 1);
    if (slug.empty() || case_slug(slug) != slug) return std::nullopt;
  }
  return static_cast<std::size_t>(std::stoul(std::string(digits)));
}

std::vector<CaseLabel> case_labels(const std::vector<CaseConfig>& cases) {
  std::vector<CaseLabel> out;
  for (const auto& c : cases) out.push_back({c.title, c.source, c.line, ""});
  return out;
}

CaseChoice choose_cases(const std::vector<CaseLabel>& cases, const std::optional<std::string>& choice,
                        const std::string& input) {
  CaseChoice out;
  const std::size_t n = cases.size();
  if (n == 0) throw InputError(input, 0, "", "holds no case");
  if (!choice) {
    out.indices = {0};
    if (n > 1)
      out.note = fmt::format("{} has {} cases; using case 1 '{}' (choose with --case N|TITLE|all)",
                             input, n, cases[0].title);
    return out;
  }
  const std::string given(trimmed(*choice));
  const auto refuse = [&](const std::string& what) -> CaseChoice {
    throw InputError("command line", 0, "--case",
                     fmt::format("{}; the cases of {} (number, slug, title):{}", what, input,
                                 case_listing(cases)));
  };
  if (ascii_lower(given) == "all") {
    out.all = true;
    for (std::size_t i = 0; i < n; ++i) out.indices.push_back(i);
    return out;
  }
  if (!given.empty() && std::all_of(given.begin(), given.end(), [](char c) { return c >= '0' && c <= '9'; })) {
    const std::size_t k = given.size() <= 9 ? std::stoul(given) : 0;
    if (k < 1 || k > n)
      return refuse(fmt::format("case {} does not exist: expected a number from 1 to {}", given, n));
    out.indices = {k - 1};
    return out;
  }
  // The title as written (case-insensitive), else the slug, else the folder name.
  const std::string lowered = ascii_lower(given);
  std::vector<std::size_t> matches;
  const auto match = [&](auto&& same) {
    if (!matches.empty()) return;
    for (std::size_t i = 0; i < n; ++i)
      if (same(i)) matches.push_back(i);
  };
  match([&](std::size_t i) { return ascii_lower(trimmed(cases[i].title)) == lowered; });
  match([&](std::size_t i) {
    const std::string slug = case_slug(cases[i].title);
    return !slug.empty() && slug == lowered;
  });
  match([&](std::size_t i) { return case_folder_name(i + 1, cases[i].title) == lowered; });
  if (matches.empty())
    return refuse(fmt::format("no case '{}': expected a case number 1 .. {}, a case's title or "
                              "slug, or all",
                              given, n));
  if (matches.size() > 1)
    return refuse(fmt::format("'{}' names cases {}: give the number", given, number_list(matches)));
  out.indices = matches;
  return out;
}

nlohmann::json case_index_entry(const std::string& folder, const CaseLabel& label) {
  return {{"folder", folder}, {"title", label.title}, {"source", label.source}, {"line", label.line}};
}

void write_case_index(const fs::path& dir, const nlohmann::json& entries) {
  write_text_file(dir / "summary.json", nlohmann::json{{"cases", entries}}.dump(2) + "\n");
}

std::vector<CaseLabel> result_cases(const fs::path& dir) {
  const fs::path index = dir / "summary.json";
  std::error_code ec;
  if (!fs::is_regular_file(index, ec)) return {CaseLabel{}};
  const nlohmann::json j =
      read_result_json(index, "summary.json", "the summary of a `kytoon sweep` or `kytoon simulate` result");
  if (!j.is_object() || !j.contains("cases")) {
    CaseLabel one;
    if (j.is_object() && j.contains("case") && j["case"].is_object() &&
        j["case"].contains("title") && j["case"]["title"].is_string())
      one.title = j["case"]["title"].get<std::string>();
    return {one};
  }
  const nlohmann::json& cases = j["cases"];
  if (!cases.is_array() || cases.empty())
    throw InputError(index.string(), 0, "cases", "expected the list of the result's case folders");
  std::vector<CaseLabel> out;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const nlohmann::json& e = cases[i];
    const std::string key = fmt::format("cases[{}]", i);
    if (!e.is_object() || !e.contains("folder") || !e["folder"].is_string())
      throw InputError(index.string(), 0, key + ".folder", "expected the name of a case folder");
    CaseLabel c;
    c.folder = e["folder"].get<std::string>();
    // A plain folder name inside the result: the index never points elsewhere.
    const fs::path folder(c.folder);
    if (c.folder.empty() || folder.has_parent_path() || c.folder == "." || c.folder == ".." ||
        !fs::is_directory(dir / folder, ec))
      throw InputError(index.string(), 0, key + ".folder",
                       fmt::format("expected the name of a case folder in {}, got '{}'",
                                   dir.string(), c.folder));
    if (e.contains("title") && e["title"].is_string()) c.title = e["title"].get<std::string>();
    if (e.contains("source") && e["source"].is_string()) c.source = e["source"].get<std::string>();
    if (e.contains("line") && e["line"].is_number_integer()) c.line = e["line"].get<int>();
    out.push_back(std::move(c));
  }
  return out;
}

}  // namespace kytoon::app
