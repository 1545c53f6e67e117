#include "figure_surface.hpp"

#include <cairo-svg.h>

#include <stdexcept>

#include "uavplan/core/atomic_file.hpp"

namespace uavplan::plot {

namespace {

std::string xml_escaped(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

}  // namespace

FigureSurface::FigureSurface(FigureFormat format, FigureSize size, std::string title)
    : format_(format), size_(size), title_(std::move(title)) {
  if (size.width_px < 16 || size.height_px < 16 || size.width_px > 20000 || size.height_px > 20000) {
    throw std::invalid_argument("figure size must be between 16 and 20000 pixels a side");
  }
  if (format == FigureFormat::Png) {
    // Opaque figures: no alpha channel, a quarter fewer bytes in the PNG.
    surface_ = cairo_image_surface_create(CAIRO_FORMAT_RGB24, size.width_px, size.height_px);
  } else {
    surface_ = cairo_svg_surface_create_for_stream(&FigureSurface::append, this, size.width_px, size.height_px);
  }
  cr_ = cairo_create(surface_);
  if (cairo_status(cr_) != CAIRO_STATUS_SUCCESS) {
    const std::string reason = cairo_status_to_string(cairo_status(cr_));
    cairo_destroy(cr_);
    cairo_surface_destroy(surface_);
    throw std::runtime_error("cannot create a drawing surface: " + reason);
  }
  cairo_set_source_rgb(cr_, 1.0, 1.0, 1.0);
  cairo_paint(cr_);
}

FigureSurface::~FigureSurface() {
  if (cr_ != nullptr) cairo_destroy(cr_);
  if (surface_ != nullptr) cairo_surface_destroy(surface_);
}

cairo_status_t FigureSurface::append(void* closure, const unsigned char* data, unsigned int length) {
  auto* self = static_cast<FigureSurface*>(closure);
  self->bytes_.append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

void FigureSurface::save(const std::filesystem::path& path) {
  if (cr_ == nullptr) throw std::logic_error("figure already saved");
  const cairo_status_t drawing = cairo_status(cr_);
  cairo_destroy(cr_);
  cr_ = nullptr;
  if (drawing != CAIRO_STATUS_SUCCESS) {
    throw std::runtime_error(path.string() + ": drawing failed: " + cairo_status_to_string(drawing));
  }
  if (format_ == FigureFormat::Png) {
    cairo_surface_flush(surface_);
    const cairo_status_t st = cairo_surface_write_to_png_stream(surface_, &FigureSurface::append, this);
    if (st != CAIRO_STATUS_SUCCESS) {
      throw std::runtime_error(path.string() + ": PNG encoding failed: " + cairo_status_to_string(st));
    }
  } else {
    cairo_surface_finish(surface_);
    if (cairo_surface_status(surface_) != CAIRO_STATUS_SUCCESS) {
      throw std::runtime_error(path.string() +
                               ": SVG output failed: " + cairo_status_to_string(cairo_surface_status(surface_)));
    }
    // Cairo draws text as glyph outlines; a <title> keeps the figure's title searchable
    // and readable by screen readers and tools.
    const auto open = bytes_.find("<svg");
    const auto close = open == std::string::npos ? open : bytes_.find('>', open);
    if (close != std::string::npos) { bytes_.insert(close + 1, "\n<title>" + xml_escaped(title_) + "</title>"); }
  }
  write_file_atomically(path, bytes_);
}

}  // namespace uavplan::plot
