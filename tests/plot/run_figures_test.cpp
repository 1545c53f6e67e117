#include "uavplan/plot/run_figures.hpp"

#include <cairo.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdint>
#include <fstream>
#include <set>
#include <sstream>

#include "plot_test_scene.hpp"
#include "uavplan/core/input_error.hpp"

namespace uavplan::plot {

namespace {

namespace fs = std::filesystem;

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("uavplan_plot_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

/// A decoded PNG: size and 0xRRGGBB pixels.
struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint32_t> pixels;
};

Image decode_png(const fs::path& path) {
  cairo_surface_t* s = cairo_image_surface_create_from_png(path.c_str());
  Image img;
  if (cairo_surface_status(s) == CAIRO_STATUS_SUCCESS) {
    img.width = cairo_image_surface_get_width(s);
    img.height = cairo_image_surface_get_height(s);
    const int stride = cairo_image_surface_get_stride(s);
    const unsigned char* data = cairo_image_surface_get_data(s);
    for (int y = 0; y < img.height; ++y) {
      const auto* row = reinterpret_cast<const std::uint32_t*>(data + std::ptrdiff_t(y) * stride);
      for (int x = 0; x < img.width; ++x) img.pixels.push_back(row[x] & 0xFFFFFFu);
    }
  }
  cairo_surface_destroy(s);
  return img;
}

int channel(std::uint32_t p, int shift) { return int((p >> shift) & 0xFF); }

/// Pixels of the reference red / the flown green (figure palette), with some tolerance
/// for anti-aliasing.
std::size_t count_red(const Image& img) {
  std::size_t n = 0;
  for (auto p : img.pixels) n += (channel(p, 16) > 190 && channel(p, 8) < 60 && channel(p, 0) < 60) ? 1 : 0;
  return n;
}
std::size_t count_green(const Image& img) {
  std::size_t n = 0;
  for (auto p : img.pixels) n += (channel(p, 8) > 160 && channel(p, 16) < 60 && channel(p, 0) < 90) ? 1 : 0;
  return n;
}

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

constexpr FigureSize small{420, 280};

}  // namespace

TEST(RunFigures, PerspectivePngDecodesWithSizeTerrainAndBothPaths) {
  const auto dir = fresh_dir("persp");
  const auto map = test::small_map();
  const RunPlotData data = test::small_run();
  render_perspective_view(*map, data, dir / "p.png", small);
  const Image img = decode_png(dir / "p.png");
  ASSERT_EQ(img.width, small.width_px);
  ASSERT_EQ(img.height, small.height_px);
  EXPECT_GT(count_red(img), 20u);
  EXPECT_GT(count_green(img), 20u);
  // Shaded terrain: many distinct colours, not a flat fill.
  const std::set<std::uint32_t> distinct(img.pixels.begin(), img.pixels.end());
  EXPECT_GT(distinct.size(), 200u);
  fs::remove_all(dir);
}

TEST(RunFigures, RedPixelsComeFromTheReference) {
  const auto dir = fresh_dir("red");
  const auto map = test::small_map();
  RunPlotData data = test::small_run();
  render_top_view(*map, data, dir / "with.png", small);
  data.reference = {};
  render_top_view(*map, data, dir / "without.png", small);
  const Image with = decode_png(dir / "with.png");
  const Image without = decode_png(dir / "without.png");
  EXPECT_GT(count_red(with), 20u);
  // Only the legend could still hold red, and its reference entry is gone too.
  EXPECT_LT(count_red(without), count_red(with) / 10 + 1);
  EXPECT_GT(count_green(without), 20u);
  fs::remove_all(dir);
}

TEST(RunFigures, ProfilePngShowsTheFlownAltitude) {
  const auto dir = fresh_dir("profile");
  const auto map = test::small_map();
  render_altitude_profile(*map, test::small_run(), dir / "profile.png", small);
  const Image img = decode_png(dir / "profile.png");
  ASSERT_EQ(img.width, small.width_px);
  EXPECT_GT(count_green(img), 20u);
  EXPECT_GT(count_red(img), 5u);  // the reference's own profile, dashed
  fs::remove_all(dir);
}

TEST(RunFigures, SvgIsXmlWithTheTitle) {
  const auto dir = fresh_dir("svg");
  const auto map = test::small_map();
  RunPlotData data = test::small_run();
  data.title = "Scene <1> & friends";
  render_top_view(*map, data, dir / "top.svg", small);
  const std::string svg = read_text(dir / "top.svg");
  EXPECT_EQ(svg.rfind("<?xml", 0), 0u);
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  EXPECT_NE(svg.find("</svg>"), std::string::npos);
  EXPECT_NE(svg.find("<title>Scene &lt;1&gt; &amp; friends</title>"), std::string::npos);
  fs::remove_all(dir);
}

TEST(RunFigures, DrawRunFiguresWritesEveryViewInEveryFormat) {
  const auto dir = fresh_dir("all");
  const auto map = test::small_map();
  const std::vector<FigureFormat> formats{FigureFormat::Png, FigureFormat::Svg};
  const auto files = draw_run_figures(*map, test::small_run(), dir / "figures", formats, small);
  ASSERT_EQ(files.size(), 6u);
  for (const auto& f : files) {
    EXPECT_TRUE(fs::is_regular_file(f)) << f;
    EXPECT_GT(fs::file_size(f), 1000u) << f;
  }
  EXPECT_EQ(files[0].filename(), "perspective.png");
  EXPECT_EQ(files[5].filename(), "profile.svg");
  fs::remove_all(dir);
}

TEST(RunFigures, ComparisonFigureHasBothSides) {
  const auto dir = fresh_dir("compare");
  const auto map = test::small_map();
  const RunPlotData a = test::small_run();
  RunPlotData b = test::small_run();
  b.reference = {};  // right side: green only
  draw_comparison_figure({*map, a, "A"}, {*map, b, "B"}, "A vs B", dir / "c.png", {640, 440});
  const Image img = decode_png(dir / "c.png");
  ASSERT_EQ(img.width, 640);
  ASSERT_EQ(img.height, 440);
  std::size_t red_left = 0, red_right = 0;
  for (int y = 0; y < img.height - 60; ++y) {
    for (int x = 0; x < img.width; ++x) {
      const auto p = img.pixels[std::size_t(y) * std::size_t(img.width) + std::size_t(x)];
      if (channel(p, 16) > 190 && channel(p, 8) < 60 && channel(p, 0) < 60) (x < 320 ? red_left : red_right)++;
    }
  }
  EXPECT_GT(red_left, 20u);
  EXPECT_EQ(red_right, 0u);
  EXPECT_GT(count_green(img), 40u);
  fs::remove_all(dir);
}

TEST(RunFigures, AMapBuiltWhereReadPastItsBudgetBuiltWholeIsRefusedNamingTheBudget) {
  // A figure reads every node: built whole, the map's five grids of 2,501 nodes take about
  // 100 KB, past this budget; built where read it fits.
  MapSpec spec = test::small_map()->spec();
  spec.floor_build = FloorBuild::on_demand;
  spec.memory_budget_bytes = 50.0 * 1024.0;
  const EquivalentDigitalMap map(spec);
  const auto dir = fresh_dir("budget");
  try {
    render_top_view(map, test::small_run(), dir / "top.png", small);
    FAIL() << "drawn";
  } catch (const InputError& e) { EXPECT_EQ(e.field(), "map.memory_budget_mb") << e.what(); }
  EXPECT_TRUE(fs::is_empty(dir));
  spec.memory_budget_bytes = 1024.0 * 1024.0;
  render_top_view(EquivalentDigitalMap(spec), test::small_run(), dir / "top.png", small);
  EXPECT_TRUE(fs::exists(dir / "top.png"));
  fs::remove_all(dir);
}

TEST(RunFigures, FailureLeavesNoFile) {
  const auto dir = fresh_dir("atomic");
  const auto map = test::small_map();
  const RunPlotData data = test::small_run();
  EXPECT_THROW(render_top_view(*map, data, dir / "missing" / "top.png", small), std::runtime_error);
  EXPECT_FALSE(fs::exists(dir / "missing"));
  EXPECT_THROW(render_top_view(*map, data, dir / "top.jpg", small), std::invalid_argument);
  EXPECT_THROW(render_top_view(*map, data, dir / "tiny.png", {4, 4}), std::invalid_argument);
  EXPECT_TRUE(fs::is_empty(dir));
  fs::remove_all(dir);
}

TEST(RunFigures, EmptyPathsStillDrawTheMap) {
  const auto dir = fresh_dir("empty");
  const auto map = test::small_map();
  RunPlotData data = test::small_run();
  data.reference = {};
  data.flown = {};
  data.waypoints.clear();
  data.replan_positions.clear();
  const std::vector<FigureFormat> png{FigureFormat::Png};
  const auto files = draw_run_figures(*map, data, dir, png, small);
  ASSERT_EQ(files.size(), 3u);
  for (const auto& f : files) EXPECT_EQ(decode_png(f).width, small.width_px);
  fs::remove_all(dir);
}

TEST(FigureFormat, FromExtension) {
  EXPECT_EQ(figure_format_for("a/b.PNG"), FigureFormat::Png);
  EXPECT_EQ(figure_format_for("x.svg"), FigureFormat::Svg);
  EXPECT_THROW(figure_format_for("x"), std::invalid_argument);
  EXPECT_EQ(figure_extension(FigureFormat::Svg), "svg");
}

}  // namespace uavplan::plot
