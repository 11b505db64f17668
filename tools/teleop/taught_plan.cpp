#include "tools/teleop/taught_plan.hpp"

#include <Eigen/Cholesky>
#include <cmath>
#include <span>

#include "firmware/model/force_sensor_frame.hpp"
#include "firmware/model/kinematics.hpp"
#include "firmware/model/soil_reaction.hpp"
#include "firmware/program/csv_file.hpp"
#include "firmware/program/stroke_plan.hpp"
#include "hal/protocol/e2e_frame.hpp"
#include "hal/protocol/excavator_messages.hpp"

namespace excavator::teleop {

namespace {

namespace protocol = hal::protocol;

// The frame's data through the codec, if its E2E CRC is right; null otherwise.
template <typename Message>
bool decode(const hal::can::LoggedFrame& frame, Message& out) {
  const std::span<const std::uint8_t> payload(frame.data.data(), frame.length);
  if (payload.size() != Message::kDlc || protocol::e2e_crc(Message::kE2eDataId, payload) != payload[0]) return false;
  const protocol::Unpacked<Message> unpacked = protocol::unpack<Message>(payload);
  if (!unpacked.ok()) return false;
  out = unpacked.msg;
  return true;
}

}  // namespace

TeachRecording read_teach_recording(trace::TraceReader& reader, const model::ExcavatorParameters& nominal) {
  TeachRecording rec;
  hal::can::LoggedFrame frame;
  bool have_boom_arm = false;
  EncoderSample pending;
  model::JointVector last_theta = model::JointVector::Zero();
  bool have_theta = false;
  bool have_first = false;
  std::int64_t first_ns = 0;
  std::int64_t dig_start_ns = 0;
  std::int64_t dig_end_ns = 0;
  bool dig_started = false;
  bool dig_ended = false;
  while (reader.next(frame)) {
    ++rec.frames;
    if (!have_first) {
      first_ns = frame.timestamp_ns;
      have_first = true;
    }
    if (frame.type != hal::can::LoggedFrameType::data || frame.extended) continue;
    const std::int64_t t_ns = frame.timestamp_ns;
    if (frame.id == protocol::EncoderBoomArm::kId) {
      protocol::EncoderBoomArm m;
      if (!decode(frame, m)) {
        ++rec.unusable_frames;
        have_boom_arm = false;
        continue;
      }
      pending.stamp_ns = t_ns;
      pending.theta_rad(0) = m.theta2_rad;
      pending.theta_rad(1) = m.theta3_rad;
      have_boom_arm = true;
    } else if (frame.id == protocol::EncoderBucket::kId) {
      protocol::EncoderBucket m;
      if (!decode(frame, m)) {
        ++rec.unusable_frames;
        have_boom_arm = false;
        continue;
      }
      // A set is the boom/arm frame and the bucket frame after it (the plant sends them in
      // that order each subinterval); the set's time is its first frame's.
      if (!have_boom_arm) continue;
      pending.theta_rad(2) = m.theta4_rad;
      rec.encoders.push_back(pending);
      last_theta = pending.theta_rad;
      have_theta = true;
      have_boom_arm = false;
    } else if (frame.id == protocol::BucketForce::kId) {
      protocol::BucketForce m;
      if (!decode(frame, m)) {
        ++rec.unusable_frames;
        continue;
      }
      if (!have_theta) continue;  // no bucket angle yet to turn it into the base frame
      const hal::io::SensorForce sensor{m.force_tangential_N, m.force_normal_N};
      ForceSample f;
      f.force_on_tip_N =
          model::sensor_to_tip_force(sensor, model::bucket_angle_rad(last_theta), nominal.bucket_attack_offset_rad);
      f.stamp_ns = t_ns;
      rec.forces.push_back(f);
    } else if (frame.id == protocol::ControllerStatus::kId) {
      protocol::ControllerStatus m;
      if (!decode(frame, m)) {
        ++rec.unusable_frames;
        continue;
      }
      if (m.controller_state == protocol::ControllerState::dig && !dig_started) {
        dig_start_ns = t_ns;
        dig_started = true;
      }
      if (m.controller_state == protocol::ControllerState::finished && dig_started && !dig_ended) {
        dig_end_ns = t_ns;
        dig_ended = true;
      }
    }
  }
  // Seconds from the dig's start, from the integer nanoseconds: seconds since the epoch in a
  // double keep only 0.2 µs, too coarse for the fit and the force boxes, and an origin where the
  // recording happened to begin would change the fits' last bits from one recording to another.
  rec.origin_ns = dig_started ? dig_start_ns : first_ns;
  const auto seconds = [&rec](std::int64_t stamp_ns) { return static_cast<double>(stamp_ns - rec.origin_ns) * 1e-9; };
  for (EncoderSample& e : rec.encoders) e.time_s = seconds(e.stamp_ns);
  for (ForceSample& f : rec.forces) f.time_s = seconds(f.stamp_ns);
  if (dig_started) rec.dig_start_s = 0.0;
  if (dig_ended) rec.dig_end_s = seconds(dig_end_ns);
  return rec;
}

bool fit_quadratic(std::span<const EncoderSample> encoders, double t_s, double half_window_s,
                   model::JointVector& theta_rad, model::JointVector& theta_dot_rad_s,
                   model::JointVector& theta_ddot_rad_s2) {
  // Normal equations of the least-squares fit in u = t − tk (centred: well conditioned).
  Eigen::Matrix3d normal = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d right = Eigen::Matrix3d::Zero();  // one column per joint
  int count = 0;
  for (const EncoderSample& e : encoders) {
    const double u = e.time_s - t_s;
    if (u < -half_window_s - 1e-9) continue;
    if (u > half_window_s + 1e-9) break;  // the readings are in time order
    const Eigen::Vector3d basis(1.0, u, u * u);
    normal.noalias() += basis * basis.transpose();
    right.noalias() += basis * e.theta_rad.transpose();
    ++count;
  }
  if (count < 3) return false;
  const Eigen::LDLT<Eigen::Matrix3d> solver(normal);
  if (solver.info() != Eigen::Success || !(solver.vectorD().array() > 0.0).all()) return false;
  const Eigen::Matrix3d coefficients = solver.solve(right);  // rows a, b, c; columns joints
  theta_rad = coefficients.row(0).transpose();
  theta_dot_rad_s = coefficients.row(1).transpose();
  theta_ddot_rad_s2 = 2.0 * coefficients.row(2).transpose();
  return theta_rad.allFinite() && theta_dot_rad_s.allFinite() && theta_ddot_rad_s2.allFinite();
}

std::vector<control::TaughtSample> taught_samples(const TeachRecording& recording,
                                                  const config::DigConfiguration& config, config::Scenario scenario,
                                                  const TeachSettings& settings) {
  if (recording.dig_start_s < 0.0) {
    throw TeachLogError("no ControllerStatus frame reports the state dig: not the log of a teach (or of a dig)");
  }
  if (recording.dig_end_s < 0.0) {
    throw TeachLogError("no ControllerStatus frame reports finished after dig: the teach did not end its dig");
  }
  const double period_s = settings.sample_period_s;
  const auto last =
      static_cast<std::size_t>(std::floor((recording.dig_end_s - recording.dig_start_s) / period_s + 1e-9));
  if (last + 1 > control::kMaxTrajectorySamples) {
    throw TeachLogError("the dig lasts " + std::to_string(recording.dig_end_s - recording.dig_start_s) +
                        " s; a plan holds at most " + std::to_string(control::kMaxTrajectorySamples) + " samples");
  }
  std::vector<control::TaughtSample> samples(last + 1);
  // Index of the first force reading not before the current box (the readings are in time order).
  std::size_t force_from = 0;
  std::size_t encoder_from = 0;
  const model::SoilProfile soil = config::expected_soil(config, scenario);
  const model::BucketCapacity bucket{config.nominal.bucket_width_m, config.nominal.bucket_volume_m3};
  model::SoilCutState cut;
  for (std::size_t k = 0; k <= last; ++k) {
    const double t_s = recording.dig_start_s + static_cast<double>(k) * period_s;
    control::TaughtSample& s = samples[k];
    s.time_s = static_cast<double>(k) * period_s;
    // The fit starts at the first reading that can be in its window.
    while (encoder_from < recording.encoders.size() &&
           recording.encoders[encoder_from].time_s < t_s - settings.half_window_s - 1e-9) {
      ++encoder_from;
    }
    const std::span<const EncoderSample> tail =
        std::span<const EncoderSample>(recording.encoders).subspan(encoder_from);
    if (!fit_quadratic(tail, t_s, settings.half_window_s, s.theta_rad, s.theta_dot_rad_s, s.theta_ddot_rad_s2)) {
      throw TeachLogError("fewer than 3 encoder readings within " + std::to_string(settings.half_window_s) +
                          " s of the plan sample at log time " + std::to_string(t_s) + " s");
    }
    while (force_from < recording.forces.size() && recording.forces[force_from].time_s < t_s - period_s / 2 - 1e-9) {
      ++force_from;
    }
    model::PlaneVector sum = model::PlaneVector::Zero();
    int n = 0;
    for (std::size_t i = force_from;
         i < recording.forces.size() && recording.forces[i].time_s < t_s + period_s / 2 - 1e-9; ++i) {
      sum += recording.forces[i].force_on_tip_N;
      ++n;
    }
    if (n > 0) s.expected_force_on_tip_N = sum / static_cast<double>(n);
    model::advance_cut(soil, bucket, cut, model::tip_position_m(config.nominal, s.theta_rad));
    s.expected_soil_volume_m3 = cut.volume_m3;
    s.expected_payload_kg = cut.mass_kg;
  }
  // The rest pose ends the plan, as the builder reads it (taught_trajectory.hpp).
  samples.back().theta_dot_rad_s.setZero();
  samples.back().theta_ddot_rad_s2.setZero();
  return samples;
}

void write_taught_plan(const std::filesystem::path& file, const std::vector<control::TaughtSample>& samples) {
  program::CsvWriter csv(file);
  const std::string header(program::kTaughtPlanHeader);
  csv.header(header.c_str());
  for (const control::TaughtSample& s : samples) {
    csv.value(s.time_s);
    for (int j = 0; j < 3; ++j) csv.value(s.theta_rad(j));
    for (int j = 0; j < 3; ++j) csv.value(s.theta_dot_rad_s(j));
    for (int j = 0; j < 3; ++j) csv.value(s.theta_ddot_rad_s2(j));
    csv.value(s.expected_force_on_tip_N.x());
    csv.value(s.expected_force_on_tip_N.y());
    csv.value(s.expected_soil_volume_m3);
    csv.value(s.expected_payload_kg);
    csv.end_row();
  }
  csv.close();
}

}  // namespace excavator::teleop
