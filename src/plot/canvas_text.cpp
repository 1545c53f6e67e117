#include "canvas_text.hpp"

#include <string>

namespace uavplan::plot {

namespace {

void select_font(cairo_t* cr, const TextStyle& style) {
  cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL,
                         style.bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, style.size_px);
}

}  // namespace

void set_colour(cairo_t* cr, const RgbColour& c) { cairo_set_source_rgba(cr, c.r, c.g, c.b, c.alpha); }

double text_width(cairo_t* cr, std::string_view text, const TextStyle& style) {
  cairo_save(cr);
  select_font(cr, style);
  const std::string s(text);
  cairo_text_extents_t ext;
  cairo_text_extents(cr, s.c_str(), &ext);
  cairo_restore(cr);
  return ext.x_advance;
}

void draw_text(cairo_t* cr, double x, double y, std::string_view text, const TextStyle& style) {
  if (text.empty()) return;
  cairo_save(cr);
  select_font(cr, style);
  const std::string s(text);
  cairo_text_extents_t ext;
  cairo_text_extents(cr, s.c_str(), &ext);
  cairo_font_extents_t font;
  cairo_font_extents(cr, &font);
  cairo_translate(cr, x, y);
  cairo_rotate(cr, -style.angle_rad);
  // Align on the font's ascent/descent, not the glyphs', so labels line up.
  const double height = font.ascent + font.descent;
  cairo_move_to(cr, -style.align_x * ext.x_advance, -style.align_y * height + font.ascent);
  set_colour(cr, style.colour);
  cairo_show_text(cr, s.c_str());
  cairo_restore(cr);
}

void draw_figure_title(cairo_t* cr, double figure_width, double scale, std::string_view title,
                       std::string_view subtitle) {
  draw_text(cr, 0.5 * figure_width, 10.0 * scale, title, {.size_px = 20.0 * scale, .bold = true, .align_x = 0.5});
  draw_text(cr, 0.5 * figure_width, 36.0 * scale, subtitle,
            {.size_px = 12.0 * scale, .colour = {0.35, 0.35, 0.38}, .align_x = 0.5});
}

}  // namespace uavplan::plot
