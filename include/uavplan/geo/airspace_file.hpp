#pragma once
#include <array>
#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace uavplan {

/// One vertical limit of an airspace feature as the file states it.
struct AirspaceLimit {
  enum class Reference { Amsl, Agl };
  double value_m = 0.0;  // metres (feet converted)
  Reference reference = Reference::Amsl;
};

/// One polygon feature of an airspace file, geographic.
struct AirspaceFeature {
  /// From the properties (docs/airspace-files.md) or "feature <i>".
  std::string name;
  /// Where it is in the file: "features[3]", "features[3].geometry.coordinates[1]" for a
  /// MultiPolygon part, "Placemark[2]" for KML.
  std::string field;
  /// Outer ring, [lat, lon] degrees, without the repeated closing vertex.
  std::vector<std::array<double, 2>> ring_lat_lon_deg;
  std::optional<AirspaceLimit> lower;  // nullopt = from the ground (unbounded below)
  std::optional<AirspaceLimit> upper;  // nullopt = unbounded above
  /// Inner rings dropped: the zone is treated as solid, which is conservative.
  std::size_t holes_ignored = 0;
};

enum class AirspaceFormat { GeoJson, Kml };

/// Format from the extension (.geojson/.json -> GeoJson, .kml -> Kml, any case);
/// InputError otherwise.
AirspaceFormat airspace_format_of(const std::filesystem::path& file);

/// Reads every polygon feature; throws InputError(file, field, reason) on any invalid
/// input. The rules are in docs/airspace-files.md.
std::vector<AirspaceFeature> read_airspace_file(const std::filesystem::path& file);

/// Same from text (source_name used in messages); the entry point for fuzzing.
std::vector<AirspaceFeature> read_airspace_text(std::string_view text, AirspaceFormat format,
                                                const std::string& source_name);

}  // namespace uavplan
