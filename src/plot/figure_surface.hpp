#pragma once
#include <cairo.h>

#include <filesystem>
#include <string>

#include "uavplan/plot/figure_format.hpp"

namespace uavplan::plot {

/// A drawing surface for one figure: an image (PNG) or a vector (SVG) cairo surface held
/// in memory, written out whole with write_file_atomically on save().
class FigureSurface {
 public:
  FigureSurface(FigureFormat format, FigureSize size, std::string title);
  ~FigureSurface();
  FigureSurface(const FigureSurface&) = delete;
  FigureSurface& operator=(const FigureSurface&) = delete;

  cairo_t* context() noexcept { return cr_; }
  FigureFormat format() const noexcept { return format_; }
  double width() const noexcept { return size_.width_px; }
  double height() const noexcept { return size_.height_px; }

  /// Finishes the drawing and writes the file; the surface is unusable afterwards.
  void save(const std::filesystem::path& path);

 private:
  static cairo_status_t append(void* closure, const unsigned char* data, unsigned int length);

  FigureFormat format_;
  FigureSize size_;
  std::string title_;
  std::string bytes_;
  cairo_surface_t* surface_ = nullptr;
  cairo_t* cr_ = nullptr;
};

}  // namespace uavplan::plot
