// Runs `uavplan plot DIR` as a user would: the figures of a finished run directory are
// re-drawn into DIR/figures/, and bad input exits 2 with the error on stderr.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "cli_runner.hpp"

namespace {

namespace fs = std::filesystem;

const fs::path scene = fs::path(UAVPLAN_SOURCE_DIR) / "tests/sim/data/small-pop-up.yaml";

using uavplan::cli_test::CliRun;
using uavplan::cli_test::contains;
using uavplan::cli_test::fresh_dir;
using uavplan::cli_test::quoted;
using uavplan::cli_test::run;
using uavplan::cli_test::slurp;

/// PNG signature (RFC 2083 §3.1), then the IHDR chunk with the image's width and height.
void expect_png(const fs::path& file, unsigned width, unsigned height) {
  const std::string bytes = slurp(file);
  ASSERT_GE(bytes.size(), 24u) << file;
  EXPECT_EQ(bytes.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8)) << file;
  EXPECT_EQ(bytes.substr(12, 4), "IHDR") << file;
  const auto be32 = [&bytes](std::size_t at) {
    unsigned v = 0;
    for (std::size_t i = 0; i < 4; ++i) v = (v << 8) | static_cast<unsigned char>(bytes[at + i]);
    return v;
  };
  EXPECT_EQ(be32(16), width) << file;
  EXPECT_EQ(be32(20), height) << file;
}

/// An XML document whose root element is <svg>, closed at the end.
void expect_svg(const fs::path& file) {
  const std::string text = slurp(file);
  ASSERT_FALSE(text.empty()) << file;
  EXPECT_EQ(text.rfind("<?xml", 0), 0u) << file;
  EXPECT_TRUE(contains(text, "<svg")) << file;
  const std::size_t end = text.find_last_not_of(" \r\n\t") + 1;
  ASSERT_GE(end, 6u) << file;
  EXPECT_EQ(text.substr(end - 6, 6), "</svg>") << file;
}

TEST(CliPlot, RedrawsARunDirectoryInBothFormats) {
  const fs::path dir = fresh_dir("plot");
  const CliRun flown = run("run " + quoted(scene.string()) + " --seed 3 --out " + quoted(dir.string()));
  ASSERT_EQ(flown.exit_code, 0) << flown.output;
  ASSERT_FALSE(fs::exists(dir / "figures"));  // run draws nothing without --plot

  const CliRun r = run("plot " + quoted(dir.string()) + " --format both --width 400 --height 300");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.err, "");
  for (const char* view : {"perspective", "top", "profile"}) {
    SCOPED_TRACE(view);
    const fs::path png = dir / "figures" / (std::string(view) + ".png");
    const fs::path svg = dir / "figures" / (std::string(view) + ".svg");
    ASSERT_TRUE(fs::is_regular_file(png));
    ASSERT_TRUE(fs::is_regular_file(svg));
    expect_png(png, 400, 300);
    expect_svg(svg);
    // Every file written is listed on stdout, one a line.
    EXPECT_TRUE(contains(r.out, png.string() + "\n")) << r.out;
    EXPECT_TRUE(contains(r.out, svg.string() + "\n")) << r.out;
  }
  fs::remove_all(dir);
}

TEST(CliPlot, BadInputExitsTwoWithTheErrorOnStderr) {
  const fs::path dir = fresh_dir("plot-bad");
  // Not a directory at all.
  const CliRun missing = run("plot " + quoted(dir.string()));
  EXPECT_EQ(missing.exit_code, 2) << missing.output;
  EXPECT_EQ(missing.out, "");
  EXPECT_TRUE(contains(missing.err, dir.string())) << missing.err;
  EXPECT_TRUE(contains(missing.err, "not a directory")) << missing.err;
  // A directory that is not a run directory: the missing file is named.
  fs::create_directories(dir);
  const CliRun empty = run("plot " + quoted(dir.string()));
  EXPECT_EQ(empty.exit_code, 2) << empty.output;
  EXPECT_EQ(empty.out, "");
  EXPECT_TRUE(contains(empty.err, (dir / "scenario.yaml").string())) << empty.err;
  // Options out of range.
  for (const char* options : {"--format gif", "--width 10", "--height 9000"}) {
    const CliRun r = run("plot " + quoted(dir.string()) + " " + options);
    EXPECT_EQ(r.exit_code, 2) << options << "\n" << r.output;
    EXPECT_EQ(r.out, "") << options;
    EXPECT_FALSE(r.err.empty()) << options;
  }
  EXPECT_FALSE(fs::exists(dir / "figures"));
  fs::remove_all(dir);
}

}  // namespace
