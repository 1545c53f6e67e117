#pragma once
// A number as the library's messages write it: the loader's, the airspace reader's and the
// point refusals' reasons quote the user's own values, and they must quote them alike.
#include <cmath>
#include <sstream>
#include <string>

namespace uavplan {

/// `v` to 10 significant digits (a user's 1234.5 reads back as typed; 0.1 + 0.2 as 0.3).
inline std::string message_number(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

/// A distance in metres to a tenth, as the messages quote clearances and heights.
inline std::string message_metres(double v) { return message_number(std::round(v * 10.0) / 10.0); }

}  // namespace uavplan
