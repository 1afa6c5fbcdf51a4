#pragma once
/// \file
/// A scan's journal, `<output>.partial`: the results of its completed chunks, appended as they
/// complete, so that a scan stopped in any way (Ctrl-C, SIGTERM, SIGKILL, a lost node) goes on
/// with `--resume` from what was last written, and the finished file is assembled from it by
/// index whatever the order the chunks completed in.
///
/// Layout (little-endian, as written by this machine): the magic line `SLIPWALK PARTIAL SCAN\n`;
/// the identity's length (u64), the identity (text) and its FNV-1a checksum (u64); then records,
/// each the tag `SWCHUNK1`, the chunk's index (u64), the payload's length (u64), the payload
/// (kResultFields' arrays of the chunk's configurations, in that order) and the FNV-1a checksum
/// of index and payload (u64). A record cut short or failing its checksum (a write a SIGKILL
/// interrupted) ends the journal: it and anything after it are dropped when it is opened. A
/// whole record is checked again when it is read for the file, and its values at both times
/// against the scan: one that no run of the scan makes, or a second record of a
/// chunk, refuses the journal, which only something other than its run can have written.
///
/// The identity is all a result depends on: the program's version and git revision, the
/// integrator, the chunk size and the scan's configuration (TOML), every number in it written so
/// that it reads back exactly. A journal is continued only by a run of the same identity.
///
/// One run at a time owns a journal: it holds an advisory lock (fcntl) on it from its
/// creation or opening to the end of the run, and a second run on it, to resume it or to start
/// over, is refused naming the first one's process.
#include <cstdint>
#include <string>
#include <vector>

#include <slipwalk/scan.hpp>

#include <slipwalk/io/integrators.hpp>

namespace slipwalk {

/// The most chunks a scan is split into: the journal keeps an offset a chunk in memory.
inline constexpr std::int64_t kMaxChunks = std::int64_t{1} << 20;

/// The chunk size a scan of `size` configurations uses unless told: some 64 chunks a scan, 256
/// to 16384 configurations each (a chunk of 16384 is 1.8 MB of results), and at most kMaxChunks.
std::int64_t default_chunk_size(std::int64_t size);

/// The chunks of a scan: chunk c holds configurations [c chunk_size, (c + 1) chunk_size), the
/// last one what remains.
struct Chunking {
  std::int64_t size;       ///< configurations
  std::int64_t chunk_size; ///< configurations a chunk

  std::int64_t count() const { return (size + chunk_size - 1) / chunk_size; }
  std::int64_t begin(std::int64_t c) const { return c * chunk_size; }
  std::int64_t end(std::int64_t c) const { return std::min(size, (c + 1) * chunk_size); }
};

/// A problem with `chunk_size` for a scan of `size` configurations, or "".
std::string check_chunk_size(std::int64_t chunk_size, std::int64_t size);

/// The identity of a scan's results (see above).
std::string scan_identity(const ScanSpec& spec, const Integrator& integrator, std::int64_t chunk_size);

/// The 64-bit FNV-1a hash of `size` bytes at `data`, continuing from `h`: the journal's
/// checksums, and what MPI processes compare to agree on their arguments.
std::uint64_t fnv1a(const void* data, std::size_t size, std::uint64_t h = 14695981039346656037ull);

/// Whether `path` is a regular file that begins as a journal does.
bool is_scan_journal(const std::string& path);

class ScanJournal {
 public:
  /// Creates a journal at `path` for `identity`, replacing any file there that no other run holds.
  static ScanJournal create(const std::string& path, const std::string& identity, const ScanSpec& spec,
                            std::int64_t chunk_size);
  /// Opens the journal at `path` to continue it, dropping a torn tail; throws Error if it is not
  /// a journal, one another run holds, one of another identity (naming the first line that
  /// differs), or one holding a record that is not a result of this scan.
  static ScanJournal open(const std::string& path, const std::string& identity, const ScanSpec& spec,
                          std::int64_t chunk_size);

  ScanJournal(ScanJournal&& other) noexcept;
  ScanJournal& operator=(ScanJournal&&) = delete;
  ~ScanJournal();

  const Chunking& chunking() const { return chunking_; }
  bool done(std::int64_t chunk) const { return offsets_[chunk] >= 0; }
  std::int64_t chunks_done() const { return chunks_done_; }
  std::int64_t configurations_done() const { return configurations_done_; }

  /// Appends chunk `chunk`'s results `r` (its slots are that chunk's configurations); syncs
  /// to disk if the last sync is a second old.
  void append(std::int64_t chunk, const ScanResults& r);
  /// Syncs what was appended to disk.
  void sync();
  /// Reads the results of the completed chunk `chunk` into `r` (constructed for that chunk);
  /// throws Error if its record changed since the opening or holds what no run makes.
  void read(std::int64_t chunk, ScanResults& r) const;

 private:
  ScanJournal(std::string path, int fd, const ScanSpec& spec, std::int64_t chunk_size);
  void scan_records(std::uint64_t from);
  /// Reads the record at `at`: false unless its tag, index, length and checksum are whole.
  bool read_record(std::uint64_t at, std::uint64_t& chunk, std::vector<char>& payload) const;
  /// Sets `r` from a record's payload; throws Error unless its values are a result of the scan.
  void set_checked(std::int64_t chunk, const std::vector<char>& payload, ScanResults& r) const;
  std::string chunk_name(std::int64_t chunk) const;

  std::string path_;
  int fd_;
  ScanSpec spec_;
  Chunking chunking_;
  std::vector<std::int64_t> offsets_; ///< of each chunk's record in the file, -1 if not done
  std::int64_t chunks_done_ = 0;
  std::int64_t configurations_done_ = 0;
  std::int64_t last_sync_ns_ = 0;
};

} // namespace slipwalk
