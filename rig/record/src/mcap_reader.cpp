#include "rig/record/mcap_reader.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <iterator>
#include <system_error>

#include "firmware_bridge/bytes/crc32.hpp"
#include "rig/record/mcap_format.hpp"

namespace rig::record {
namespace {

using firmware_bridge::bytes::crc32;
using mcap::ByteReader;
using mcap::Op;

std::string hex(std::uint64_t v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "0x%llx", static_cast<unsigned long long>(v));
  return buf;
}

bool magic_at(std::span<const std::uint8_t> file, std::size_t pos) {
  return file.size() >= pos + mcap::kMagic.size() &&
         std::equal(mcap::kMagic.begin(), mcap::kMagic.end(), file.begin() + pos);
}

// One record as found in a byte span: opcode, content and where it started.
struct RawRecord {
  std::uint8_t op;
  std::span<const std::uint8_t> content;
  std::size_t start;
};

// Splits `bytes` into records from `pos`; stops at the first incomplete one.
// Returns false (and the offset reached) when the bytes end mid-record.
class RecordCursor {
 public:
  RecordCursor(std::span<const std::uint8_t> bytes, std::size_t pos) : bytes_(bytes), pos_(pos) {}
  std::optional<RawRecord> next() {
    if (bytes_.size() - pos_ < mcap::kRecordPrefixSize) return std::nullopt;
    ByteReader r(bytes_.subspan(pos_));
    const std::uint8_t op = r.u8();
    const std::uint64_t len = r.u64();
    if (len > r.remaining()) return std::nullopt;
    RawRecord rec{op, r.bytes(len), pos_};
    pos_ += mcap::kRecordPrefixSize + static_cast<std::size_t>(len);
    return rec;
  }
  std::size_t position() const { return pos_; }
  bool at_end() const { return pos_ == bytes_.size(); }

 private:
  std::span<const std::uint8_t> bytes_;
  std::size_t pos_;
};

template <typename Key, typename Value, typename ReadKey, typename ReadValue>
std::map<Key, Value> read_map(ByteReader& r, ReadKey rk, ReadValue rv) {
  std::map<Key, Value> out;
  const std::uint32_t n = r.u32();
  ByteReader inner(r.bytes(n));
  while (r.ok() && inner.ok() && inner.remaining() > 0) {
    Key k = rk(inner);
    Value v = rv(inner);
    if (inner.ok()) out[k] = v;
  }
  return out;
}

std::map<std::uint16_t, std::uint64_t> read_u16_u64_map(ByteReader& r) {
  return read_map<std::uint16_t, std::uint64_t>(
      r, [](ByteReader& x) { return x.u16(); }, [](ByteReader& x) { return x.u64(); });
}

bool parse_schema(ByteReader& r, McapSchema& s) {
  s.id = r.u16();
  s.name = r.str();
  s.encoding = r.str();
  s.data = r.str();
  return r.ok();
}

bool parse_channel(ByteReader& r, McapChannel& c) {
  c.id = r.u16();
  c.schema_id = r.u16();
  c.topic = r.str();
  c.message_encoding = r.str();
  c.metadata = read_map<std::string, std::string>(
      r, [](ByteReader& x) { return x.str(); }, [](ByteReader& x) { return x.str(); });
  return r.ok();
}

bool parse_message(ByteReader& r, McapMessage& m) {
  m.channel_id = r.u16();
  m.sequence = r.u32();
  m.log_time_ns = r.u64();
  m.publish_time_ns = r.u64();
  auto d = r.rest();
  m.data.assign(d.begin(), d.end());
  return r.ok();
}

bool parse_statistics(ByteReader& r, McapStatistics& s) {
  s.message_count = r.u64();
  s.schema_count = r.u16();
  s.channel_count = r.u32();
  s.attachment_count = r.u32();
  s.metadata_count = r.u32();
  s.chunk_count = r.u32();
  s.message_start_time = r.u64();
  s.message_end_time = r.u64();
  s.channel_message_counts = read_u16_u64_map(r);
  return r.ok();
}

bool parse_chunk_index(ByteReader& r, McapChunkIndex& c) {
  c.message_start_time = r.u64();
  c.message_end_time = r.u64();
  c.chunk_start_offset = r.u64();
  c.chunk_length = r.u64();
  c.message_index_offsets = read_u16_u64_map(r);
  c.message_index_length = r.u64();
  c.compression = r.str();
  c.compressed_size = r.u64();
  c.uncompressed_size = r.u64();
  return r.ok();
}

// A chunk's header fields and its records, CRC-checked.
struct ChunkBody {
  std::uint64_t start_ns = 0, end_ns = 0;
  std::span<const std::uint8_t> records;
};

std::optional<ChunkBody> parse_chunk(std::span<const std::uint8_t> content,
                                     std::vector<std::string>& errors, std::size_t at) {
  ByteReader r(content);
  ChunkBody body;
  body.start_ns = r.u64();
  body.end_ns = r.u64();
  const std::uint64_t uncompressed_size = r.u64();
  const std::uint32_t crc = r.u32();
  const std::string compression = r.str();
  const std::uint64_t size = r.u64();
  body.records = r.bytes(size);
  const std::string where = "chunk at " + std::to_string(at) + ": ";
  if (!r.ok()) {
    errors.push_back(where + "fields run past the record");
    return std::nullopt;
  }
  if (!compression.empty()) {
    errors.push_back(where + "compression '" + compression + "' not supported");
    return std::nullopt;
  }
  if (uncompressed_size != size) {
    errors.push_back(where + "uncompressed_size " + std::to_string(uncompressed_size) +
                     " != records length " + std::to_string(size));
    return std::nullopt;
  }
  if (crc != 0 && crc32(body.records) != crc) {
    errors.push_back(where + "uncompressed_crc " + hex(crc) + " != computed " +
                     hex(crc32(body.records)));
    return std::nullopt;
  }
  return body;
}

// Records both readers accept inside the data section or a chunk.
class StreamParser {
 public:
  explicit StreamParser(McapReadResult& out) : out_(out) {}

  void data_record(const RawRecord& rec, std::span<const std::uint8_t> file, bool in_chunk) {
    ByteReader r(rec.content);
    const std::string where = " at " + std::to_string(rec.start);
    switch (static_cast<Op>(rec.op)) {
      case Op::schema: {
        McapSchema s;
        if (!parse_schema(r, s) || s.id == 0) return fail("bad schema" + where);
        out_.schemas[s.id] = s;
        return;
      }
      case Op::channel: {
        McapChannel c;
        if (!parse_channel(r, c)) return fail("bad channel" + where);
        if (c.schema_id != 0 && !out_.schemas.count(c.schema_id)) {
          return fail("channel " + std::to_string(c.id) + " before its schema" + where);
        }
        out_.channels[c.id] = c;
        return;
      }
      case Op::message: {
        McapMessage m;
        if (!parse_message(r, m)) return fail("bad message" + where);
        if (!out_.channels.count(m.channel_id)) {
          return fail("message on undeclared channel " + std::to_string(m.channel_id) + where);
        }
        out_.messages.push_back(std::move(m));
        return;
      }
      case Op::chunk: {
        if (in_chunk) return fail("chunk inside a chunk" + where);
        ++out_.chunk_count;
        auto body = parse_chunk(rec.content, out_.errors, rec.start);
        if (!body) return;
        RecordCursor inner(body->records, 0);
        while (auto ir = inner.next()) data_record(*ir, file, true);
        if (!inner.at_end()) fail("chunk" + where + " ends mid-record");
        return;
      }
      case Op::message_index:
        ++out_.message_index_count;
        return;
      default:
        return;  // attachments, metadata and unknown opcodes are skipped
    }
  }

 private:
  void fail(const std::string& what) { out_.errors.push_back(what); }
  McapReadResult& out_;
};

void read_header(RecordCursor& cursor, McapReadResult& out) {
  auto rec = cursor.next();
  if (!rec || rec->op != static_cast<std::uint8_t>(Op::header)) {
    out.errors.push_back("no Header record after the magic");
    return;
  }
  ByteReader r(rec->content);
  out.profile = r.str();
  out.library = r.str();
  if (!r.ok()) out.errors.push_back("bad Header record");
}

}  // namespace

std::map<std::uint16_t, std::uint64_t> McapReadResult::counts_by_channel() const {
  std::map<std::uint16_t, std::uint64_t> counts;
  for (const auto& m : messages) ++counts[m.channel_id];
  return counts;
}

std::map<std::string, std::uint64_t> McapReadResult::counts_by_topic() const {
  std::map<std::string, std::uint64_t> counts;
  for (const auto& m : messages) {
    auto it = channels.find(m.channel_id);
    ++counts[it == channels.end() ? std::string("?") : it->second.topic];
  }
  return counts;
}

McapReadResult read_mcap_stream(std::span<const std::uint8_t> file) {
  McapReadResult out;
  if (!magic_at(file, 0)) {
    out.errors.push_back("no MCAP magic at the start");
    return out;
  }
  RecordCursor cursor(file, mcap::kMagic.size());
  read_header(cursor, out);
  StreamParser parser(out);
  out.valid_bytes = cursor.position();
  while (auto rec = cursor.next()) {
    out.valid_bytes = cursor.position();
    const auto op = static_cast<Op>(rec->op);
    if (op == Op::data_end) {
      ByteReader r(rec->content);
      const std::uint32_t crc = r.u32();
      const std::uint32_t computed = crc32(file.first(rec->start));
      if (crc != 0 && crc != computed) {
        out.errors.push_back("data_section_crc " + hex(crc) + " != computed " + hex(computed));
      }
      out.data_end_seen = true;
    } else if (op == Op::footer) {
      out.complete = magic_at(file, cursor.position()) &&
                     cursor.position() + mcap::kMagic.size() == file.size();
      if (!out.complete) out.errors.push_back("no trailing magic after the Footer");
      if (!out.data_end_seen) out.errors.push_back("no DataEnd record before the Footer");
      return out;
    } else if (op == Op::statistics) {
      McapStatistics s;
      ByteReader r(rec->content);
      if (parse_statistics(r, s)) out.statistics = s;
    } else if (op == Op::chunk_index) {
      McapChunkIndex c;
      ByteReader r(rec->content);
      if (parse_chunk_index(r, c)) out.chunk_indexes.push_back(c);
    } else if (!out.data_end_seen) {
      parser.data_record(*rec, file, false);
    }
  }
  if (!cursor.at_end()) {
    out.errors.push_back("truncated: " + std::to_string(file.size() - cursor.position()) +
                         " bytes after the last complete record");
  } else {
    out.errors.push_back("no Footer: file ends after the last complete record");
  }
  return out;
}

namespace {

// Summary records into `out`; false if the summary cannot be used.
bool read_summary(std::span<const std::uint8_t> file, std::uint64_t summary_start,
                  std::uint64_t summary_end, McapReadResult& out) {
  RecordCursor cursor(file.first(summary_end), summary_start);
  while (auto rec = cursor.next()) {
    ByteReader r(rec->content);
    switch (static_cast<Op>(rec->op)) {
      case Op::schema: {
        McapSchema s;
        if (parse_schema(r, s)) out.schemas[s.id] = s;
        break;
      }
      case Op::channel: {
        McapChannel c;
        if (parse_channel(r, c)) out.channels[c.id] = c;
        break;
      }
      case Op::statistics: {
        McapStatistics s;
        if (parse_statistics(r, s)) out.statistics = s;
        break;
      }
      case Op::chunk_index: {
        McapChunkIndex c;
        if (parse_chunk_index(r, c)) out.chunk_indexes.push_back(c);
        break;
      }
      default:
        break;
    }
    if (!r.ok()) out.errors.push_back("bad summary record at " + std::to_string(rec->start));
  }
  if (!cursor.at_end()) {
    out.errors.push_back("summary section does not end on a record boundary");
    return false;
  }
  return true;
}

// The messages of one chunk through its message indexes.
void read_indexed_chunk(std::span<const std::uint8_t> file, const McapChunkIndex& ci,
                        std::vector<std::pair<McapMessage, std::size_t>>& found,
                        McapReadResult& out) {
  const std::string where = "chunk index at offset " + std::to_string(ci.chunk_start_offset);
  if (ci.chunk_start_offset > file.size() ||
      ci.chunk_length > file.size() - ci.chunk_start_offset ||
      ci.chunk_length < mcap::kRecordPrefixSize) {
    out.errors.push_back(where + ": chunk outside the file");
    return;
  }
  RecordCursor cursor(file.first(ci.chunk_start_offset + ci.chunk_length), ci.chunk_start_offset);
  auto rec = cursor.next();
  if (!rec || rec->op != static_cast<std::uint8_t>(Op::chunk) || !cursor.at_end()) {
    out.errors.push_back(where + ": no chunk record of chunk_length there");
    return;
  }
  ++out.chunk_count;
  auto body = parse_chunk(rec->content, out.errors, rec->start);
  if (!body) return;
  for (const auto& [channel, offset] : ci.message_index_offsets) {
    RecordCursor ic(file, std::min<std::uint64_t>(offset, file.size()));
    auto irec = ic.next();
    if (!irec || irec->op != static_cast<std::uint8_t>(Op::message_index)) {
      out.errors.push_back(where + ": no message index for channel " + std::to_string(channel));
      continue;
    }
    ++out.message_index_count;
    ByteReader ir(irec->content);
    if (ir.u16() != channel) out.errors.push_back(where + ": message index for another channel");
    ByteReader entries(ir.bytes(ir.u32()));
    while (ir.ok() && entries.remaining() >= 16) {
      const std::uint64_t time_ns = entries.u64();
      const std::uint64_t record_offset = entries.u64();
      RecordCursor mc(body->records, std::min<std::uint64_t>(record_offset, body->records.size()));
      auto mrec = mc.next();
      McapMessage m;
      ByteReader mr(mrec ? mrec->content : std::span<const std::uint8_t>{});
      if (!mrec || mrec->op != static_cast<std::uint8_t>(Op::message) || !parse_message(mr, m) ||
          m.channel_id != channel || m.log_time_ns != time_ns) {
        out.errors.push_back(where + ": index entry does not point at its message");
        continue;
      }
      found.emplace_back(std::move(m), found.size());
    }
  }
}

}  // namespace

McapReadResult read_mcap_indexed(std::span<const std::uint8_t> file) {
  McapReadResult out;
  const std::size_t min_size = 2 * mcap::kMagic.size() + mcap::kFooterRecordSize;
  if (file.size() < min_size || !magic_at(file, 0) || !magic_at(file, file.size() - 8)) {
    out.errors.push_back("no magic at both ends (file truncated?)");
    return out;
  }
  RecordCursor head(file, mcap::kMagic.size());
  read_header(head, out);
  const std::size_t footer_at = file.size() - mcap::kMagic.size() - mcap::kFooterRecordSize;
  ByteReader f(file.subspan(footer_at, mcap::kFooterRecordSize));
  const auto op = f.u8();
  const auto len = f.u64();
  const std::uint64_t summary_start = f.u64();
  const std::uint64_t offsets_start = f.u64();
  const std::uint32_t summary_crc = f.u32();
  if (op != static_cast<std::uint8_t>(Op::footer) || len != 20) {
    out.errors.push_back("no Footer record before the trailing magic");
    return out;
  }
  if (summary_start == 0 || summary_start > footer_at || offsets_start > footer_at ||
      (offsets_start != 0 && offsets_start < summary_start)) {
    out.errors.push_back("footer offsets outside the file or no summary");
    return out;
  }
  const std::uint32_t computed =
      crc32(file.subspan(summary_start, footer_at + mcap::kRecordPrefixSize + 16 - summary_start));
  if (summary_crc != 0 && summary_crc != computed) {
    out.errors.push_back("summary_crc " + hex(summary_crc) + " != computed " + hex(computed));
    return out;
  }
  if (!read_summary(file, summary_start, offsets_start ? offsets_start : footer_at, out))
    return out;
  out.complete = true;
  std::vector<std::pair<McapMessage, std::size_t>> found;
  for (const auto& ci : out.chunk_indexes) read_indexed_chunk(file, ci, found, out);
  std::stable_sort(found.begin(), found.end(), [](const auto& a, const auto& b) {
    return a.first.log_time_ns < b.first.log_time_ns;
  });
  for (auto& [m, order] : found) out.messages.push_back(std::move(m));
  return out;
}

std::vector<std::uint8_t> read_file_bytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::system_error(errno, std::generic_category(), "open " + path.string());
  return std::vector<std::uint8_t>(std::istreambuf_iterator<char>(in), {});
}

}  // namespace rig::record
