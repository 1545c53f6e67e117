#include "uavplan/scenario_io/scenario_overrides.hpp"

#include <cctype>
#include <sstream>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "uavplan/core/input_error.hpp"

namespace uavplan {

namespace {

/// One step of a dotted path: a key, then any number of [index].
struct PathStep {
  std::string key;
  std::vector<std::size_t> indices;
};

std::vector<PathStep> parse_path(const std::string& path, const std::string& source) {
  std::vector<PathStep> steps;
  std::size_t i = 0;
  auto fail = [&](const std::string& why) { throw InputError(source, path, "not a field path: " + why); };
  while (i <= path.size()) {
    PathStep step;
    while (i < path.size() && path[i] != '.' && path[i] != '[') step.key += path[i++];
    if (step.key.empty()) fail("an empty name");
    while (i < path.size() && path[i] == '[') {
      const std::size_t close = path.find(']', i);
      if (close == std::string::npos || close == i + 1) fail("an unclosed or empty [index]");
      std::size_t index = 0;
      for (std::size_t k = i + 1; k < close; ++k) {
        if (!std::isdigit(static_cast<unsigned char>(path[k])) || index > 1'000'000)
          fail("an index that is not a small whole number");
        index = index * 10 + std::size_t(path[k] - '0');
      }
      step.indices.push_back(index);
      i = close + 1;
    }
    steps.push_back(std::move(step));
    if (i == path.size()) break;
    if (path[i] != '.') fail("'" + std::string(1, path[i]) + "' after ']'");
    ++i;
  }
  return steps;
}

}  // namespace

std::string scenario_text_with_overrides(std::string_view text, const std::string& source,
                                         std::span<const ScenarioOverride> overrides) {
  YAML::Node root;
  try {
    root = YAML::Load(std::string(text));
  } catch (const YAML::Exception& e) { throw InputError(source, "", std::string("YAML syntax error: ") + e.what()); }
  if (!root.IsMap()) throw InputError(source, "", "a scenario is a YAML mapping");
  for (const auto& [path, value_text] : overrides) {
    YAML::Node value;
    try {
      value = YAML::Load(value_text);
    } catch (const YAML::Exception& e) {
      throw InputError(source, path, std::string("the new value is not YAML: ") + e.what());
    }
    const std::vector<PathStep> steps = parse_path(path, source);
    // yaml-cpp nodes are references: reset() moves along, assignment would overwrite.
    YAML::Node at;
    at.reset(root);
    for (std::size_t s = 0; s < steps.size(); ++s) {
      const PathStep& step = steps[s];
      const bool last = s + 1 == steps.size() && step.indices.empty();
      if (!at.IsMap() && !(at.IsNull() && !last))
        throw InputError(source, path, "'" + step.key + "' is inside a value that is not a mapping");
      if (last) {
        at[step.key] = value;
        break;
      }
      YAML::Node next = at[step.key];
      at.reset(next);
      for (std::size_t k = 0; k < step.indices.size(); ++k) {
        const std::size_t index = step.indices[k];
        if (!at.IsSequence() || index >= at.size()) {
          throw InputError(source, path, "'" + step.key + "' has no element " + std::to_string(index));
        }
        if (s + 1 == steps.size() && k + 1 == step.indices.size()) {
          at[index] = value;
        } else {
          YAML::Node element = at[index];
          at.reset(element);
        }
      }
    }
  }
  std::ostringstream out;
  out << root << '\n';
  return out.str();
}

}  // namespace uavplan
