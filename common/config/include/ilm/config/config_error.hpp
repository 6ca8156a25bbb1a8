#pragma once
// The one exception type of the config layer: every problem found while reading a YAML file names
// the file, the key and the reason, so that a user can fix the file without reading code.

#include <stdexcept>
#include <string>
#include <utility>

namespace ilm {

/// A configuration file that cannot be used. `key` is the dotted path of the offending key
/// (`outliers.inlier_threshold`, `extra_landmarks[2].type`), or empty when the problem concerns
/// the whole file (missing, unreadable, malformed YAML).
///
/// what() is "<file>: key '<key>': <reason>", or "<file>: <reason>" when there is no key.
class ConfigError : public std::runtime_error {
 public:
  ConfigError(std::string file, std::string key, std::string reason)
      : std::runtime_error(format(file, key, reason)),
        file_(std::move(file)),
        key_(std::move(key)),
        reason_(std::move(reason)) {}

  const std::string& file() const { return file_; }
  const std::string& key() const { return key_; }
  const std::string& reason() const { return reason_; }

 private:
  static std::string format(const std::string& file, const std::string& key, const std::string& reason) {
    if (key.empty()) return file + ": " + reason;
    return file + ": key '" + key + "': " + reason;
  }

  std::string file_;
  std::string key_;
  std::string reason_;
};

}  // namespace ilm
