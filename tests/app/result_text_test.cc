// The text of the result files as written directly (app/number_text.h, app/json_writer.h,
// summary_text, CsvTable) against the libraries whose text they reproduce: fmt's "{}" for the
// tables' numbers, nlohmann::json's dump(2) for the summaries. Every comparison is of exact
// text (no tolerance): the files are a contract and must not change by a byte.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <string>
#include <unistd.h>

#include "app/input_text.h"
#include "app/json_writer.h"
#include "app/namelist_deck.h"
#include "app/number_text.h"
#include "app/output_files.h"
#include "app/scenario_file.h"
#include "app/sweep_command.h"
#include "app/sweep_report.h"
#include "linear/mode_tracking.h"
#include "models/errors.h"

namespace {

using namespace kytoon;
namespace fs = std::filesystem;

std::string shortest(double x) {
  char buf[app::kNumberTextBytes];
  return std::string(buf, app::write_shortest(buf, x));
}

std::string json_number(double x) {
  char buf[app::kNumberTextBytes];
  return std::string(buf, app::write_json_number(buf, x));
}

// Values at the edges of the formats: zero and its sign, the bounds of the fixed notation
// (1e-4 .. 1e16), subnormals, the extremes, integers of 15 to 17 digits, every power of ten.
std::vector<double> edge_values() {
  std::vector<double> v = {0.0, -0.0, 1.0, -1.0, 0.1, 0.2, 0.3, 1.0 / 3.0, 2.0 / 3.0,
                           1e-4, 9.9999e-5, 1e-5, 0.00012345, 1e15, 9.999999999999998e15,
                           1e16, 1.2345e16, 123456789012345678.0, 4503599627370496.0,
                           9007199254740993.0, 100.0, 1234.5, 1e21, 1e22, 1e23, 5e-324,
                           2.2250738585072014e-308, 2.225073858507201e-308,
                           std::numeric_limits<double>::max(),
                           std::numeric_limits<double>::lowest(),
                           std::numeric_limits<double>::min(),
                           std::numeric_limits<double>::denorm_min(),
                           std::numeric_limits<double>::epsilon(), 0.693147180559945,
                           57.29577951308232, 2.0 * 3.141592653589793};
  for (int e = -324; e <= 308; ++e) {
    const double p = std::pow(10.0, e);
    for (double m : {1.0, 1.5, 9.999999, 3.0, 7.25}) v.push_back(m * p), v.push_back(-m * p);
  }
  for (std::int64_t n = 1; n < 1000000000000000000; n *= 7) v.push_back(static_cast<double>(n));
  std::erase_if(v, [](double x) { return !std::isfinite(x); });  // 9.999999e308 overflows
  return v;
}

// Finite doubles of every exponent (random bit patterns) and short decimals like a table's
// (a few digits times a power of ten), both signs.
std::vector<double> random_values(std::size_t count) {
  std::mt19937_64 gen(20240613);
  std::uniform_int_distribution<std::uint64_t> bits;
  std::uniform_int_distribution<int> digits(1, 17), exponent(-30, 30);
  std::vector<double> v;
  v.reserve(2 * count);
  while (v.size() < count) {
    const double x = std::bit_cast<double>(bits(gen));
    if (std::isfinite(x)) v.push_back(x);
  }
  for (std::size_t i = 0; i < count; ++i) {
    const int d = digits(gen);
    const auto m = static_cast<double>(bits(gen) % static_cast<std::uint64_t>(std::pow(10.0, d)));
    v.push_back((i % 2 ? -1.0 : 1.0) * std::stod(fmt::format("{}e{}", m, exponent(gen))));
  }
  return v;
}

TEST(ResultText, ShortestNumberIsFmtsText) {
  for (const double x : edge_values()) ASSERT_EQ(shortest(x), fmt::format("{}", x)) << x;
  for (const double x : random_values(400000)) ASSERT_EQ(shortest(x), fmt::format("{}", x)) << x;
}

TEST(ResultText, JsonNumberIsNlohmannsText) {
  for (const double x : edge_values()) ASSERT_EQ(json_number(x), nlohmann::json(x).dump()) << x;
  for (const double x : random_values(100000))
    ASSERT_EQ(json_number(x), nlohmann::json(x).dump()) << x;
  for (const double x : {INFINITY, -INFINITY, NAN}) EXPECT_EQ(json_number(x), "null");
}

TEST(ResultText, IntegerIsDecimal) {
  std::mt19937_64 gen(5);
  std::vector<std::int64_t> v = {0, 1, -1, 9, 10, 99, 100, std::numeric_limits<std::int64_t>::max(),
                                 std::numeric_limits<std::int64_t>::min()};
  for (int i = 0; i < 10000; ++i) v.push_back(static_cast<std::int64_t>(gen()) >> (i % 63));
  char buf[app::kNumberTextBytes];
  for (const auto n : v) ASSERT_EQ(std::string(buf, app::write_integer(buf, n)), std::to_string(n));
}

// Writes `j` through JsonWriter, as the summaries do: objects member by member in their
// (sorted) order, arrays element by element, scalars by their kind; some parts whole as values.
void write_through(app::JsonWriter& w, const nlohmann::json& j, std::mt19937& gen) {
  if (gen() % 8 == 0) {
    w.value(j);
    return;
  }
  switch (j.type()) {
    case nlohmann::json::value_t::object:
      w.begin_object();
      for (const auto& [k, v] : j.items()) {
        w.key(k);
        write_through(w, v, gen);
      }
      w.end_object();
      break;
    case nlohmann::json::value_t::array:
      w.begin_array();
      for (const auto& v : j) write_through(w, v, gen);
      w.end_array();
      break;
    case nlohmann::json::value_t::string: w.string(j.get<std::string>()); break;
    case nlohmann::json::value_t::boolean: w.boolean(j.get<bool>()); break;
    case nlohmann::json::value_t::number_float: w.number(j.get<double>()); break;
    case nlohmann::json::value_t::number_integer:
    case nlohmann::json::value_t::number_unsigned: w.integer(j.get<std::int64_t>()); break;
    default: w.null(); break;
  }
}

// A random document: nested objects and arrays (some empty), strings with quotes,
// backslashes, control characters and UTF-8, numbers of every kind, booleans, nulls.
nlohmann::json random_json(std::mt19937& gen, int depth) {
  const auto pick = [&](unsigned n) { return static_cast<unsigned>(gen() % n); };
  const auto text = [&] {
    static const std::vector<std::string> pieces = {"a", "mode", "lat-2", "\"", "\\", "\n",
                                                    "\t", std::string(1, '\x01'), "\x1f", "/",
                                                    "\xc3\xa9", "\xe2\x82\xac", " ", "x,y", "\x7f"};
    std::string s;
    for (unsigned i = pick(6); i > 0; --i) s += pieces[pick(static_cast<unsigned>(pieces.size()))];
    return s;
  };
  std::uniform_real_distribution<double> real(-1e3, 1e3);
  const unsigned kind = depth > 3 ? 2 + pick(6) : pick(8);
  switch (kind) {
    case 0: {
      nlohmann::json o = nlohmann::json::object();
      for (unsigned i = pick(5); i > 0; --i) o[text() + std::to_string(pick(30))] = random_json(gen, depth + 1);
      return o;
    }
    case 1: {
      nlohmann::json a = nlohmann::json::array();
      for (unsigned i = pick(5); i > 0; --i) a.push_back(random_json(gen, depth + 1));
      return a;
    }
    case 2: return text();
    case 3: return pick(2) == 1;
    case 4: return real(gen) * std::pow(10.0, static_cast<int>(pick(40)) - 20);
    case 5: return static_cast<std::int64_t>(gen()) - static_cast<std::int64_t>(gen());
    case 6: return static_cast<double>(pick(100));  // integral doubles: "3.0"
    default: return nullptr;
  }
}

TEST(ResultText, JsonWriterIsNlohmannsDump) {
  std::mt19937 gen(17);
  for (int i = 0; i < 3000; ++i) {
    const nlohmann::json j = random_json(gen, 0);
    std::string out;
    app::JsonWriter w(out);
    write_through(w, j, gen);
    ASSERT_EQ(out, j.dump(2)) << j.dump();
  }
  // A string that is not UTF-8 is refused as nlohmann refuses it.
  std::string out;
  app::JsonWriter w(out);
  EXPECT_THROW(w.string("bad \xff byte"), nlohmann::json::type_error);
}

// What `kytoon sweep` hands to the writers for the first case of `input` (the 1973 model),
// with `sets` applied.
app::CaseRun sweep_run(const std::string& input, const std::vector<std::string>& sets) {
  app::CaseConfig c = app::load_input(std::string(KYTOON_SOURCE_DIR) + "/scenarios/" + input).at(0);
  for (const auto& s : sets) app::apply_parameter_override(s, c);
  return app::sweep_report_case(std::move(c));
}

// The summaries as written are the dump of the summaries as json values: of the report's
// sample (both axes: the case's and each axis's), of 1000 speeds, and of a case with an
// unstable range and invalid regions (CLC = 30).
TEST(ResultText, SummaryTextIsTheDumpOfTheSummary) {
  const std::vector<std::string> thousand = {"VMIN=1.", "NVEL=1000", "DELV=.05"};
  std::vector<std::string> clc = thousand;
  clc.push_back("CLC=30.");
  for (const auto& [input, sets] :
       std::vector<std::pair<std::string, std::vector<std::string>>>{
           {"lrc-reference.toml", {}},
           {"lrc-longitudinal.deck", thousand},
           {"lrc-lateral.deck", thousand},
           {"lrc-longitudinal.deck", clc}}) {
    const app::CaseRun run = sweep_run(input, sets);
    ASSERT_FALSE(run.margins.empty());
    EXPECT_EQ(app::summary_text(run, nullptr), app::case_summary(run, nullptr).dump(2) + "\n")
        << input;
    for (const auto& ax : run.sweep.axes)
      EXPECT_EQ(app::summary_text(run, &ax.axis), app::case_summary(run, &ax.axis).dump(2) + "\n")
          << input;
  }
}

class ResultFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           fmt::format("kytoon-result-text-{}-{}", ::getpid(),
                       ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  static std::string slurp(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
  }
  fs::path dir_;
};

// A column that repeats or negates its value, cells longer than the buffer's slack, empty cells: the
// text is that of fmt's "{}" for each number, whatever was written before it.
TEST_F(ResultFiles, TableTextIsFmtsForEveryCell) {
  const fs::path file = dir_ / "t.csv";
  std::string expected = "V,x,name\n";
  const std::string long_text(10000, 'n');
  {
    app::CsvTable t(file, {"V", "x", "name"});
    const auto values = random_values(20000);
    for (std::size_t i = 0; i < values.size(); ++i) {
      const double V = static_cast<double>(i / 7) * 0.05 + 1.0;  // repeated 7 times
      // new, negated (as the roots of a complex pair), repeated, then changed
      const double x = i % 5 == 0 ? values[i] : i % 5 == 1 ? -values[i - 1] : 0.25;
      const std::string name = i % 997 == 0 ? long_text : i % 3 == 0 ? "" : "lat-2";
      t.number(V).number(x).text(name);
      t.end_row();
      expected += fmt::format("{},{},{}\n", V, x, name);
    }
    t.write();
  }
  EXPECT_EQ(slurp(file), expected);
}

// A non-finite number is refused, naming the file, the column and the row's first cell.
TEST_F(ResultFiles, NonFiniteNumberNamesFileRowAndColumn) {
  const fs::path file = dir_ / "roots.csv";
  try {
    app::CsvTable t(file, {"V", "re", "im"});
    t.number(2.5).number(-0.125).number(1.0).end_row();
    t.number(-2.5).number(-0.125).number(INFINITY);  // the row's key is the negated 2.5
    FAIL() << "an infinite number was written";
  } catch (const NumericalError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("roots.csv"), std::string::npos) << what;
    EXPECT_NE(what.find("column im at V = -2.5 is"), std::string::npos) << what;
  }
  EXPECT_FALSE(fs::exists(file));
}

}  // namespace
