#pragma once
// McapWriter: an indexed MCAP file (https://mcap.dev/spec, major version 0), written from the
// published specification: magic, header, schema and channel records, messages in chunks (none,
// zstd or lz4-frame compressed), one message index per channel after each chunk, data end with
// the data section's CRC-32, and a summary section (schemas, channels, statistics, chunk
// indexes) with summary offsets and a footer carrying the summary's CRC-32.
//
// The file is written as `<path>.partial` and renamed to `<path>` by finish(), so a file under
// the final name is always whole; a crashed writer leaves a .partial file whose complete chunks
// a streaming reader can still read. Not thread-safe: one thread calls it at a time. Closed
// chunks are compressed and written by the writer's own thread, while the caller fills the next
// one; a write error of that thread is thrown by the next add_message that closes a chunk, or by
// finish().
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "cmasim/outdir/output_dir.hpp"

namespace cmasim::exports {

enum class McapCompression : std::uint8_t { None, Zstd, Lz4 };
const char* to_string(McapCompression c);  // "none", "zstd", "lz4"

struct McapWriterOptions {
  McapCompression compression = McapCompression::Zstd;
  std::size_t chunk_bytes = std::size_t{1} << 20;  // uncompressed records per chunk (target)
  int zstd_level = 1;  // zstd's fastest level: run.mcap is written while the simulation runs
  std::string library = "cmasim";
  std::string profile;  // "" (no ROS profile)
  // Chunks are compressed and written on a thread of their own; off: by the caller, when a
  // chunk closes (the same bytes), for a run that is one job of a pool.
  bool threaded = true;
};

class McapWriter {
 public:
  // Creates `<name>.partial` in `dir` (exclusively, no link followed) and writes the magic and
  // header. Throws std::runtime_error.
  McapWriter(const OutputDir& dir, std::string name, const McapWriterOptions& options);
  ~McapWriter();  // without finish(): closes the .partial file as it is
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;

  // Schemas and channels are written before the first message. Ids start at 1.
  std::uint16_t add_schema(std::string_view name, std::string_view encoding, std::string_view data);
  std::uint16_t add_channel(std::uint16_t schema_id, std::string_view topic,
                            std::string_view message_encoding,
                            const std::vector<std::pair<std::string, std::string>>& metadata = {});
  // Appends a message to the open chunk; closes the chunk once it holds chunk_bytes.
  void add_message(std::uint16_t channel_id, std::uint64_t log_time_ns,
                   std::uint64_t publish_time_ns, std::string_view data);
  // Closes the last chunk, writes data end, the summary and the footer, and renames the file.
  void finish();

  std::uint64_t message_count() const { return message_count_; }
  std::uint64_t message_count(std::uint16_t channel_id) const;
  std::uint32_t chunk_count() const;  // chunks written so far

 private:
  struct Impl;
  void close_chunk();
  std::unique_ptr<Impl> impl_;
  std::uint64_t message_count_ = 0;
};

}  // namespace cmasim::exports
