// Tests which shared libraries a kytoon process loads (the dynamic loader's own account,
// LD_DEBUG=files): a command that draws nothing loads none of the drawing libraries, and one
// that draws loads them on first use and writes valid images; and a drawing library that
// cannot be used gives the user a message saying what to install.
//
// Why: libOSMesa (with libLLVM, libz3, libicu, libxml2 ...) and libcairo (with fontconfig,
// freetype, X11, xcb ...) used to be linked into the executable, and loading them cost every
// command ~50 ms before main, several times what `kytoon --help` or a sweep needs. They are now
// opened on first use (render/lazy_library.h); a link line that brought one back, or a
// library that depends on them, would be caught here and nowhere else.
//
// And the executable loads no shared C++ library (libstdc++, libgcc_s, fmt, ODE, toml++,
// SUNDIALS): each cost every command about a millisecond in the dynamic loader (symbol
// lookups and relocations before main; `kytoon --version` took ~3.5 ms with them), so they
// are linked into it (KYTOON_STATIC_RUNTIME, top-level CMakeLists.txt) and it needs only C
// libraries.
#include <dlfcn.h>
#include <link.h>
#include <sys/wait.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>

#include "render/png_writer.h"
#include "support/temp_dir.h"

namespace kytoon::app {
namespace {

namespace fs = std::filesystem;

const std::string kExecutable = KYTOON_EXECUTABLE;
const std::string kScenario = std::string(KYTOON_SOURCE_DIR) + "/scenarios/lrc-reference.toml";

// The drawing libraries (libpng: the frames of a movie) and the heavy libraries that only
// they bring in.
constexpr std::array<const char*, 13> kDrawingLibraries = {
    "libcairo",  "libOSMesa", "libpng", "libLLVM", "libglapi", "libfontconfig", "libfreetype",
    "libpixman", "libX11",    "libxcb", "libz3",   "libicu",   "libxml2"};

// The C++ libraries the executable links statically (or compiles in): none of them may be
// loaded as a shared object.
constexpr std::array<const char*, 6> kSharedCppLibraries = {
    "libstdc++", "libgcc_s", "libfmt", "libode", "libtomlplusplus", "libsundials"};

std::string read_file(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// One run of the executable under LD_DEBUG: its exit status, its streams and the loader's
// log (LD_DEBUG_OUTPUT: one file per process).
struct LoaderRun {
  int status = -1;
  std::string out, err, log;

  // The objects the loader loaded (file=NAME lines), and those the executable itself needs
  // (its DT_NEEDED entries: "needed by <executable>").
  std::set<std::string> loaded() const { return names(std::regex(R"(file=(\S+) \[\d+\];)")); }
  std::set<std::string> needed_by_executable() const {
    return names(std::regex(R"(file=(\S+) \[\d+\];\s+needed by (\S+) \[)"), kExecutable);
  }
  // Whether `library` (a prefix of its file name) was loaded by dlopen ("dynamically loaded").
  bool dynamically_loaded(const std::string& library) const {
    return std::regex_search(
        log, std::regex("file=" + library + R"(\S* \[\d+\];\s+dynamically loaded by)"));
  }

 private:
  std::set<std::string> names(const std::regex& re, const std::string& needer = "") const {
    std::set<std::string> found;
    for (auto it = std::sregex_iterator(log.begin(), log.end(), re); it != std::sregex_iterator();
         ++it)
      if (needer.empty() || (*it)[2] == needer) found.insert((*it)[1]);
    return found;
  }
};

std::string joined(const std::set<std::string>& s) {
  std::string r;
  for (const auto& x : s) r += x + " ";
  return r;
}

class StartupLibraries : public ::testing::Test {
 protected:
  // Runs `kytoon args` under LD_DEBUG=files with, before it, the environment `env`.
  LoaderRun run(const std::string& args, const std::string& env = "") {
    const fs::path logs = dir_.path() / ("ld-" + std::to_string(runs_++));
    fs::create_directories(logs);
    const fs::path out = dir_.path() / "o.txt", err = dir_.path() / "e.txt";
    const std::string command = env + " LD_DEBUG=files LD_DEBUG_OUTPUT=" +
                                (logs / "ld").string() + " " + kExecutable + " " + args + " >" +
                                out.string() + " 2>" + err.string();
    LoaderRun r;
    r.status = WEXITSTATUS(std::system(command.c_str()));
    r.out = read_file(out);
    r.err = read_file(err);
    for (const auto& f : fs::directory_iterator(logs)) r.log += read_file(f.path());
    EXPECT_FALSE(r.log.empty()) << "no loader log for: " << command;
    return r;
  }
  // Expects that none of `libraries` (prefixes of file names) was loaded.
  template <class Libraries>
  static void expect_not_loaded(const LoaderRun& r, const Libraries& libraries,
                                const std::string& what) {
    const std::set<std::string> loaded = r.loaded();
    for (const char* lib : libraries)
      for (const auto& name : loaded)
        EXPECT_EQ(name.find(lib), std::string::npos)
            << what << " loaded " << name << "; all it loaded: " << joined(loaded);
  }
  testing::TempDir dir_;
  int runs_ = 0;
};

// None of `libraries` (prefixes of file names) among the executable's DT_NEEDED entries.
template <class Libraries>
void expect_not_needed(const LoaderRun& r, const Libraries& libraries) {
  const std::set<std::string> needed = r.needed_by_executable();
  ASSERT_FALSE(needed.empty()) << r.log;  // libc at least: the log's format is understood
  for (const char* lib : libraries)
    for (const auto& name : needed)
      EXPECT_EQ(name.find(lib), std::string::npos) << "DT_NEEDED " << name << "; all: "
                                                   << joined(needed);
}

TEST_F(StartupLibraries, TheExecutableNeedsNoDrawingLibrary) {
  const LoaderRun r = run("--help");
  ASSERT_EQ(r.status, 0) << r.err;
  expect_not_needed(r, kDrawingLibraries);
  expect_not_loaded(r, kDrawingLibraries, "kytoon --help");
}

// Only where the executable links its C++ libraries statically: a build with
// KYTOON_STATIC_RUNTIME off (the sanitizer builds, whose runtimes need the shared ones) has
// no such property.
#if KYTOON_STATIC_RUNTIME
TEST_F(StartupLibraries, TheExecutableNeedsAndLoadsNoSharedCppLibrary) {
  const LoaderRun r = run("--help");
  ASSERT_EQ(r.status, 0) << r.err;
  expect_not_needed(r, kSharedCppLibraries);
  expect_not_loaded(r, kSharedCppLibraries, "kytoon --help");
}

TEST_F(StartupLibraries, ASweepLoadsNoSharedCppLibrary) {
  const fs::path out = dir_.path() / "sweep";
  const LoaderRun r = run("sweep " + kScenario + " --out " + out.string());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(fs::exists(out / "longitudinal" / "roots.csv"));
  expect_not_loaded(r, kSharedCppLibraries, "kytoon sweep");
}
#endif

TEST_F(StartupLibraries, ASweepWithoutPlotsLoadsNoDrawingLibrary) {
  const fs::path out = dir_.path() / "sweep";
  const LoaderRun r = run("sweep " + kScenario + " --out " + out.string());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(fs::exists(out / "longitudinal" / "roots.csv"));
  expect_not_loaded(r, kDrawingLibraries, "kytoon sweep (no --plots)");
}

TEST_F(StartupLibraries, ASweepWithPlotsLoadsCairoOnFirstUseAndWritesValidImages) {
  const fs::path out = dir_.path() / "sweep";
  const LoaderRun r = run("sweep " + kScenario + " --plots --out " + out.string());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(r.dynamically_loaded("libcairo.so.2")) << joined(r.loaded());
  for (const auto& name : r.loaded()) {  // charts need cairo, not the 3-D renderer
    EXPECT_EQ(name.find("libOSMesa"), std::string::npos) << name;
    EXPECT_EQ(name.find("libLLVM"), std::string::npos) << name;
  }
  for (const char* axis : {"longitudinal", "lateral"})
    for (const char* plot : {"speed_plot", "root_locus"}) {
      const fs::path png = out / axis / (std::string(plot) + ".png");
      const render::Image image = render::read_png(png);  // throws if not a valid PNG
      EXPECT_GT(image.width, 100) << png;
      EXPECT_GT(image.height, 100) << png;
      const std::string svg = read_file(out / axis / (std::string(plot) + ".svg"));
      EXPECT_NE(svg.find("<svg"), std::string::npos) << plot;
      EXPECT_NE(svg.find("</svg>"), std::string::npos) << plot;
    }
}

TEST_F(StartupLibraries, ARenderLoadsOSMesaOnFirstUseAndWritesValidFrames) {
  const fs::path sweep = dir_.path() / "sweep", movie = dir_.path() / "movie";
  ASSERT_EQ(run("sweep " + kScenario + " --out " + sweep.string()).status, 0);
  const LoaderRun r = run("render --case " + sweep.string() +
                        " --mode long-1 --speed 30 --frames 2 --width 160 --height 96 --out " +
                        movie.string());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(r.dynamically_loaded("libOSMesa.so.8")) << joined(r.loaded());
  for (const char* frame : {"frame_00000.png", "frame_00001.png"}) {
    const render::Image image = render::read_png(movie / frame);
    EXPECT_EQ(image.width, 160) << frame;
    EXPECT_EQ(image.height, 96) << frame;
    // Something was drawn: not every pixel has the colour of the first.
    const auto* px = image.rgba.data();
    EXPECT_FALSE(std::all_of(image.rgba.begin(), image.rgba.end(),
                             [&, i = std::size_t{0}](std::uint8_t v) mutable {
                               return v == px[i++ % 4];
                             }))
        << frame << " is blank";
  }
}

// The path of the C library's maths, loaded in this process.
std::string libm_path() {
  void* h = ::dlopen("libm.so.6", RTLD_NOW | RTLD_LOCAL);
  link_map* map = nullptr;
  if (!h || ::dlinfo(h, RTLD_DI_LINKMAP, &map) != 0 || !map) return "";
  return map->l_name;
}

TEST_F(StartupLibraries, AnUnusableCairoIsAnErrorSayingWhatToInstall) {
  // A "libcairo.so.2" first on the search path that is libm: it loads, but has none of
  // cairo's functions. The plots fail with kytoon's message, never as an internal error.
  const fs::path fake = dir_.path() / "fake-lib";
  fs::create_directories(fake);
  const std::string libm = libm_path();
  ASSERT_FALSE(libm.empty());
  fs::create_symlink(libm, fake / "libcairo.so.2");
  const fs::path out = dir_.path() / "sweep";
  const LoaderRun r = run("sweep " + kScenario + " --plots --out " + out.string(),
                          "LD_LIBRARY_PATH=" + fake.string());
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_EQ(r.err.find("internal error"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("kytoon: error: libcairo.so.2"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("has no function cairo_"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("update the Debian package libcairo2"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace kytoon::app
