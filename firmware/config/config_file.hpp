#pragma once
/// Loading a DigConfiguration from TOML: the embedded config/default.toml, overlaid with the
/// user's file. Runs once at start-up (it allocates and may throw); never in the control loop.
///
/// Rules, so that a wrong file is never half-understood:
/// - the file must be a regular file (not a directory or a FIFO) of at most 1 MiB, and its
///   text passes check_config_text_limits() (config_text_limits.hpp: UTF-8, non-ASCII only in
///   comments, bounded nesting) before the TOML parser sees it;
/// - every key of the user's file must be one the default file has (a typo is an error);
/// - every value is type- and range-checked, and cross-checked (joint limits ordered, rod
///   thinner than bore, Γ invertible over the joint ranges, whole subintervals per sample, …);
/// - `[model]` keys set the controller's model and the plant alike; `[plant.model]` keys set the
///   plant alone.
/// A failure throws ConfigError naming the file, the line (where the file has the key), the
/// key and what was wrong.
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

#include "firmware/config/dig_configuration.hpp"

namespace excavator::config {

class ConfigError : public std::runtime_error {
 public:
  ConfigError(std::string key, const std::string& message) : std::runtime_error(message), key_(std::move(key)) {}
  [[nodiscard]] const std::string& key() const { return key_; }

 private:
  std::string key_;
};

/// The text of config/default.toml as built into the program.
[[nodiscard]] std::string_view default_configuration_toml();

/// The defaults overlaid with `user_file` (when given). Throws ConfigError.
[[nodiscard]] config::DigConfiguration load_dig_configuration(const std::optional<std::filesystem::path>& user_file);

/// The same, with the user's TOML given as text (`source_name` is used in messages).
[[nodiscard]] config::DigConfiguration load_dig_configuration_from_text(std::string_view user_toml,
                                                                        std::string_view source_name);

}  // namespace excavator::config
