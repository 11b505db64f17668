#include "firmware/config/config_file.hpp"

#include <cmath>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>
#include <vector>

#include "firmware/config/config_text_limits.hpp"
#include "firmware/config/toml_library.hpp"
#include "firmware/control/digging_controller.hpp"
#include "firmware/control/gain_design.hpp"
#include "firmware/control/sampled_data_design.hpp"
#include "firmware/model/hydraulic_cylinders.hpp"

namespace excavator::config {
namespace {

std::string describe(const toml::node& node) {
  std::ostringstream s;
  if (node.is_table()) return "a table";
  if (node.is_array()) return "an array";
  node.visit([&s](const auto& v) { s << v; });
  return s.str();
}

// Looks keys up in a chain of tables (user overrides first, then defaults) and records which
// keys of the user's file were understood, so the rest can be reported as unknown.
class Binder {
 public:
  Binder(const toml::table& user, const toml::table& defaults, std::string source)
      : user_(user), defaults_(defaults), source_(std::move(source)) {}

  // `paths` are tried in order in the user's table, then in the defaults.
  const toml::node& find(std::initializer_list<std::string_view> paths) {
    for (std::string_view p : paths) {
      known_.insert(std::string(p));
      if (const toml::node* n = user_.at_path(p).node()) {
        current_source_ = source_;
        current_key_ = std::string(p);
        return *n;
      }
    }
    for (std::string_view p : paths) {
      if (const toml::node* n = defaults_.at_path(p).node()) {
        current_source_ = "built-in defaults";
        current_key_ = std::string(p);
        return *n;
      }
    }
    fail(std::string(*paths.begin()), "is missing (and has no default)");
  }

  // The message names the file the offending key came from: the user's file when it sets
  // that key (or, for a cross check, the key just read), else the built-in defaults; and the
  // line of the key in the user's file, when the user's file sets it or the related key.
  [[noreturn]] void fail(const std::string& key, const std::string& what, const std::string& related_key = "") const {
    const toml::node* in_user = user_.at_path(key).node();
    if (in_user == nullptr && !related_key.empty()) in_user = user_.at_path(related_key).node();
    const bool from_user = in_user != nullptr || (key == current_key_ && current_source_ == source_);
    std::string where = from_user ? source_ : std::string("built-in defaults");
    if (in_user != nullptr) where += ":" + std::to_string(in_user->source().begin.line);
    throw ConfigError(key, where + ": key '" + key + "' " + what);
  }

  double number(std::initializer_list<std::string_view> paths, double min, double max, bool min_open = false) {
    const toml::node& n = find(paths);
    std::optional<double> v;
    if (n.is_floating_point()) v = n.value<double>();
    if (n.is_integer()) v = static_cast<double>(*n.value<std::int64_t>());
    if (!v) fail(current_key_, "must be a number (got " + describe(n) + ")");
    check_range(*v, min, max, min_open);
    return *v;
  }

  std::int64_t integer(std::initializer_list<std::string_view> paths, std::int64_t min, std::int64_t max) {
    const toml::node& n = find(paths);
    if (!n.is_integer()) fail(current_key_, "must be an integer (got " + describe(n) + ")");
    const std::int64_t v = *n.value<std::int64_t>();
    if (v < min || v > max) {
      fail(current_key_,
           "must lie in [" + std::to_string(min) + ", " + std::to_string(max) + "] (got " + std::to_string(v) + ")");
    }
    return v;
  }

  bool boolean(std::initializer_list<std::string_view> paths) {
    const toml::node& n = find(paths);
    if (!n.is_boolean()) fail(current_key_, "must be true or false (got " + describe(n) + ")");
    return *n.value<bool>();
  }

  std::string choice(std::initializer_list<std::string_view> paths, const std::vector<std::string>& allowed) {
    const toml::node& n = find(paths);
    std::string list;
    for (const std::string& a : allowed) list += (list.empty() ? "\"" : ", \"") + a + "\"";
    if (!n.is_string()) fail(current_key_, "must be one of " + list + " (got " + describe(n) + ")");
    const std::string v = *n.value<std::string>();
    for (const std::string& a : allowed) {
      if (v == a) return v;
    }
    fail(current_key_, "must be one of " + list + " (got \"" + v + "\")");
  }

  // Any string, at most `max_length` characters, without control characters (a path).
  std::string text(std::initializer_list<std::string_view> paths, std::size_t max_length) {
    const toml::node& n = find(paths);
    if (!n.is_string()) fail(current_key_, "must be a string (got " + describe(n) + ")");
    const std::string v = *n.value<std::string>();
    if (v.size() > max_length) fail(current_key_, "is longer than " + std::to_string(max_length) + " characters");
    for (const char ch : v) {
      if (static_cast<unsigned char>(ch) < 0x20U || ch == 0x7F) fail(current_key_, "holds a control character");
    }
    return v;
  }

  template <int N>
  Eigen::Matrix<double, N, 1> vector(std::initializer_list<std::string_view> paths, double min, double max) {
    const toml::node& n = find(paths);
    const toml::array* a = n.as_array();
    if (a == nullptr || a->size() != static_cast<std::size_t>(N)) {
      fail(current_key_, "must be an array of " + std::to_string(N) + " numbers (got " + describe(n) + ")");
    }
    Eigen::Matrix<double, N, 1> out;
    for (int i = 0; i < N; ++i) {
      const toml::node& e = *a->get(static_cast<std::size_t>(i));
      std::optional<double> v;
      if (e.is_floating_point()) v = e.value<double>();
      if (e.is_integer()) v = static_cast<double>(*e.value<std::int64_t>());
      if (!v) fail(current_key_, "element " + std::to_string(i) + " must be a number (got " + describe(e) + ")");
      check_range(*v, min, max, false);
      out(i) = *v;
    }
    return out;
  }

  // Every key of the user's file that no binding asked for: a typo or a key of another version.
  void reject_unknown_keys() const { walk(user_, ""); }

  [[nodiscard]] const std::string& current_key() const { return current_key_; }

 private:
  void check_range(double v, double min, double max, bool min_open) const {
    if (!std::isfinite(v)) fail(current_key_, "must be finite");
    const bool low = min_open ? !(v > min) : !(v >= min);
    if (low || !(v <= max)) {
      std::ostringstream s;
      s << "must lie in " << (min_open ? "(" : "[") << min << ", " << max << "] (got " << v << ")";
      fail(current_key_, s.str());
    }
  }

  void walk(const toml::table& t, const std::string& prefix) const {
    for (const auto& [k, node] : t) {
      const std::string key = prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
      if (const toml::table* sub = node.as_table()) {
        // An empty table that is not one of ours (a misspelled [modle]) is an error too.
        if (sub->empty() && defaults_.at_path(key).node() == nullptr) {
          throw ConfigError(key, source_ + ":" + std::to_string(sub->source().begin.line) + ": unknown table '[" + key +
                                     "]' (see config/default.toml for every key)");
        }
        walk(*sub, key);
      } else if (known_.count(key) == 0) {
        throw ConfigError(key, source_ + ":" + std::to_string(node.source().begin.line) + ": unknown key '" + key +
                                   "' (see config/default.toml for every key)");
      }
    }
  }

  const toml::table& user_;
  const toml::table& defaults_;
  std::string source_;
  std::string current_source_;
  std::string current_key_;
  std::set<std::string> known_;
};

constexpr double kHuge = 1e12;

// Timing ranges (config/default.toml [timing] and docs/RELIABILITY.md say why).
constexpr double kMinSamplePeriod_s = 1e-4;
constexpr double kMaxSamplePeriod_s = 1.0;
constexpr double kMinSubinterval_s = 1e-5;
constexpr double kMaxSubinterval_s = 0.1;
constexpr int kMaxSubintervalsPerSample = 1000;
constexpr double kMaxRunSubintervals = 1e6;
constexpr double kMaxPlantWaitSubintervals = 3.6e6;

// Binds one ExcavatorParameters from `prefix` ("model" or "plant.model"), falling back to
// "model" for the plant so that [model] changes both machines.
model::ExcavatorParameters bind_excavator(Binder& b, const std::string& prefix) {
  const bool plant = prefix != "model";
  auto num = [&](const std::string& key, double min, double max, bool open = false) {
    const std::string own = prefix + "." + key;
    const std::string shared = "model." + key;
    return plant ? b.number({own, shared}, min, max, open) : b.number({shared}, min, max, open);
  };
  auto integer = [&](const std::string& key, std::int64_t min, std::int64_t max) {
    const std::string own = prefix + "." + key;
    const std::string shared = "model." + key;
    return plant ? b.integer({own, shared}, min, max) : b.integer({shared}, min, max);
  };
  auto vec3 = [&](const std::string& key, double min, double max) {
    const std::string own = prefix + "." + key;
    const std::string shared = "model." + key;
    return plant ? b.vector<3>({own, shared}, min, max) : b.vector<3>({shared}, min, max);
  };
  auto vec2 = [&](const std::string& key, double min, double max) {
    const std::string own = prefix + "." + key;
    const std::string shared = "model." + key;
    return plant ? b.vector<2>({own, shared}, min, max) : b.vector<2>({shared}, min, max);
  };
  auto link = [&](const std::string& name) {
    model::LinkParameters l;
    l.length_m = num(name + ".length_m", 0.0, 100.0, true);
    l.mass_kg = num(name + ".mass_kg", 0.0, kHuge, true);
    l.com_from_joint_m = num(name + ".com_from_joint_m", 0.0, 100.0);
    l.inertia_about_com_kg_m2 = num(name + ".inertia_about_com_kg_m2", 0.0, kHuge, true);
    return l;
  };
  auto sizing = [&](const std::string& name) {
    model::CylinderSizing s;
    s.count = static_cast<int>(integer("hydraulics." + name + ".count", 1, 8));
    s.bore_m = num("hydraulics." + name + ".bore_m", 0.0, 2.0, true);
    s.rod_m = num("hydraulics." + name + ".rod_m", 0.0, 2.0, true);
    if (!(s.rod_m < s.bore_m)) {
      b.fail(prefix + ".hydraulics." + name + ".rod_m",
             "must be smaller than " + prefix + ".hydraulics." + name + ".bore_m",
             prefix + ".hydraulics." + name + ".bore_m");
    }
    return s;
  };
  auto lever = [&](const std::string& name) {
    model::LeverCylinderGeometry g;
    g.base_pin_radius_m = num("hydraulics." + name + ".base_pin_radius_m", 0.0, 100.0, true);
    g.rod_pin_radius_m = num("hydraulics." + name + ".rod_pin_radius_m", 0.0, 100.0, true);
    g.pin_angle_offset_rad = num("hydraulics." + name + ".pin_angle_offset_rad", -10.0, 10.0);
    return g;
  };

  model::ExcavatorParameters p;
  p.swing_offset_a1_m = num("swing_offset_a1_m", -100.0, 100.0);
  p.gravity_m_s2 = num("gravity_m_s2", 0.0, 100.0);
  p.bucket_width_m = num("bucket_width_m", 0.0, 100.0, true);
  p.bucket_volume_m3 = num("bucket_volume_m3", 0.0, 1000.0, true);
  p.bucket_attack_offset_rad = num("bucket_attack_offset_rad", -3.2, 3.2);
  p.viscous_friction_Nms_rad = vec3("viscous_friction_Nms_rad", 0.0, kHuge);
  p.boom = link("boom");
  p.arm = link("arm");
  p.bucket = link("bucket");
  const char* joints[] = {"theta2_rad", "theta3_rad", "theta4_rad"};
  for (int i = 0; i < model::kJoints; ++i) {
    const Eigen::Vector2d range = vec2(std::string("joint_limits.") + joints[i], -3.2, 3.2);
    if (!(range(0) < range(1))) b.fail(b.current_key(), "must be [lower, upper] with lower < upper");
    p.joint_limits.lower_rad(i) = range(0);
    p.joint_limits.upper_rad(i) = range(1);
  }
  model::HydraulicParameters& h = p.hydraulics;
  h.system_pressure_Pa = num("hydraulics.system_pressure_Pa", 0.0, 1e9, true);
  h.boom = sizing("boom");
  h.arm = sizing("arm");
  h.bucket = sizing("bucket");
  h.boom_geometry = lever("boom");
  h.arm_geometry = lever("arm");
  model::BucketLinkageGeometry& k = h.bucket_linkage;
  k.bucket_pin_radius_m = num("hydraulics.bucket.bucket_pin_radius_m", 0.0, 10.0, true);
  k.bucket_pin_angle_rad = num("hydraulics.bucket.bucket_pin_angle_rad", -10.0, 10.0);
  k.rocker_pivot_m = vec2("hydraulics.bucket.rocker_pivot_m", -10.0, 10.0);
  k.rocker_length_m = num("hydraulics.bucket.rocker_length_m", 0.0, 10.0, true);
  k.coupler_length_m = num("hydraulics.bucket.coupler_length_m", 0.0, 10.0, true);
  k.cylinder_base_m = vec2("hydraulics.bucket.cylinder_base_m", -100.0, 100.0);
  const std::int64_t branch = integer("hydraulics.bucket.assembly_branch", -1, 1);
  if (branch == 0) b.fail(b.current_key(), "must be +1 or -1");
  k.assembly_branch = static_cast<double>(branch);
  return p;
}

// The controller divides by Γ: every cylinder must have a moment arm over its joint's whole
// range, or some reachable pose could not be commanded.
void check_actuation_over_limits(Binder& b, const model::ExcavatorParameters& p, const std::string& prefix) {
  constexpr int kSteps = 400;
  const char* names[] = {"boom", "arm", "bucket"};
  for (int i = 0; i < model::kJoints; ++i) {
    model::JointVector theta = 0.5 * (p.joint_limits.lower_rad + p.joint_limits.upper_rad);
    double sign = 0.0;
    for (int s = 0; s <= kSteps; ++s) {
      theta(i) = p.joint_limits.lower_rad(i) +
                 (p.joint_limits.upper_rad(i) - p.joint_limits.lower_rad(i)) * s / static_cast<double>(kSteps);
      const model::CylinderState c = model::cylinder_state(p.hydraulics, theta);
      const double arm = c.moment_arm_m(i);
      const auto where = [&] {
        std::ostringstream text;
        text << "(at joint angle " << theta(i) << " rad)";
        return text.str();
      };
      if (!c.assembled) b.fail(prefix + ".hydraulics." + names[i], "geometry does not assemble " + where());
      if (std::abs(arm) < control::kMinimumMomentArm_m || (sign != 0.0 && arm * sign < 0.0)) {
        b.fail(prefix + ".hydraulics." + names[i],
               "geometry gives no moment arm (dL/dθ crosses zero) within the joint limits " + where());
      }
      sign = arm > 0.0 ? 1.0 : -1.0;
    }
  }
}

model::SoilLayer bind_layer(Binder& b, const std::string& name) {
  model::SoilLayer l;
  l.cutting_resistance_N_m2 = b.number({"soil." + name + ".cutting_resistance_N_m2"}, 0.0, kHuge);
  l.friction_coefficient = b.number({"soil." + name + ".friction_coefficient"}, 0.0, 10.0);
  l.filling_resistance_N_m3 = b.number({"soil." + name + ".filling_resistance_N_m3"}, 0.0, kHuge);
  l.density_kg_m3 = b.number({"soil." + name + ".density_kg_m3"}, 0.0, 1e5);
  return l;
}

// [plant.soil.*]: the true soil's resistances and density, falling back to [soil.*].
model::SoilLayer bind_plant_layer(Binder& b, const std::string& name, const model::SoilLayer& expected) {
  model::SoilLayer l = expected;  // the friction coefficient is not overlaid
  const std::string own = "plant.soil." + name + ".";
  const std::string shared = "soil." + name + ".";
  l.cutting_resistance_N_m2 =
      b.number({own + "cutting_resistance_N_m2", shared + "cutting_resistance_N_m2"}, 0.0, kHuge);
  l.filling_resistance_N_m3 =
      b.number({own + "filling_resistance_N_m3", shared + "filling_resistance_N_m3"}, 0.0, kHuge);
  l.density_kg_m3 = b.number({own + "density_kg_m3", shared + "density_kg_m3"}, 0.0, 1e5);
  return l;
}

// [controller.robust] (robust_law_settings.hpp), with the checks that keep its design finite.
control::RobustLawSettings bind_robust_law(Binder& b, const config::TimingConfig& timing) {
  control::RobustLawSettings r;
  r.actuator_time_constant_s = b.number({"controller.robust.actuator_time_constant_s"}, 0.0, 1.0);
  r.overshoot_fraction = b.number({"controller.robust.overshoot_fraction"}, 0.0, 1.0, true);
  if (!(r.overshoot_fraction < 1.0)) b.fail(b.current_key(), "must be below 1");
  r.settling_time_s =
      b.number({"controller.robust.settling_time_s"}, config::kMinSettlingTime_s, config::kMaxSettlingTime_s);
  r.actuator_pole_z = b.number({"controller.robust.actuator_pole_z"}, -0.99, 0.99);
  // Up to the subinterval's Nyquist rate: beyond it the observer's poles would alias.
  const double nyquist_rad_s = 3.14159265358979 / timing.subinterval_s;
  r.observer_bandwidth_rad_s = b.number({"controller.robust.observer_bandwidth_rad_s"}, 0.0, nyquist_rad_s, true);
  r.disturbance_rejection = b.number({"controller.robust.disturbance_rejection"}, 0.0, 1.0);
  r.disturbance_filter_time_constant_s = b.number({"controller.robust.disturbance_filter_time_constant_s"}, 0.0, 10.0);
  r.force_filter_time_constant_s = b.number({"controller.robust.force_filter_time_constant_s"}, 0.0, 1.0);
  const control::HeldLag lag{timing.sample_period_s, r.actuator_time_constant_s};
  const control::SampledDesign design = control::design_sampled_gains(
      control::TransientSpec{r.overshoot_fraction, r.settling_time_s}, lag, r.actuator_pole_z);
  if (design.status != control::SampledDesignStatus::ok) {
    b.fail("controller.robust.settling_time_s",
           "with controller.robust.overshoot_fraction, actuator_time_constant_s and actuator_pole_z gives no "
           "sampled-data gains",
           "controller.robust.overshoot_fraction");
  }
  return r;
}

std::string file_type_name(std::filesystem::file_type type) {
  switch (type) {
    case std::filesystem::file_type::directory: return "a directory";
    case std::filesystem::file_type::fifo: return "a FIFO";
    case std::filesystem::file_type::socket: return "a socket";
    case std::filesystem::file_type::block: return "a block device";
    case std::filesystem::file_type::character: return "a character device";
    default: return "of another kind";
  }
}

toml::table parse_table(std::string_view text, std::string_view source) {
  try {
    return toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    std::ostringstream s;
    s << source << ":" << e.source().begin.line << ":" << e.source().begin.column
      << ": not valid TOML: " << e.description();
    throw ConfigError("", s.str());
  }
}

// [timing], with the ranges and cross checks that keep a run finite (config/default.toml).
config::TimingConfig bind_timing(Binder& b) {
  config::TimingConfig t;
  t.sample_period_s = b.number({"timing.sample_period_s"}, kMinSamplePeriod_s, kMaxSamplePeriod_s);
  t.subinterval_s = b.number({"timing.subinterval_s"}, kMinSubinterval_s, kMaxSubinterval_s);
  const double ratio = t.sample_period_s / t.subinterval_s;
  if (!(ratio >= 1.0 && ratio <= static_cast<double>(kMaxSubintervalsPerSample) + 0.5) ||
      std::abs(ratio - std::round(ratio)) > 1e-9 * ratio) {
    b.fail("timing.sample_period_s",
           "must be a whole multiple, 1 to " + std::to_string(kMaxSubintervalsPerSample) +
               " times, of timing.subinterval_s",
           "timing.subinterval_s");
  }
  const auto whole_samples = [&](std::string_view key) {
    const double seconds = b.number({key}, 0.0, 60.0);
    const double samples = seconds / t.sample_period_s;
    if (std::abs(samples - std::round(samples)) > 1e-9 * (1.0 + samples)) {
      b.fail(std::string(key), "must be a whole number of timing.sample_period_s");
    }
    return static_cast<int>(std::lround(samples));
  };
  t.hold_before_dig_samples = whole_samples("timing.hold_before_dig_s");
  t.hold_after_dig_samples = whole_samples("timing.hold_after_dig_s");
  return t;
}

// What one run simulates and logs, in samples and subintervals, checked against the bounds
// that keep excavator-sim finite and excavator-plant's log allocatable.
void check_run_length(Binder& b, const config::DigConfiguration& c) {
  const double samples = c.trajectory.duration_s / c.timing.sample_period_s;
  if (!(samples >= 1.0)) {
    b.fail("trajectory.duration_s", "must last at least one timing.sample_period_s (the stroke needs a sample)",
           "timing.sample_period_s");
  }
  const double run_subintervals = (samples + c.timing.hold_before_dig_samples + c.timing.hold_after_dig_samples) *
                                  c.timing.subintervals_per_sample();
  if (run_subintervals > kMaxRunSubintervals) {
    b.fail("trajectory.duration_s",
           "with timing.hold_before_dig_s and timing.hold_after_dig_s makes a run of " +
               std::to_string(static_cast<long long>(run_subintervals)) + " subintervals; at most " +
               std::to_string(static_cast<long long>(kMaxRunSubintervals)) + " are allowed",
           "timing.subinterval_s");
  }
  // excavator-plant keeps a log record for every subinterval it may wait for the controller.
  if (c.runtime.plant_wait_timeout_s / c.timing.subinterval_s > kMaxPlantWaitSubintervals) {
    b.fail("runtime.plant_wait_timeout_s",
           "spans more than " + std::to_string(static_cast<long long>(kMaxPlantWaitSubintervals)) +
               " subintervals of timing.subinterval_s",
           "timing.subinterval_s");
  }
}

// How the two processes guard each other on the bus (docs/RUNTIME.md).
config::RuntimeConfig bind_runtime(Binder& b) {
  config::RuntimeConfig r;
  r.sensor_timeout_subintervals = static_cast<int>(b.integer({"runtime.sensor_timeout_subintervals"}, 1, 1000));
  r.sensor_blackout_subintervals = static_cast<int>(b.integer({"runtime.sensor_blackout_subintervals"}, 1, 100000));
  if (r.sensor_blackout_subintervals < r.sensor_timeout_subintervals) {
    b.fail(b.current_key(), "must be at least runtime.sensor_timeout_subintervals (" +
                                std::to_string(r.sensor_timeout_subintervals) + ")");
  }
  r.following_error_limit_rad = b.number({"runtime.following_error_limit_rad"}, 0.0, 10.0, true);
  r.command_timeout_subintervals = static_cast<int>(b.integer({"runtime.command_timeout_subintervals"}, 1, 1000));
  r.lockstep_reply_timeout_s = b.number({"runtime.lockstep_reply_timeout_s"}, 0.0, 10.0, true);
  r.lockstep_command_timeout_s = b.number({"runtime.lockstep_command_timeout_s"}, 0.0, 60.0, true);
  r.status_period_s = b.number({"runtime.status_period_s"}, 0.0, 10.0, true);
  r.plant_wait_timeout_s = b.number({"runtime.plant_wait_timeout_s"}, 0.0, 3600.0, true);
  r.rehearse_before_loop = b.boolean({"runtime.rehearse_before_loop"});
  return r;
}

// The plan's source: the planned stroke of [trajectory], or a taught plan file
// (docs/TEACH_AND_REPEAT.md).
config::TrajectoryChoice bind_trajectory_choice(Binder& b) {
  config::TrajectoryChoice choice;
  choice.source = b.choice({"trajectory.source"}, {"planned", "taught"}) == "taught"
                      ? config::TrajectorySource::taught
                      : config::TrajectorySource::planned;
  choice.taught_plan_file = b.text({"trajectory.taught_plan_file"}, 4096);
  if (choice.source == config::TrajectorySource::taught && choice.taught_plan_file.empty()) {
    b.fail("trajectory.taught_plan_file", "must name the plan file when trajectory.source is \"taught\"",
           "trajectory.source");
  }
  return choice;
}

// excavator-teleop's operator assist.
config::TeleopConfig bind_teleop(Binder& b) {
  config::TeleopConfig t;
  t.max_rate_rad_s = b.vector<3>({"teleop.max_rate_rad_s"}, 0.0, 10.0);
  if (!(t.max_rate_rad_s.array() > 0.0).all()) b.fail(b.current_key(), "must be positive for every joint");
  t.natural_frequency_rad_s = b.number({"teleop.natural_frequency_rad_s"}, 0.0, 1000.0, true);
  t.damping_ratio = b.number({"teleop.damping_ratio"}, 0.0, 10.0, true);
  return t;
}

}  // namespace

config::DigConfiguration load_dig_configuration_from_text(std::string_view user_toml, std::string_view source_name) {
  check_config_text_limits(user_toml, source_name);
  const toml::table user = parse_table(user_toml, source_name);
  // The built-in text never changes: parsed once per process (a thread-safe local static).
  static const toml::table defaults = parse_table(default_configuration_toml(), "built-in defaults");
  Binder b(user, defaults, std::string(source_name));
  config::DigConfiguration c;

  c.timing = bind_timing(b);
  c.runtime = bind_runtime(b);

  c.nominal = bind_excavator(b, "model");
  check_actuation_over_limits(b, c.nominal, "model");
  c.plant.model = bind_excavator(b, "plant.model");
  check_actuation_over_limits(b, c.plant.model, "plant.model");

  c.soil.surface_z_m = b.number({"soil.surface_z_m"}, -100.0, 100.0);
  c.soil.force_angle_rad = b.number({"soil.force_angle_rad"}, -1.6, 1.6);
  c.soil.bilayer_interface_depth_m = b.number({"soil.bilayer_interface_depth_m"}, 0.0, 100.0, true);
  c.soil.silty_clay = bind_layer(b, "silty_clay");
  c.soil.lower_layer = bind_layer(b, "lower_layer");

  c.trajectory.start_m = b.vector<2>({"trajectory.start_m"}, -100.0, 100.0);
  c.trajectory.end_m = b.vector<2>({"trajectory.end_m"}, -100.0, 100.0);
  c.trajectory.depth_m = b.number({"trajectory.depth_m"}, 0.0, 100.0);
  c.trajectory.depth_profile_exponent = static_cast<int>(b.integer({"trajectory.depth_profile_exponent"}, 2, 64));
  if (c.trajectory.depth_profile_exponent % 2 != 0) b.fail(b.current_key(), "must be even");
  c.trajectory.duration_s = b.number({"trajectory.duration_s"}, 0.0, 1e4, true);
  const double samples = c.trajectory.duration_s / c.timing.sample_period_s;
  if (samples > static_cast<double>(control::kMaxTrajectorySamples - 3)) {
    b.fail("trajectory.duration_s", "needs " + std::to_string(static_cast<long>(samples)) +
                                        " samples; the firmware holds at most " +
                                        std::to_string(control::kMaxTrajectorySamples - 3));
  }
  check_run_length(b, c);
  c.trajectory_choice = bind_trajectory_choice(b);
  c.teleop = bind_teleop(b);

  c.controller.transient.overshoot_fraction = b.number({"controller.overshoot_fraction"}, 0.0, 1.0, true);
  if (!(c.controller.transient.overshoot_fraction < 1.0)) b.fail(b.current_key(), "must be below 1");
  c.controller.transient.settling_time_s =
      b.number({"controller.settling_time_s"}, config::kMinSettlingTime_s, config::kMaxSettlingTime_s);
  const control::GainDesign gains = control::design_pd_gains(c.controller.transient);
  if (gains.status != control::GainDesignStatus::ok || !std::isfinite(gains.gains.kp_1_s2) ||
      !std::isfinite(gains.gains.kv_1_s)) {
    b.fail("controller.settling_time_s", "with controller.overshoot_fraction gives no finite gains Kp, Kv",
           "controller.overshoot_fraction");
  }
  c.controller.force_gain_kf = b.vector<3>({"controller.force_gain_kf"}, -10.0, 10.0);
  c.controller.reduced_model = b.boolean({"controller.reduced_model"});
  c.controller.expected_soil = b.choice({"controller.expected_soil"}, {"silty_clay", "none"}) == "none"
                                   ? config::ExpectedSoil::none
                                   : config::ExpectedSoil::silty_clay;
  c.controller.law = b.choice({"controller.law"}, {"paper", "robust"}) == "robust" ? control::ControlLaw::robust
                                                                                   : control::ControlLaw::paper;
  c.controller.robust = bind_robust_law(b, c.timing);

  c.plant.actuator = b.choice({"plant.actuator"}, {"ideal", "first_order"}) == "first_order"
                         ? config::ActuatorKind::first_order
                         : config::ActuatorKind::ideal;
  c.plant.actuator_time_constant_s = b.number({"plant.actuator_time_constant_s"}, 0.0, 10.0, true);
  c.plant.encoder_resolution_rev = b.number({"plant.encoder_resolution_rev"}, 0.0, 0.1);
  c.plant.force_sensor_noise_N = b.number({"plant.force_sensor_noise_N"}, 0.0, 1e7);
  c.plant.noise_seed = static_cast<std::uint32_t>(b.integer({"plant.noise_seed"}, 0, 4294967295LL));
  c.plant.soil.silty_clay = bind_plant_layer(b, "silty_clay", c.soil.silty_clay);
  c.plant.soil.lower_layer = bind_plant_layer(b, "lower_layer", c.soil.lower_layer);
  // Only a real overlay replaces the plant's soil, so code that sets c.soil itself still gets it.
  const auto same = [](const model::SoilLayer& a, const model::SoilLayer& b2) {
    return a.cutting_resistance_N_m2 == b2.cutting_resistance_N_m2 &&
           a.filling_resistance_N_m3 == b2.filling_resistance_N_m3 && a.density_kg_m3 == b2.density_kg_m3;
  };
  c.plant.soil.set =
      !same(c.plant.soil.silty_clay, c.soil.silty_clay) || !same(c.plant.soil.lower_layer, c.soil.lower_layer);

  b.reject_unknown_keys();
  return c;
}

config::DigConfiguration load_dig_configuration(const std::optional<std::filesystem::path>& user_file) {
  if (!user_file) return load_dig_configuration_from_text("", "built-in defaults");
  const std::string name = user_file->string();
  // stat before open: opening a FIFO would block until a writer comes, and a directory opens
  // as an empty stream on Linux.
  std::error_code error;
  const std::filesystem::file_status status = std::filesystem::status(*user_file, error);
  if (error || status.type() == std::filesystem::file_type::not_found) {
    throw ConfigError("", name + ": cannot open the configuration file (" +
                              (error ? error.message() : std::string("no such file")) + ")");
  }
  if (status.type() != std::filesystem::file_type::regular) {
    throw ConfigError(
        "", name + ": not a regular file (" + file_type_name(status.type()) + "); --config takes a TOML file");
  }
  const std::uintmax_t size = std::filesystem::file_size(*user_file, error);
  if (!error && size > kMaxConfigFileBytes) {
    throw ConfigError("", name + ": " + std::to_string(size) + " bytes; a configuration file is at most " +
                              std::to_string(kMaxConfigFileBytes) + " bytes (1 MiB)");
  }
  std::ifstream in(*user_file, std::ios::binary);
  if (!in) throw ConfigError("", name + ": cannot open the configuration file");
  // At most one byte more than the limit is read, so a file that grew since stat() is refused
  // by the text check without being read whole.
  std::string text(kMaxConfigFileBytes + 1, '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  if (in.bad()) throw ConfigError("", name + ": cannot read the configuration file");
  text.resize(static_cast<std::size_t>(in.gcount()));
  config::DigConfiguration loaded = load_dig_configuration_from_text(text, name);
  // A relative taught plan is found next to the file that names it, wherever the program runs.
  std::string& plan_file = loaded.trajectory_choice.taught_plan_file;
  if (!plan_file.empty() && std::filesystem::path(plan_file).is_relative()) {
    plan_file = (user_file->parent_path() / plan_file).lexically_normal().string();
  }
  return loaded;
}

}  // namespace excavator::config
