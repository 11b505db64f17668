// libFuzzer harness: the configuration loader (firmware/config/config_file.hpp) with all of its
// validation, on any text a user could pass with --config.
//
// Oracles, besides ASan/UBSan: the loader either returns a configuration or throws
// ConfigError whose message starts with the source (or the built-in defaults a change
// conflicts with); nothing else escapes (a std::out_of_range,
// a bad_alloc or a toml++ exception would be a bug). An accepted configuration satisfies the
// cross checks the programs rely on without re-checking: whole subintervals per sample within
// the documented bound, positive finite timing, finite PD gains.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string_view>

#include "firmware/config/config_file.hpp"
#include "firmware/config/dig_configuration.hpp"

namespace {

constexpr std::string_view kSource = "fuzz.toml";

[[noreturn]] void fail(const char* what) {
  std::fprintf(stderr, "fuzz_config: %s\n", what);
  std::abort();
}

void check_accepted(const excavator::config::DigConfiguration& c) {
  const excavator::config::TimingConfig& t = c.timing;
  if (!(std::isfinite(t.sample_period_s) && t.sample_period_s > 0.0)) fail("accepted a bad sample period");
  if (!(std::isfinite(t.subinterval_s) && t.subinterval_s > 0.0)) fail("accepted a bad subinterval");
  const int per_sample = t.subintervals_per_sample();
  if (per_sample < 1 || per_sample > 1000) fail("accepted a subinterval count per sample outside 1..1000");
  if (t.hold_before_dig_samples < 0 || t.hold_after_dig_samples < 0) fail("accepted a negative hold");
  excavator::control::ControllerSettings settings;
  if (!excavator::config::controller_settings(c.controller, settings)) fail("accepted an unusable transient spec");
  if (!std::isfinite(settings.gains.kp_1_s2.sum()) || !std::isfinite(settings.gains.kv_1_s.sum())) {
    fail("accepted a specification with infinite gains");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    check_accepted(excavator::config::load_dig_configuration_from_text(text, kSource));
  } catch (const excavator::config::ConfigError& e) {
    // A default that conflicts with the user's change is named as the built-in defaults'.
    const std::string_view message = e.what();
    if (!message.starts_with(kSource) && !message.starts_with("built-in defaults")) {
      fail("a ConfigError that names neither the file nor the defaults");
    }
  }
  return 0;
}
