#pragma once
// Rewrites a recording whose writer was killed (no summary, no footer, maybe a
// cut-off last chunk) into a complete, indexed MCAP file that seeking readers
// open: every message read_mcap_stream() finds, on the same topics and
// schemas, with the same times and payloads. Meant for Recorder's own files
// (json messages, jsonschema schemas): the output always declares those encodings.

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "rig/record/recorder.hpp"

namespace rig::record {

//! What recover_mcap() did.
struct RecoverResult {
  std::uint64_t messages = 0;       //!< messages copied
  std::uint32_t channels = 0;       //!< channels copied
  std::vector<std::string> errors;  //!< what the stream reader reported about the input
  bool input_was_complete = false;  //!< the input already had a valid footer
};

//! Reads `input` (the bytes of a possibly truncated MCAP file) and writes a complete
//! file to `output` with `options`. Channels are re-added in ascending id order, so
//! files from Recorder (ids 1..n) keep their channel ids; sequences are renumbered
//! per channel from 0, which keeps them for a gap-free file. Throws std::system_error
//! if `output` cannot be created.
RecoverResult recover_mcap(std::span<const std::uint8_t> input, const std::filesystem::path& output,
                           RecorderOptions options = {});

}  // namespace rig::record
