#include "rig/record/recover.hpp"

#include <map>
#include <stdexcept>

#include "rig/record/mcap_reader.hpp"

namespace rig::record {

RecoverResult recover_mcap(std::span<const std::uint8_t> input, const std::filesystem::path& output,
                           RecorderOptions options) {
  McapReadResult read = read_mcap_stream(input);
  RecoverResult result;
  result.errors = read.errors;
  result.input_was_complete = read.complete;
  if (!read.library.empty()) options.library = read.library;
  options.profile = read.profile;
  Recorder rec(output, options);
  std::map<std::uint16_t, ChannelId> new_id;
  for (const auto& [id, channel] : read.channels) {
    const auto schema = read.schemas.find(channel.schema_id);
    const std::string name = schema == read.schemas.end() ? "" : schema->second.name;
    const std::string data = schema == read.schemas.end() ? "" : schema->second.data;
    try {
      new_id[id] = rec.add_channel(channel.topic, name, data);
      ++result.channels;
    } catch (const std::invalid_argument& e) {  // a second channel on one topic
      result.errors.push_back("channel " + std::to_string(id) + " dropped: " + e.what());
    }
  }
  for (const auto& m : read.messages) {
    const auto it = new_id.find(m.channel_id);
    if (it == new_id.end()) continue;
    rec.write(it->second, m.log_time_ns, m.publish_time_ns, m.data);
    ++result.messages;
  }
  rec.close();
  return result;
}

}  // namespace rig::record
