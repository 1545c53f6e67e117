#pragma once
#include <array>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace uavplan {

/// One line of a "QGC WPL 110" file; params are p1..p4, lat, lon, alt.
struct WplItem {
  int seq = 0;
  int current = 0;
  int frame = 0;
  int command = 0;
  std::array<double, 7> params{};
  int auto_continue = 1;
};

/// Reads "QGC WPL 110" text: accepts LF or CRLF and a missing final newline; a wrong
/// header, a line without exactly 12 TAB-separated fields, a field that is not a number
/// or a sequence number out of order throws InputError naming the file and the line.
std::vector<WplItem> read_wpl(const std::filesystem::path& path);
std::vector<WplItem> parse_wpl(std::string_view text, const std::string& source_name);

}  // namespace uavplan
