#pragma once
/// The bus counters both node programs report in their JSON file (controller.json,
/// plant.json): frames rejected by reason, frames lost by counter gaps, frames sent and not
/// encodable. One writer, so that both files name them alike.
#include "firmware/program/json_writer.hpp"
#include "hal/link/frame_packing.hpp"
#include "hal/link/receive_verdict.hpp"

namespace excavator::program {

/// Writes the members rejected_frames {bad_crc, bad_counter, wrong_length, out_of_range,
/// foreign_id, total}, lost_frames, frames_sent and frames_not_encodable into the open object.
void write_link_counters(JsonWriter& json, const hal::link::RejectionCounters& rejected,
                         const hal::link::SendCounters& sends);

}  // namespace excavator::program
