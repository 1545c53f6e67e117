#pragma once
#include <filesystem>
#include <functional>
#include <ostream>
#include <string_view>

namespace uavplan {

/// Writes a file whole or not at all: the content goes to a temporary file in the same
/// directory, which is renamed over the target only after a successful flush. On any
/// failure the temporary is removed and InputError names the path.
void write_file_atomically(const std::filesystem::path& path, std::string_view content);

/// Streaming variant: `write` fills the stream; nothing appears at `path` unless it
/// returns normally and the stream is still good.
void write_file_atomically(const std::filesystem::path& path, const std::function<void(std::ostream&)>& write);

}  // namespace uavplan
