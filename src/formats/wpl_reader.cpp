#include "uavplan/formats/wpl_reader.hpp"

#include <charconv>
#include <fstream>
#include <sstream>

#include "uavplan/core/input_error.hpp"

namespace uavplan {

namespace {

std::vector<std::string_view> split_tabs(std::string_view line) {
  std::vector<std::string_view> fields;
  std::size_t begin = 0;
  while (true) {
    const std::size_t tab = line.find('\t', begin);
    fields.push_back(line.substr(begin, tab == std::string_view::npos ? tab : tab - begin));
    if (tab == std::string_view::npos) return fields;
    begin = tab + 1;
  }
}

template <typename T>
T parse_number(std::string_view field, const std::string& source, const std::string& where) {
  T value{};
  const auto* end = field.data() + field.size();
  const auto result = std::from_chars(field.data(), end, value);
  if (field.empty() || result.ec != std::errc() || result.ptr != end)
    throw InputError(source, where, "'" + std::string(field) + "' is not a number");
  return value;
}

}  // namespace

std::vector<WplItem> parse_wpl(std::string_view text, const std::string& source_name) {
  std::vector<WplItem> items;
  std::size_t line_number = 0;
  std::size_t begin = 0;
  while (begin < text.size()) {
    std::size_t end = text.find('\n', begin);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(begin, end - begin);
    begin = end + 1;
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    const std::string where = "line " + std::to_string(line_number);
    if (line_number == 1) {
      if (line != "QGC WPL 110") throw InputError(source_name, where, "the first line must be 'QGC WPL 110'");
      continue;
    }
    if (line.empty()) continue;
    const auto fields = split_tabs(line);
    if (fields.size() != 12)
      throw InputError(source_name, where, "expected 12 TAB-separated fields, found " + std::to_string(fields.size()));
    WplItem item;
    item.seq = parse_number<int>(fields[0], source_name, where + " seq");
    item.current = parse_number<int>(fields[1], source_name, where + " current");
    item.frame = parse_number<int>(fields[2], source_name, where + " frame");
    item.command = parse_number<int>(fields[3], source_name, where + " command");
    for (std::size_t k = 0; k < 7; ++k)
      item.params[k] = parse_number<double>(fields[4 + k], source_name, where + " field " + std::to_string(5 + k));
    item.auto_continue = parse_number<int>(fields[11], source_name, where + " autocontinue");
    if (item.seq != static_cast<int>(items.size()))
      throw InputError(source_name, where + " seq", "expected sequence number " + std::to_string(items.size()));
    items.push_back(item);
  }
  if (line_number == 0) throw InputError(source_name, "line 1", "empty file, expected 'QGC WPL 110'");
  return items;
}

std::vector<WplItem> read_wpl(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string(), "", "cannot open the waypoint file");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_wpl(text.str(), path.string());
}

}  // namespace uavplan
