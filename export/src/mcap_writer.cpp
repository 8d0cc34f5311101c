// MCAP writer (see mcap_writer.hpp). Integers are little-endian; strings and byte arrays carry a
// uint32 length prefix, maps a uint32 byte-length prefix; a chunk's records a uint64 one.
#include "cmasim/export/mcap_writer.hpp"

#include <fcntl.h>
#include <lz4frame.h>
#include <sys/resource.h>
#include <unistd.h>
#include <zlib.h>
#include <zstd.h>

#include <algorithm>
#include <cerrno>
#include <condition_variable>
#include <cstdio>
#include <cstring>
#include <exception>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <thread>

namespace cmasim::exports {
namespace {

constexpr char kMagic[] = {'\x89', 'M', 'C', 'A', 'P', '0', '\r', '\n'};
enum Op : std::uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kStatistics = 0x0B,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

// Little-endian field appenders.
void put_u8(std::string& s, std::uint8_t v) {
  s.push_back(static_cast<char>(v));
}
template <typename T>
void put_le(std::string& s, T v) {
  char b[sizeof(T)];
  for (std::size_t i = 0; i < sizeof(T); ++i) b[i] = static_cast<char>((v >> (8 * i)) & 0xFF);
  s.append(b, sizeof(T));
}
void put_u16(std::string& s, std::uint16_t v) {
  put_le(s, v);
}
void put_u32(std::string& s, std::uint32_t v) {
  put_le(s, v);
}
void put_u64(std::string& s, std::uint64_t v) {
  put_le(s, v);
}
void set_u64(std::string& s, std::size_t at, std::uint64_t v) {
  for (std::size_t i = 0; i < 8; ++i) s[at + i] = static_cast<char>((v >> (8 * i)) & 0xFF);
}
std::uint32_t checked_u32(std::size_t n, const char* what) {
  if (n > std::numeric_limits<std::uint32_t>::max())
    throw std::runtime_error(std::string("MCAP: ") + what + " longer than 4 GiB");
  return static_cast<std::uint32_t>(n);
}
void put_string(std::string& s, std::string_view v) {
  put_u32(s, checked_u32(v.size(), "string"));
  s.append(v);
}
// Starts a record: opcode and a length placeholder; returns where the content starts.
std::size_t begin_record(std::string& s, std::uint8_t op) {
  put_u8(s, op);
  put_u64(s, 0);
  return s.size();
}
void end_record(std::string& s, std::size_t content_start) {
  set_u64(s, content_start - 8, s.size() - content_start);
}

std::uint32_t crc32_of(std::uint32_t crc, const char* data, std::size_t n) {
  while (n > 0) {
    const auto step = static_cast<uInt>(std::min<std::size_t>(n, 1u << 30));
    crc = static_cast<std::uint32_t>(::crc32(crc, reinterpret_cast<const Bytef*>(data), step));
    data += step;
    n -= step;
  }
  return crc;
}

}  // namespace

const char* to_string(McapCompression c) {
  switch (c) {
    case McapCompression::None:
      return "none";
    case McapCompression::Zstd:
      return "zstd";
    case McapCompression::Lz4:
      return "lz4";
  }
  return "?";
}

// A closed chunk's uncompressed records and message index entries, handed to the writer thread.
struct ChunkJob {
  std::string records;
  std::vector<std::vector<std::pair<std::uint64_t, std::uint64_t>>> index;  // per channel id
  std::uint64_t start = 0, end = 0;                                         // log times [ns]
};

struct McapWriter::Impl {
  McapWriterOptions options;
  OutputDir dir;
  std::string name, partial;  // in dir
  std::string display;        // DIR/name.partial, for messages
  int fd = -1;
  std::uint64_t offset = 0;  // bytes written to the file
  std::uint32_t data_crc = 0;
  bool crc_data = true;  // data section CRC still running (stops at Data End)
  bool finished = false;

  std::string schemas, channels;  // their records, repeated in the summary
  std::uint16_t next_schema = 1, next_channel = 1;

  // The open chunk, filled by add_message.
  ChunkJob open;
  std::vector<std::uint64_t> channel_counts;  // per channel id
  std::uint64_t message_start = std::numeric_limits<std::uint64_t>::max(), message_end = 0;

  // Chunks are compressed, checksummed and written by one writer thread while the caller goes
  // on filling the next chunk: on the default world that is most of --mcap's cost, off the
  // simulation's thread. The file's bytes do not depend on it (chunks are written in order, and
  // only by this thread once messages begin). Guarded by mu: pending, stop, error, chunk_indexes.
  ChunkJob job;                 // the chunk being written; the thread owns it while pending
  std::string compressed, out;  // the thread's scratch
  ZSTD_CCtx* zstd = nullptr;
  std::vector<std::string> chunk_indexes;  // Chunk Index records, for the summary
  std::mutex mu;
  std::condition_variable cv;
  bool pending = false, stop = false;
  std::exception_ptr error;  // the writer thread's failure, rethrown to the caller
  std::thread thread;

  void write(const std::string& bytes) { write(bytes.data(), bytes.size()); }
  void write(const char* p, std::size_t n) {
    if (crc_data) data_crc = crc32_of(data_crc, p, n);
    offset += n;
    while (n > 0) {
      const ssize_t w = ::write(fd, p, n);
      if (w < 0) {
        if (errno == EINTR) continue;
        throw std::runtime_error("cannot write " + display + ": " + std::strerror(errno));
      }
      p += w;
      n -= static_cast<std::size_t>(w);
    }
  }

  void write_chunk(ChunkJob& c);  // on the writer thread (the caller's, without one)
  void run() {
    // Below the simulation's priority (Linux's nice is per thread): compressing can wait, the
    // simulation cannot. With the recorder's writer thread busy formatting, three threads share
    // two cores, and at equal priority this one took the simulation thread's turns: --mcap cost
    // +15 % on the default world, against +10 % deprioritised (make bench, best of 6 each).
    // Failing to lower it changes nothing but the timing.
    const auto tid = static_cast<id_t>(::gettid());
    errno = 0;
    const int nice_now = ::getpriority(PRIO_PROCESS, tid);
    if (errno == 0) (void)::setpriority(PRIO_PROCESS, tid, std::min(nice_now + 10, 19));
    std::unique_lock lock(mu);
    for (;;) {
      cv.wait(lock, [&] { return pending || stop; });
      if (!pending) return;
      lock.unlock();
      std::exception_ptr failed;
      try {
        write_chunk(job);
      } catch (...) {
        failed = std::current_exception();
        job.records.clear();  // never handed back to add_message half-written
        for (auto& entries : job.index) entries.clear();
      }
      lock.lock();
      if (failed && !error) error = failed;
      pending = false;
      cv.notify_all();
    }
  }
  // Waits until the writer thread is idle; rethrows its failure, once.
  void wait_idle() {
    std::unique_lock lock(mu);
    cv.wait(lock, [&] { return !pending; });
    if (error) std::rethrow_exception(std::exchange(error, nullptr));
  }
  void stop_thread() {
    if (!thread.joinable()) return;
    {
      std::lock_guard lock(mu);
      stop = true;
    }
    cv.notify_all();
    thread.join();
  }
};

McapWriter::McapWriter(const OutputDir& dir, std::string name, const McapWriterOptions& options)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.options = options;
  m.dir = dir;
  m.name = std::move(name);
  m.partial = m.name + ".partial";
  m.display = dir.display(m.partial);
  dir.remove(m.name);  // a stale run.mcap of an earlier run must not look like this one's
  m.fd = dir.create(m.partial);
  if (options.compression == McapCompression::Zstd) {
    m.zstd = ZSTD_createCCtx();
    if (!m.zstd) throw std::runtime_error("MCAP: cannot create a zstd context");
  }
  m.open.records.reserve(options.chunk_bytes + (64 << 10));
  m.job.records.reserve(options.chunk_bytes + (64 << 10));
  std::string head(kMagic, sizeof kMagic);
  const std::size_t c = begin_record(head, kHeader);
  put_string(head, options.profile);
  put_string(head, options.library);
  end_record(head, c);
  m.write(head);
  if (options.threaded) m.thread = std::thread([&m] { m.run(); });
}

McapWriter::~McapWriter() {
  impl_->stop_thread();  // lets a chunk being written finish: the .partial file stays readable
  if (impl_->zstd) ZSTD_freeCCtx(impl_->zstd);
  if (impl_->fd >= 0) ::close(impl_->fd);
}

std::uint16_t McapWriter::add_schema(std::string_view name, std::string_view encoding,
                                     std::string_view data) {
  Impl& m = *impl_;
  if (message_count_ > 0) throw std::logic_error("MCAP: schemas go before the first message");
  const std::uint16_t id = m.next_schema++;
  std::string r;
  const std::size_t c = begin_record(r, kSchema);
  put_u16(r, id);
  put_string(r, name);
  put_string(r, encoding);
  put_u32(r, checked_u32(data.size(), "schema"));
  r.append(data);
  end_record(r, c);
  m.write(r);
  m.schemas += r;
  return id;
}

std::uint16_t McapWriter::add_channel(
    std::uint16_t schema_id, std::string_view topic, std::string_view message_encoding,
    const std::vector<std::pair<std::string, std::string>>& metadata) {
  Impl& m = *impl_;
  if (message_count_ > 0) throw std::logic_error("MCAP: channels go before the first message");
  if (m.next_channel == std::numeric_limits<std::uint16_t>::max())
    throw std::runtime_error("MCAP: more than 65534 channels");
  const std::uint16_t id = m.next_channel++;
  std::string r;
  const std::size_t c = begin_record(r, kChannel);
  put_u16(r, id);
  put_u16(r, schema_id);
  put_string(r, topic);
  put_string(r, message_encoding);
  std::string map;
  for (const auto& [k, v] : metadata) {
    put_string(map, k);
    put_string(map, v);
  }
  put_u32(r, checked_u32(map.size(), "metadata"));
  r += map;
  end_record(r, c);
  m.write(r);
  m.channels += r;
  m.open.index.resize(id + 1u);
  m.job.index.resize(id + 1u);
  m.channel_counts.resize(id + 1u, 0);
  return id;
}

std::uint32_t McapWriter::chunk_count() const {
  std::lock_guard lock(impl_->mu);
  return static_cast<std::uint32_t>(impl_->chunk_indexes.size());
}

std::uint64_t McapWriter::message_count(std::uint16_t channel_id) const {
  return channel_id < impl_->channel_counts.size() ? impl_->channel_counts[channel_id] : 0;
}

void McapWriter::add_message(std::uint16_t channel_id, std::uint64_t log_time_ns,
                             std::uint64_t publish_time_ns, std::string_view data) {
  Impl& m = *impl_;
  if (channel_id == 0 || channel_id >= m.open.index.size())
    throw std::logic_error("MCAP: message on an unknown channel");
  m.open.index[channel_id].emplace_back(log_time_ns, m.open.records.size());
  std::string& r = m.open.records;
  put_u8(r, kMessage);
  put_u64(r, 2 + 4 + 8 + 8 + data.size());
  put_u16(r, channel_id);
  put_u32(r, static_cast<std::uint32_t>(m.channel_counts[channel_id]));  // sequence
  put_u64(r, log_time_ns);
  put_u64(r, publish_time_ns);
  r.append(data);
  ++m.channel_counts[channel_id];
  ++message_count_;
  m.open.start = std::min(m.open.start, log_time_ns);
  m.open.end = std::max(m.open.end, log_time_ns);
  m.message_start = std::min(m.message_start, log_time_ns);
  m.message_end = std::max(m.message_end, log_time_ns);
  if (r.size() >= m.options.chunk_bytes) close_chunk();
}

void McapWriter::close_chunk() {
  Impl& m = *impl_;
  if (m.open.records.empty()) return;
  if (m.thread.joinable()) {
    m.wait_idle();  // the previous chunk is on disk (or its failure is thrown here)
    {
      std::lock_guard lock(m.mu);
      std::swap(m.open, m.job);  // both keep their capacity: no allocation per chunk
      m.pending = true;
    }
    m.cv.notify_all();
  } else {  // no writer thread: this one writes the chunk now
    std::swap(m.open, m.job);
    m.write_chunk(m.job);
  }
  m.open.start = std::numeric_limits<std::uint64_t>::max();
  m.open.end = 0;
}

void McapWriter::Impl::write_chunk(ChunkJob& job) {
  Impl& m = *this;
  const std::uint32_t crc = crc32_of(0, job.records.data(), job.records.size());
  const char* compression = "";
  const std::string* payload = &job.records;
  switch (m.options.compression) {
    case McapCompression::None:
      break;
    case McapCompression::Zstd: {
      m.compressed.resize(ZSTD_compressBound(job.records.size()));
      const std::size_t n =
          ZSTD_compressCCtx(m.zstd, m.compressed.data(), m.compressed.size(), job.records.data(),
                            job.records.size(), m.options.zstd_level);
      if (ZSTD_isError(n)) throw std::runtime_error(std::string("zstd: ") + ZSTD_getErrorName(n));
      m.compressed.resize(n);
      payload = &m.compressed;
      compression = "zstd";
      break;
    }
    case McapCompression::Lz4: {
      LZ4F_preferences_t prefs;
      std::memset(&prefs, 0, sizeof prefs);
      prefs.frameInfo.contentSize = job.records.size();
      m.compressed.resize(LZ4F_compressFrameBound(job.records.size(), &prefs));
      const std::size_t n = LZ4F_compressFrame(m.compressed.data(), m.compressed.size(),
                                               job.records.data(), job.records.size(), &prefs);
      if (LZ4F_isError(n)) throw std::runtime_error(std::string("lz4: ") + LZ4F_getErrorName(n));
      m.compressed.resize(n);
      payload = &m.compressed;
      compression = "lz4";
      break;
    }
  }

  // The chunk record.
  std::string& out = m.out;
  out.clear();
  const std::uint64_t chunk_offset = m.offset;
  std::size_t c = begin_record(out, kChunk);
  put_u64(out, job.start);
  put_u64(out, job.end);
  put_u64(out, job.records.size());
  put_u32(out, crc);
  put_string(out, compression);
  put_u64(out, payload->size());
  end_record(out, c);
  set_u64(out, c - 8, out.size() - c + payload->size());
  m.write(out);
  m.write(*payload);
  const std::uint64_t chunk_length = m.offset - chunk_offset;

  // One message index per channel with messages in this chunk.
  const std::uint64_t index_offset = m.offset;
  std::string offsets;  // the chunk index's map: channel id -> its message index's offset
  out.clear();
  for (std::size_t ch = 1; ch < job.index.size(); ++ch) {
    auto& entries = job.index[ch];
    if (entries.empty()) continue;
    put_u16(offsets, static_cast<std::uint16_t>(ch));
    put_u64(offsets, index_offset + out.size());
    c = begin_record(out, kMessageIndex);
    put_u16(out, static_cast<std::uint16_t>(ch));
    put_u32(out, checked_u32(entries.size() * 16, "message index"));
    for (const auto& [t, off] : entries) {
      put_u64(out, t);
      put_u64(out, off);
    }
    end_record(out, c);
    entries.clear();
  }
  m.write(out);

  std::string ci;
  c = begin_record(ci, kChunkIndex);
  put_u64(ci, job.start);
  put_u64(ci, job.end);
  put_u64(ci, chunk_offset);
  put_u64(ci, chunk_length);
  put_u32(ci, checked_u32(offsets.size(), "chunk index"));
  ci += offsets;
  put_u64(ci, out.size());
  put_string(ci, compression);
  put_u64(ci, payload->size());
  put_u64(ci, job.records.size());
  end_record(ci, c);
  job.records.clear();
  std::lock_guard lock(m.mu);
  m.chunk_indexes.push_back(std::move(ci));
}

void McapWriter::finish() {
  Impl& m = *impl_;
  if (m.finished) return;
  close_chunk();
  m.wait_idle();
  m.stop_thread();  // from here on this thread writes the file

  std::string r;
  std::size_t c = begin_record(r, kDataEnd);
  m.crc_data = false;
  put_u32(r, m.data_crc);
  end_record(r, c);
  m.write(r);

  // Summary: schemas, channels, statistics, chunk indexes; then the offsets of those groups.
  const std::uint64_t summary_start = m.offset;
  std::uint32_t summary_crc = 0;
  std::string offsets;
  auto group = [&](std::uint8_t op, const std::string& bytes) {
    if (bytes.empty()) return;
    const std::size_t oc = begin_record(offsets, kSummaryOffset);
    put_u8(offsets, op);
    put_u64(offsets, m.offset);
    put_u64(offsets, bytes.size());
    end_record(offsets, oc);
    summary_crc = crc32_of(summary_crc, bytes.data(), bytes.size());
    m.write(bytes);
  };
  group(kSchema, m.schemas);
  group(kChannel, m.channels);

  std::string stats;
  c = begin_record(stats, kStatistics);
  put_u64(stats, message_count_);
  put_u16(stats, static_cast<std::uint16_t>(m.next_schema - 1));
  put_u32(stats, static_cast<std::uint32_t>(m.next_channel - 1));
  put_u32(stats, 0);  // attachments
  put_u32(stats, 0);  // metadata
  put_u32(stats, static_cast<std::uint32_t>(m.chunk_indexes.size()));
  put_u64(stats, message_count_ > 0 ? m.message_start : 0);
  put_u64(stats, message_count_ > 0 ? m.message_end : 0);
  std::string counts;
  for (std::size_t ch = 1; ch < m.channel_counts.size(); ++ch) {
    put_u16(counts, static_cast<std::uint16_t>(ch));
    put_u64(counts, m.channel_counts[ch]);
  }
  put_u32(stats, checked_u32(counts.size(), "statistics"));
  stats += counts;
  end_record(stats, c);
  group(kStatistics, stats);

  std::string chunks;
  for (const std::string& ci : m.chunk_indexes) chunks += ci;
  group(kChunkIndex, chunks);

  const std::uint64_t summary_offset_start = m.offset;
  summary_crc = crc32_of(summary_crc, offsets.data(), offsets.size());
  m.write(offsets);

  // The footer's content length is fixed (8 + 8 + 4); the summary CRC covers the summary and
  // summary offset sections and the footer up to its summary_crc field.
  std::string footer;
  put_u8(footer, kFooter);
  put_u64(footer, 20);
  put_u64(footer, summary_start);
  put_u64(footer, summary_offset_start);
  summary_crc = crc32_of(summary_crc, footer.data(), footer.size());
  put_u32(footer, summary_crc);
  footer.append(kMagic, sizeof kMagic);
  m.write(footer);
  // No fsync, like the CSV files: durability against power loss is not worth seconds of a busy
  // disk at the end of every run; the rename still means "complete" to any reader.
  if (::close(m.fd) != 0) {
    m.fd = -1;
    throw std::runtime_error("cannot write " + m.display + ": " + std::strerror(errno));
  }
  m.fd = -1;
  m.dir.rename(m.partial, m.name);
  m.finished = true;
}

}  // namespace cmasim::exports
