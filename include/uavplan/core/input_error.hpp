#pragma once
#include <stdexcept>
#include <string>

namespace uavplan {

/// Bad configuration or input data: names the file, the field and the reason, so the
/// command line can print one clear message and exit with code 2.
class InputError : public std::runtime_error {
 public:
  InputError(std::string file, std::string field, std::string reason)
      : std::runtime_error(compose(file, field, reason)),
        file_(std::move(file)),
        field_(std::move(field)),
        reason_(std::move(reason)) {}

  const std::string& file() const noexcept { return file_; }
  const std::string& field() const noexcept { return field_; }
  const std::string& reason() const noexcept { return reason_; }

 private:
  static std::string compose(const std::string& file, const std::string& field, const std::string& reason) {
    std::string msg = file.empty() ? std::string("<input>") : file;
    if (!field.empty()) msg += ": field '" + field + "'";
    msg += ": " + reason;
    return msg;
  }
  std::string file_;
  std::string field_;
  std::string reason_;
};

}  // namespace uavplan
