#pragma once
/// The reference excavator of every model and control unit test: the default configuration
/// (config/default.toml, embedded in the build), loaded once per test binary. The values the
/// tests compare against are written out by hand in each test from the reference machine's
/// values (the "reference" keys of config/default.toml, docs/MODEL.md), so a
/// wrong default in the TOML file is caught rather than silently reused as the expectation.
#include <optional>

#include "firmware/config/config_file.hpp"

namespace excavator::testing {

inline const config::DigConfiguration& reference_configuration() {
  static const config::DigConfiguration configuration = config::load_dig_configuration(std::nullopt);
  return configuration;
}

/// The controller's nominal excavator of the default configuration.
inline const model::ExcavatorParameters& reference_excavator() { return reference_configuration().nominal; }

}  // namespace excavator::testing
