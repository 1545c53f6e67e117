#include "uavplan/plot/figure_format.hpp"

#include <algorithm>
#include <cctype>
#include <stdexcept>
#include <string>

namespace uavplan::plot {

FigureFormat figure_format_for(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".png") return FigureFormat::Png;
  if (ext == ".svg") return FigureFormat::Svg;
  throw std::invalid_argument(path.string() + ": figure format must be .png or .svg (from the extension)");
}

std::string_view figure_extension(FigureFormat format) noexcept { return format == FigureFormat::Png ? "png" : "svg"; }

std::optional<FigureFormat> figure_format_named(std::string_view name) noexcept {
  for (const FigureFormat f : {FigureFormat::Png, FigureFormat::Svg}) {
    if (name == figure_extension(f)) return f;
  }
  return std::nullopt;
}

}  // namespace uavplan::plot
