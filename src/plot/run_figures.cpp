#include "uavplan/plot/run_figures.hpp"

#include <cmath>
#include <cstdio>
#include <string>
#include <string_view>

#include "figure_panels.hpp"
#include "figure_scene.hpp"
#include "figure_surface.hpp"
#include "legend.hpp"

namespace uavplan::plot {

namespace {

// Built with append: GCC 12 at -O3 warns falsely (-Wrestrict) on `"literal" + string`.
template <class... Parts>
std::string joined(const Parts&... parts) {
  std::string s;
  (s.append(std::string_view(parts)), ...);
  return s;
}

std::string format_m(double metres) {
  char buffer[48];
  std::snprintf(buffer, sizeof buffer, "%.0f m", metres);
  return buffer;
}

std::string map_subtitle(const EquivalentDigitalMap& map, const RunPlotData& data, const std::string& view) {
  std::string s = joined(view, "; equivalent digital map (eq. 12), h_min ", format_m(data.min_clearance_m));
  if (data.ceiling.reference == Ceiling::Reference::AboveDatum) {
    s += joined(", ceiling ", format_m(data.ceiling.value_m), " above datum");
  } else if (data.ceiling.reference == Ceiling::Reference::AboveGround) {
    s += joined(", ceiling ", format_m(data.ceiling.value_m), " above ground");
  }
  s += joined(", grid ", format_m(map.resolution_m()));
  return s;
}

/// Panel on the left, legend on the right at its natural width.
struct LegendLayout {
  PixelRect panel;
  double legend_x = 0.0;
  double legend_y = 0.0;
};

LegendLayout layout_with_legend(FigureSurface& figure, std::span<const LegendEntry> entries, double ui) {
  const double top = 56.0 * ui;
  const double legend_x = figure.width() - legend_width(figure.context(), entries, ui) - 12.0 * ui;
  return {{0.0, top, legend_x - 6.0 * ui, figure.height() - top}, legend_x, top + 10.0 * ui};
}

std::vector<LegendEntry> profile_legend(const RunPlotData& data) {
  using K = LegendEntry::Kind;
  std::vector<LegendEntry> out;
  if (!data.flown.empty()) {
    out.push_back({K::Line, FigurePalette::flown, "flown altitude"});
    if (!data.reference.empty()) {
      out.push_back({K::DashedLine, FigurePalette::reference, "reference altitude (own distance)"});
    }
  } else {
    out.push_back({K::Line, FigurePalette::reference, "planned altitude"});
  }
  out.push_back({K::Patch, {0.62, 0.50, 0.36}, "ground below the path"});
  out.push_back({K::Patch, FigurePalette::static_threat.with_alpha(0.45), "threat / building height (eq. 12)"});
  out.push_back({K::DashedLine, {0.35, 0.35, 0.35}, "equivalent height + h_min"});
  if (data.ceiling.reference != Ceiling::Reference::None) {
    out.push_back({K::DashedLine, FigurePalette::ceiling, "ceiling"});
  }
  if (!data.replan_positions.empty()) {
    out.push_back({K::Marker, FigurePalette::replan_event, "replanning started", MarkerShape::Diamond});
  }
  return out;
}

}  // namespace

void render_perspective_view(const EquivalentDigitalMap& map, const RunPlotData& data, const std::filesystem::path& out,
                             FigureSize size) {
  FigureSurface figure(figure_format_for(out), size, data.title);
  const double ui = ui_scale_for(size);
  cairo_t* cr = figure.context();
  const auto entries = run_legend_entries(map, data, false);
  const LegendLayout layout = layout_with_legend(figure, entries, ui);
  const double exaggeration =
      draw_perspective_panel(cr, layout.panel, map, data, figure.format() == FigureFormat::Svg, ui);
  char view[64];
  std::snprintf(view, sizeof view, "3D view, heights exaggerated x%.1f", exaggeration);
  draw_figure_title(cr, figure.width(), ui, data.title, map_subtitle(map, data, view));
  draw_legend(cr, layout.legend_x, layout.legend_y, entries, ui);
  figure.save(out);
}

void render_top_view(const EquivalentDigitalMap& map, const RunPlotData& data, const std::filesystem::path& out,
                     FigureSize size) {
  FigureSurface figure(figure_format_for(out), size, data.title);
  const double ui = ui_scale_for(size);
  cairo_t* cr = figure.context();
  const auto entries = run_legend_entries(map, data, false);
  const LegendLayout layout = layout_with_legend(figure, entries, ui);
  draw_top_panel(cr, layout.panel, map, data, ui, true);
  draw_figure_title(cr, figure.width(), ui, data.title, map_subtitle(map, data, "top view, ground contours"));
  draw_legend(cr, layout.legend_x, layout.legend_y, entries, ui);
  figure.save(out);
}

void render_altitude_profile(const EquivalentDigitalMap& map, const RunPlotData& data, const std::filesystem::path& out,
                             FigureSize size) {
  FigureSurface figure(figure_format_for(out), size, data.title);
  const double ui = ui_scale_for(size);
  cairo_t* cr = figure.context();
  const auto entries = profile_legend(data);
  const LegendLayout layout = layout_with_legend(figure, entries, ui);
  draw_profile_panel(cr, layout.panel, map, data, ui);
  const char* view =
      data.flown.empty() ? "altitude profile along the planned path" : "altitude profile along the flown path";
  draw_figure_title(cr, figure.width(), ui, data.title, map_subtitle(map, data, view));
  draw_legend(cr, layout.legend_x, layout.legend_y, entries, ui);
  figure.save(out);
}

std::vector<std::filesystem::path> draw_run_figures(const EquivalentDigitalMap& map, const RunPlotData& data,
                                                    const std::filesystem::path& directory,
                                                    std::span<const FigureFormat> formats, FigureSize size) {
  std::filesystem::create_directories(directory);
  std::vector<std::filesystem::path> written;
  for (FigureFormat format : formats) {
    const std::string_view ext = figure_extension(format);
    written.push_back(directory / joined("perspective.", ext));
    render_perspective_view(map, data, written.back(), size);
    written.push_back(directory / joined("top.", ext));
    render_top_view(map, data, written.back(), size);
    written.push_back(directory / joined("profile.", ext));
    render_altitude_profile(map, data, written.back(), size);
  }
  return written;
}

void draw_comparison_figure(const ComparisonSide& a, const ComparisonSide& b, const std::string& title,
                            const std::filesystem::path& out, FigureSize size) {
  FigureSurface figure(figure_format_for(out), size, title);
  const double ui = ui_scale_for({size.width_px / 2 + 300, size.height_px / 2 + 250});
  cairo_t* cr = figure.context();
  const double top = 56.0 * ui;
  const double legend_band = 70.0 * ui;
  const double column = 0.5 * figure.width();
  const double row = 0.5 * (figure.height() - top - legend_band);
  const bool vector = figure.format() == FigureFormat::Svg;
  const ComparisonSide* sides[2] = {&a, &b};
  for (int k = 0; k < 2; ++k) {
    const ComparisonSide& side = *sides[k];
    const double x = k * column;
    draw_text(cr, x + 0.5 * column, top, side.data.title, {.size_px = 15.0 * ui, .bold = true, .align_x = 0.5});
    draw_text(cr, x + 0.5 * column, top + 19.0 * ui, side.summary,
              {.size_px = 11.5 * ui, .colour = {0.3, 0.3, 0.33}, .align_x = 0.5});
    const double panel_top = top + 36.0 * ui;
    draw_perspective_panel(cr, {x, panel_top, column, row - 36.0 * ui}, side.map, side.data, vector, ui);
    draw_top_panel(cr, {x, top + row, column, row}, side.map, side.data, ui, false);
  }
  cairo_save(cr);
  cairo_set_source_rgba(cr, 0.0, 0.0, 0.0, 0.25);
  cairo_move_to(cr, column, top);
  cairo_line_to(cr, column, figure.height() - legend_band);
  cairo_stroke(cr);
  cairo_restore(cr);
  draw_figure_title(cr, figure.width(), ui, title, map_subtitle(a.map, a.data, "3D views above, top views below"));
  // One legend for both, laid out in columns along the bottom.
  auto entries = run_legend_entries(a.map, a.data, false);
  for (const auto& e : run_legend_entries(b.map, b.data, false)) {
    const bool known =
        std::any_of(entries.begin(), entries.end(), [&](const LegendEntry& x) { return x.label == e.label; });
    if (!known) entries.push_back(e);
  }
  const std::size_t per_column = 2;
  const double legend_top = figure.height() - legend_band + 4.0 * ui;
  double x = 10.0 * ui;
  for (std::size_t first = 0; first < entries.size(); first += per_column) {
    const std::size_t count = std::min(per_column, entries.size() - first);
    const std::span<const LegendEntry> chunk(entries.data() + first, count);
    draw_legend(cr, x, legend_top, chunk, ui);
    double widest = 0.0;
    for (const auto& e : chunk) widest = std::max(widest, text_width(cr, e.label, {.size_px = 12.0 * ui}));
    x += widest + 60.0 * ui;
  }
  figure.save(out);
}

}  // namespace uavplan::plot
