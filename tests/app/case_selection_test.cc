// Case folders and the choice of cases (app/case_selection.h): the slug of a title, the
// folder names and their numbers, --case by number, title, slug, folder name or all, and the
// index of a result's case folders.
#include "app/case_selection.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "models/errors.h"
#include "support/temp_dir.h"

namespace kytoon::app {
namespace {

namespace fs = std::filesystem;

TEST(CaseSelection, SlugOfATitle) {
  EXPECT_EQ(case_slug("Short cable (30 m)"), "short-cable-30-m");
  EXPECT_EQ(case_slug("  --LRC balloon -- reference configuration!! "),
            "lrc-balloon-reference-configuration");
  EXPECT_EQ(case_slug("LRC - case 2"), "lrc-case-2");
  // Anything but ASCII letters and digits separates, UTF-8 included.
  EXPECT_EQ(case_slug("Ballon captif \xC3\xA9t\xC3\xA9 2"), "ballon-captif-t-2");
  EXPECT_EQ(case_slug("***"), "");
  EXPECT_EQ(case_slug(""), "");
  // At most 40 characters, and no '-' where the cut falls.
  const std::string deck = "LONGITUDINAL STABILITY OF TETHERED BALLOON - LRC BALLOON-REFERENCE";
  EXPECT_EQ(case_slug(deck), "longitudinal-stability-of-tethered-ballo");
  EXPECT_EQ(case_slug(deck).size(), kMaxSlugLength);
  EXPECT_EQ(case_slug("abcdefghij abcdefghij abcdefghij abcdefg hij"),
            "abcdefghij-abcdefghij-abcdefghij-abcdefg");
  EXPECT_EQ(case_slug("abcdefghij abcdefghij abcdefghij abcdefghi j"),
            "abcdefghij-abcdefghij-abcdefghij-abcdefg");
  EXPECT_EQ(case_slug("abcdefghij abcdefghij abcdefghij abcdef ghij"),
            "abcdefghij-abcdefghij-abcdefghij-abcdef");
}

TEST(CaseSelection, FolderNamesAndTheirNumbers) {
  EXPECT_EQ(case_folder_name(2, "Short cable (30 m)"), "case-2-short-cable-30-m");
  EXPECT_EQ(case_folder_name(12, "!!"), "case-12");
  EXPECT_EQ(case_folder_number("case-2-short-cable-30-m"), 2u);
  EXPECT_EQ(case_folder_number("case-12"), 12u);  // also the folders of earlier versions
  for (const char* other : {"case-", "case-x", "case-02", "case-2-", "case-2-Short", "case-2--a",
                            "lateral", "case-1234567890"})
    EXPECT_FALSE(case_folder_number(other).has_value()) << other;
}

std::vector<CaseLabel> three() {
  return {{"Reference cable", "s.toml", 13, ""},
          {"Short cable (30 m)", "s.toml", 16, ""},
          {"Long cable, 120 m", "s.toml", 20, ""}};
}

TEST(CaseSelection, ChoiceByNumberTitleSlugFolderOrAll) {
  const auto cases = three();
  const auto pick = [&](const std::string& s) { return choose_cases(cases, s, "s.toml").indices; };
  EXPECT_EQ(pick("2"), std::vector<std::size_t>{1});
  EXPECT_EQ(pick("short CABLE (30 m)"), std::vector<std::size_t>{1});
  EXPECT_EQ(pick("  Long cable, 120 m "), std::vector<std::size_t>{2});
  EXPECT_EQ(pick("long-cable-120-m"), std::vector<std::size_t>{2});
  EXPECT_EQ(pick("case-1-reference-cable"), std::vector<std::size_t>{0});
  const CaseChoice all = choose_cases(cases, std::string("ALL"), "s.toml");
  EXPECT_TRUE(all.all);
  EXPECT_EQ(all.indices, (std::vector<std::size_t>{0, 1, 2}));
  EXPECT_TRUE(all.note.empty());
  // No choice: case 1, said once.
  const CaseChoice first = choose_cases(cases, std::nullopt, "s.toml");
  EXPECT_EQ(first.indices, std::vector<std::size_t>{0});
  EXPECT_EQ(first.note,
            "s.toml has 3 cases; using case 1 'Reference cable' (choose with --case N|TITLE|all)");
  EXPECT_TRUE(choose_cases({cases[0]}, std::nullopt, "one.toml").note.empty());
}

TEST(CaseSelection, AnythingElseListsTheCases) {
  auto cases = three();
  for (const char* bad : {"0", "4", "99999999999", "medium", "", "case-2"}) {
    try {
      choose_cases(cases, std::string(bad), "s.toml");
      FAIL() << "accepted '" << bad << "'";
    } catch (const InputError& e) {
      EXPECT_EQ(e.key(), "--case");
      const std::string what = e.what();
      EXPECT_NE(what.find("the cases of s.toml (number, slug, title):"), std::string::npos) << what;
      EXPECT_NE(what.find("\n    2  short-cable-30-m  'Short cable (30 m)'"), std::string::npos) << what;
    }
  }
  // Two cases of one title (a deck's repeated identification card): the number decides.
  cases[2].title = cases[1].title;
  try {
    choose_cases(cases, std::string("short-cable-30-m"), "s.toml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("names cases 2 and 3: give the number"), std::string::npos)
        << e.what();
  }
}

TEST(CaseSelection, TheIndexOfAResult) {
  testing::TempDir tmp;
  const fs::path dir = tmp.path() / "res";
  fs::create_directories(dir / "case-1-a");
  fs::create_directories(dir / "case-2-b");
  nlohmann::json entries = nlohmann::json::array();
  entries.push_back(case_index_entry("case-1-a", {"A", "s.toml", 3, ""}));
  entries.push_back(case_index_entry("case-2-b", {"B", "s.toml", 7, ""}));
  write_case_index(dir, entries);
  const auto cases = result_cases(dir);
  ASSERT_EQ(cases.size(), 2u);
  EXPECT_EQ(cases[1].folder, "case-2-b");
  EXPECT_EQ(cases[1].title, "B");
  EXPECT_EQ(cases[1].line, 7);
  // A result of one case: itself, titled by its summary.
  fs::create_directories(tmp.path() / "one");
  std::ofstream(tmp.path() / "one" / "summary.json") << R"({"case": {"title": "T"}})";
  const auto one = result_cases(tmp.path() / "one");
  ASSERT_EQ(one.size(), 1u);
  EXPECT_EQ(one[0].folder, "");
  EXPECT_EQ(one[0].title, "T");
  // An index never points out of its result.
  for (const char* folder : {"../res", "/tmp", "missing", ".."}) {
    nlohmann::json bad = nlohmann::json::array();
    bad.push_back({{"folder", folder}, {"title", "x"}});
    write_case_index(dir, bad);
    EXPECT_THROW(result_cases(dir), InputError) << folder;
  }
}

}  // namespace
}  // namespace kytoon::app
