#include "firmware/program/link_counters_json.hpp"

namespace excavator::program {

void write_link_counters(JsonWriter& json, const hal::link::RejectionCounters& rejected,
                         const hal::link::SendCounters& sends) {
  json.key("rejected_frames").begin_object();
  json.key("bad_crc").integer(rejected.bad_crc);
  json.key("bad_counter").integer(rejected.bad_counter);
  json.key("wrong_length").integer(rejected.wrong_length);
  json.key("out_of_range").integer(rejected.out_of_range);
  json.key("foreign_id").integer(rejected.foreign_id);
  json.key("total").integer(rejected.total());
  json.end_object();
  json.key("lost_frames").integer(rejected.lost);
  json.key("frames_sent").integer(sends.sent);
  json.key("frames_not_encodable").integer(sends.unencodable);
}

}  // namespace excavator::program
