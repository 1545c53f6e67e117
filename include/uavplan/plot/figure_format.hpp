#pragma once
#include <filesystem>
#include <optional>
#include <string_view>

namespace uavplan::plot {

enum class FigureFormat { Png, Svg };

/// From the output file's extension (.png / .svg, any case); throws std::invalid_argument
/// naming the path for anything else.
FigureFormat figure_format_for(const std::filesystem::path& path);
/// "png" or "svg".
std::string_view figure_extension(FigureFormat format) noexcept;
/// The format figure_extension names ("png", "svg"); nullopt for any other name.
std::optional<FigureFormat> figure_format_named(std::string_view name) noexcept;

/// Output size in pixels (for SVG: points, same numbers).
struct FigureSize {
  int width_px = 1200;
  int height_px = 800;
};

}  // namespace uavplan::plot
