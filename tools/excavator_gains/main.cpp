// excavator-gains: PD gains of the secondary controller from an overshoot/settling specification.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <string>

#include "firmware/config/dig_configuration.hpp"
#include "firmware/control/gain_design.hpp"
#include "firmware/program/program_main.hpp"

namespace {
constexpr const char* kUsage = R"(usage: excavator-gains [--overshoot FRACTION] [--settling-time SECONDS] [--json]

Turns a transient specification of the joint error (Eq. (13): e'' + Kv e' + Kp e = 0) into gains:
zeta = -ln(OS)/sqrt(pi^2 + ln^2(OS)), wn = 4/(zeta ts) (2 % settling rule), Kp = wn^2, Kv = 2 zeta wn.
Defaults are the paper's: --overshoot 0.10 --settling-time 0.1 (zeta 0.5912, wn 67.66 rad/s).

  --overshoot F       peak overshoot as a fraction in (0, 1): 0.10 for 10 %
  --settling-time S   2 % settling time in seconds, 0.001 to 1000 (as controller.settling_time_s)
  --json              print one JSON object instead of text
  --help              this text
  --version           the version and the git revision this program was built from
exit codes: 0 done; 2 bad option or specification (also one whose gains are not finite).
)";
}

int main(int argc, char** argv) {
  using namespace excavator;
  const program::ProgramInfo info{"excavator-gains", kUsage, {"overshoot", "settling-time"}, {"json"}};
  return program::run_program(info, argc, argv, [](const program::CommandLine& cli) {
    if (!cli.positional().empty()) throw program::UsageError("unexpected argument '" + cli.positional().front() + "'");
    control::TransientSpec spec{cli.number("overshoot").value_or(0.10), cli.number("settling-time").value_or(0.1)};
    if (!(spec.settling_time_s >= config::kMinSettlingTime_s && spec.settling_time_s <= config::kMaxSettlingTime_s)) {
      char got[32];
      std::snprintf(got, sizeof got, "%.17g", spec.settling_time_s);
      throw program::UsageError(
          "--settling-time must lie in [0.001, 1000] s, the range controller.settling_time_s "
          "accepts (got " +
          std::string(got) + ")");
    }
    const control::GainDesign d = control::design_pd_gains(spec);
    if (d.status != control::GainDesignStatus::ok) throw program::UsageError(control::to_string(d.status));
    // An overshoot a hair below 1 leaves zeta ~ 1e-17 and omega near overflow: refuse rather
    // than print inf.
    if (!std::isfinite(d.gains.kp_1_s2) || !std::isfinite(d.gains.kv_1_s)) {
      throw program::UsageError("this specification gives gains that are not finite numbers");
    }
    if (cli.flag("json")) {
      std::printf(
          "{\"overshoot_fraction\": %.17g, \"settling_time_s\": %.17g, \"damping_ratio\": %.17g, "
          "\"natural_frequency_rad_s\": %.17g, \"kp_1_s2\": %.17g, \"kv_1_s\": %.17g}\n",
          spec.overshoot_fraction, spec.settling_time_s, d.gains.damping_ratio, d.gains.natural_frequency_rad_s,
          d.gains.kp_1_s2, d.gains.kv_1_s);
    } else {
      std::printf("overshoot %.4g %%, settling %.4g s (2 %% band)\n", 100.0 * spec.overshoot_fraction,
                  spec.settling_time_s);
      std::printf("  damping ratio     zeta = %.4f\n  natural frequency wn   = %.4f rad/s\n", d.gains.damping_ratio,
                  d.gains.natural_frequency_rad_s);
      std::printf("  Kp = wn^2         = %.4f 1/s^2\n  Kv = 2 zeta wn    = %.4f 1/s\n", d.gains.kp_1_s2,
                  d.gains.kv_1_s);
    }
    return 0;
  });
}
