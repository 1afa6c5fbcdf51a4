#include <slipwalk/io/scan_journal.hpp>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <sstream>

#include <slipwalk/version.hpp>

#include <slipwalk/io/config.hpp>
#include <slipwalk/io/error.hpp>
#include <slipwalk/io/scan_file.hpp>
#include "slipwalk_revision.hpp"

namespace slipwalk {
namespace {

constexpr char kMagic[] = "SLIPWALK PARTIAL SCAN\n";
constexpr std::size_t kMagicSize = sizeof kMagic - 1;
constexpr char kRecordTag[8] = {'S', 'W', 'C', 'H', 'U', 'N', 'K', '1'};
/// The longest identity read back: a configuration is at most 1 MiB (config.cpp).
constexpr std::uint64_t kMaxIdentity = 2u << 20;
constexpr std::int64_t kSyncNs = 1'000'000'000;

std::int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

void put(std::string& out, std::uint64_t v) { out.append(reinterpret_cast<const char*>(&v), sizeof v); }

/// Reads exactly `size` bytes at `offset`; false at the end of the file (or short of it).
bool read_at(int fd, std::uint64_t offset, void* data, std::size_t size) {
  auto* p = static_cast<char*>(data);
  while (size > 0) {
    const ssize_t n = ::pread(fd, p, size, static_cast<off_t>(offset));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    p += n;
    size -= std::size_t(n);
    offset += std::uint64_t(n);
  }
  return true;
}

void write_all(int fd, const std::string& bytes, const std::string& path) {
  const char* p = bytes.data();
  std::size_t size = bytes.size();
  while (size > 0) {
    const ssize_t n = ::write(fd, p, size);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw Error("cannot write " + path + ": " + std::strerror(errno));
    p += n;
    size -= std::size_t(n);
  }
}

/// The first line where `a` and `b` differ, as "`x` (here `y`)".
std::string first_difference(const std::string& journal, const std::string& here) {
  std::istringstream a(journal);
  std::istringstream b(here);
  std::string x;
  std::string y;
  while (true) {
    const bool more_a = static_cast<bool>(std::getline(a, x));
    const bool more_b = static_cast<bool>(std::getline(b, y));
    if (!more_a && !more_b) return "?";
    if (!more_a) x = "(nothing)";
    if (!more_b) y = "(nothing)";
    if (x != y || !more_a || !more_b) return quote(x, 80) + " where this run has " + quote(y, 80);
  }
}

// Opens `path` with `flags` (O_RDWR and any of O_CREAT, O_NOFOLLOW...) and takes an advisory
// write lock (fcntl, the whole file) on it for as long as the descriptor is open: a file one
// run writes over its whole life, such as a scan's journal, that a second run must not touch.
// Throws Error naming the holder's process if another holds it, or if the file cannot be
// opened. POSIX locks belong to the process, and closing any descriptor of the file releases
// them: the holder keeps this one descriptor of it and opens the file no other way.
int open_locked(const std::string& path, int flags) {
  const std::string shown = excerpt(path, 200);
  for (;;) {
    const int fd = ::open(path.c_str(), flags | O_CLOEXEC, 0666);
    if (fd < 0) throw Error("cannot open " + shown + ": " + std::strerror(errno));
    struct flock lock {};
    lock.l_type = F_WRLCK;
    lock.l_whence = SEEK_SET;
    if (::fcntl(fd, F_SETLK, &lock) != 0) {
      const int error = errno;
      struct flock holder {};
      holder.l_type = F_WRLCK;
      holder.l_whence = SEEK_SET;
      const bool known = ::fcntl(fd, F_GETLK, &holder) == 0 && holder.l_type != F_UNLCK;
      ::close(fd);
      if (error != EACCES && error != EAGAIN) {
        throw Error("cannot lock " + shown + ": " + std::strerror(error));
      }
      throw Error(shown + " is in use by another run (process " +
                  (known ? std::to_string(holder.l_pid) : std::string("unknown")) +
                  "); wait for it to end or choose another output");
    }
    // The holder may have removed the file (its run done) between our open and our lock: the
    // lock is then on a file no one else will see, and the name is opened again.
    struct stat opened {};
    struct stat named {};
    if (::fstat(fd, &opened) == 0 && ::stat(path.c_str(), &named) == 0 && opened.st_dev == named.st_dev &&
        opened.st_ino == named.st_ino) {
      return fd;
    }
    ::close(fd);
  }
}

// A problem, in one line, with results `r` that no run of `spec` makes, or "": what the journal
// checks of a record before it counts or writes it.
// Each configuration's start is its own (VLO 0 is the start the grid gives its index, which
// exposes results filed under another index), its statuses are outcomes of finished runs, its
// strides and survived touchdowns lie within the scan's and agree with its statuses (all
// strides for ok; the survival test for ok only), and what its runs measured is finite.
std::string check_results(const ScanSpec& spec, const ScanResults& r) {
  const auto known = [](Status s) {
    return std::find(kFileStatuses.begin(), kFileStatuses.end(), s) != kFileStatuses.end();
  };
  for (std::int64_t i = 0; i < r.size; ++i) {
    const std::int64_t n = r.first + i;
    const auto problem = [n](const std::string& what) {
      return "configuration " + std::to_string(n) + " has " + what;
    };
    const Status status = r.status[i];
    const Status survival = r.survival_status[i];
    const int strides = r.strides_completed[i];
    const int survived = r.steps_survived[i];
    if (!known(status) || !known(survival)) return problem("a status outside its enumeration");
    if (status == Status::not_run) {
      if (strides != 0 || survived != -1 || survival != Status::not_run) return problem("results but no run");
      continue;
    }
    if (strides < 0 || strides > spec.strides || (status == Status::ok) != (strides == spec.strides)) {
      return problem(std::to_string(strides) + " strides of " + std::to_string(spec.strides) +
                     " with status " + std::string(status_name(status)));
    }
    if (status == Status::ok && spec.survival_steps > 0) {
      if (survived < 0 || survived > spec.survival_steps || survival == Status::not_run) {
        return problem(std::to_string(survived) + " touchdowns survived of a test to " +
                       std::to_string(spec.survival_steps));
      }
    } else if (survived != -1 || survival != Status::not_run) {
      return problem("a survival test it does not get");
    }
    const detail::Configuration c = detail::configuration(spec, n);
    const std::int64_t vlo = i * (r.strides + 1);
    if (r.y_vlo[vlo] != c.start.y || r.vy_vlo[vlo] != c.start.vy || r.t_vlo[vlo] != 0.0) {
      return problem("a start other than its own (the results of another configuration?)");
    }
    for (int k = 1; k <= strides; ++k) {
      if (!std::isfinite(r.y_vlo[vlo + k]) || !std::isfinite(r.vy_vlo[vlo + k]) ||
          !std::isfinite(r.t_vlo[vlo + k]) || !std::isfinite(r.step_length[i * r.strides + k - 1])) {
        return problem("a VLO that is not finite");
      }
    }
    if (!(r.t_end[i] >= 0.0) || !std::isfinite(r.t_end[i]) || r.integration_steps[i] < 0 ||
        (status != Status::invalid_energy &&
         !(r.energy_error[i] >= 0.0 && std::isfinite(r.energy_error[i])))) {
      return problem("an end time, energy error or step count out of range");
    }
  }
  return {};
}

} // namespace

std::uint64_t fnv1a(const void* data, std::size_t size, std::uint64_t h) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < size; ++i) h = (h ^ p[i]) * 1099511628211ull;
  return h;
}

std::int64_t default_chunk_size(std::int64_t size) {
  const std::int64_t fit = (size + kMaxChunks - 1) / kMaxChunks;
  return std::max<std::int64_t>(fit, std::clamp<std::int64_t>(size / 64, 256, 16384));
}

std::string check_chunk_size(std::int64_t chunk_size, std::int64_t size) {
  if (chunk_size < 1 || chunk_size > (std::int64_t{1} << 24)) {
    return "chunk size must be between 1 and " + std::to_string(std::int64_t{1} << 24) + ", got " +
           std::to_string(chunk_size);
  }
  if ((size + chunk_size - 1) / chunk_size > kMaxChunks) {
    return "chunk size " + std::to_string(chunk_size) + " makes more than " + std::to_string(kMaxChunks) +
           " chunks of this grid; choose a larger one";
  }
  return {};
}

std::string scan_identity(const ScanSpec& spec, const Integrator& integrator, std::int64_t chunk_size) {
  std::ostringstream out;
  out << "version " << SLIPWALK_VERSION_STRING << "\n"
      << "git_revision " << kSlipwalkGitRevision << "\n"
      << "integrator " << describe(integrator, spec.dt) << "\n"
      << "chunk_size " << chunk_size << "\n"
      << to_toml(spec);
  return out.str();
}

bool is_scan_journal(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) return false;
  struct stat info {};
  char head[kMagicSize];
  const bool journal = ::fstat(fd, &info) == 0 && S_ISREG(info.st_mode) && read_at(fd, 0, head, kMagicSize) &&
                       std::memcmp(head, kMagic, kMagicSize) == 0;
  ::close(fd);
  return journal;
}

ScanJournal::ScanJournal(std::string path, int fd, const ScanSpec& spec, std::int64_t chunk_size)
    : path_(std::move(path)),
      fd_(fd),
      spec_(spec),
      chunking_{spec.grid.size(), chunk_size},
      offsets_(std::size_t(chunking_.count()), -1),
      last_sync_ns_(now_ns()) {}

ScanJournal::ScanJournal(ScanJournal&& o) noexcept
    : path_(std::move(o.path_)),
      fd_(o.fd_),
      spec_(std::move(o.spec_)),
      chunking_(o.chunking_),
      offsets_(std::move(o.offsets_)),
      chunks_done_(o.chunks_done_),
      configurations_done_(o.configurations_done_),
      last_sync_ns_(o.last_sync_ns_) {
  o.fd_ = -1;
}

ScanJournal::~ScanJournal() {
  if (fd_ >= 0) ::close(fd_);
}

ScanJournal ScanJournal::create(const std::string& path, const std::string& identity, const ScanSpec& spec,
                                std::int64_t chunk_size) {
  // Truncated only once locked: a journal another run holds is refused whole.
  const int fd = open_locked(path, O_RDWR | O_CREAT | O_NOFOLLOW);
  ScanJournal j(path, fd, spec, chunk_size);
  if (::ftruncate(fd, 0) != 0) throw Error("cannot truncate " + path + ": " + std::strerror(errno));
  std::string header(kMagic, kMagicSize);
  put(header, identity.size());
  header += identity;
  put(header, fnv1a(identity.data(), identity.size()));
  write_all(fd, header, path);
  j.sync();
  return j;
}

ScanJournal ScanJournal::open(const std::string& path, const std::string& identity, const ScanSpec& spec,
                              std::int64_t chunk_size) {
  const int fd = open_locked(path, O_RDWR | O_NONBLOCK | O_NOFOLLOW);
  ScanJournal j(path, fd, spec, chunk_size);
  struct stat info {};
  if (::fstat(fd, &info) != 0 || !S_ISREG(info.st_mode)) throw Error(path + " is not a regular file");
  char head[kMagicSize];
  std::uint64_t length = 0;
  if (!read_at(fd, 0, head, kMagicSize) || std::memcmp(head, kMagic, kMagicSize) != 0 ||
      !read_at(fd, kMagicSize, &length, sizeof length)) {
    throw Error(path + " is not a slipwalk partial scan");
  }
  if (length > kMaxIdentity) throw Error(path + ": its header is damaged (too long)");
  std::string stored(length, '\0');
  std::uint64_t checksum = 0;
  if (!read_at(fd, kMagicSize + 8, stored.data(), length) ||
      !read_at(fd, kMagicSize + 8 + length, &checksum, 8) ||
      checksum != fnv1a(stored.data(), stored.size())) {
    throw Error(path + ": its header is damaged (truncated or failing its checksum)");
  }
  if (stored != identity) {
    throw Error(path + " is a partial scan of another grid, configuration or version: its " +
                first_difference(stored, identity) + "; remove it or run with --overwrite");
  }
  j.scan_records(kMagicSize + 8 + length + 8);
  return j;
}

std::string ScanJournal::chunk_name(std::int64_t chunk) const {
  return path_ + ": the record of chunk " + std::to_string(chunk);
}

bool ScanJournal::read_record(std::uint64_t at, std::uint64_t& chunk, std::vector<char>& payload) const {
  char tag[8];
  std::uint64_t bytes = 0;
  if (!read_at(fd_, at, tag, 8) || std::memcmp(tag, kRecordTag, 8) != 0 || !read_at(fd_, at + 8, &chunk, 8) ||
      !read_at(fd_, at + 16, &bytes, 8) || chunk >= std::uint64_t(chunking_.count()) ||
      bytes != record_bytes(spec_.strides) *
                   std::uint64_t(chunking_.end(std::int64_t(chunk)) - chunking_.begin(std::int64_t(chunk)))) {
    return false;
  }
  payload.resize(bytes);
  std::uint64_t checksum = 0;
  return read_at(fd_, at + 24, payload.data(), bytes) && read_at(fd_, at + 24 + bytes, &checksum, 8) &&
         checksum == fnv1a(payload.data(), bytes, fnv1a(&chunk, 8));
}

void ScanJournal::set_checked(std::int64_t chunk, const std::vector<char>& payload, ScanResults& r) const {
  std::string problem = set_from_result_bytes(r, payload.data(), payload.size())
                            ? check_results(spec_, r)
                            : std::string("a status outside its enumeration");
  if (!problem.empty()) {
    throw Error(chunk_name(chunk) + " is not a result of this scan (" + problem +
                "); remove the journal or run with --overwrite");
  }
}

void ScanJournal::scan_records(std::uint64_t at) {
  std::uint64_t chunk = 0;
  std::vector<char> payload;
  // Every record is checked before anything is computed or written: a record whose checksum
  // holds was written whole, so values it holds that no run makes, or a chunk twice, are not a
  // torn write but a journal that something else wrote into.
  while (read_record(at, chunk, payload)) {
    const std::int64_t c = std::int64_t(chunk);
    if (offsets_[chunk] >= 0) {
      throw Error(path_ + " holds two records of chunk " + std::to_string(c) +
                  "; remove the journal or run with --overwrite");
    }
    ScanResults r(spec_, chunking_.begin(c), chunking_.end(c) - chunking_.begin(c));
    set_checked(c, payload, r);
    offsets_[chunk] = std::int64_t(at);
    ++chunks_done_;
    configurations_done_ += r.size;
    at += 24 + payload.size() + 8;
  }
  // What follows the last whole record is a write cut short: appends go on from there.
  if (::ftruncate(fd_, static_cast<off_t>(at)) != 0 || ::lseek(fd_, static_cast<off_t>(at), SEEK_SET) < 0) {
    throw Error("cannot truncate " + path_ + ": " + std::strerror(errno));
  }
}

void ScanJournal::append(std::int64_t chunk, const ScanResults& r) {
  const std::uint64_t index = std::uint64_t(chunk);
  std::string record(kRecordTag, 8);
  record.reserve(24 + record_bytes(spec_.strides) * std::size_t(r.size) + 8);
  put(record, index);
  const std::size_t bytes = record_bytes(spec_.strides) * std::size_t(r.size);
  put(record, bytes);
  const std::size_t payload_at = record.size();
  append_result_bytes(r, record);
  put(record, fnv1a(record.data() + payload_at, bytes, fnv1a(&index, 8)));
  const off_t at = ::lseek(fd_, 0, SEEK_END);
  write_all(fd_, record, path_);
  offsets_[chunk] = std::int64_t(at);
  ++chunks_done_;
  configurations_done_ += r.size;
  if (now_ns() - last_sync_ns_ > kSyncNs) sync();
}

void ScanJournal::sync() {
  if (::fsync(fd_) != 0) throw Error("cannot sync " + path_ + ": " + std::strerror(errno));
  last_sync_ns_ = now_ns();
}

void ScanJournal::read(std::int64_t chunk, ScanResults& r) const {
  // Read again as at the opening, in case the file changed since.
  std::uint64_t index = 0;
  std::vector<char> payload;
  if (!read_record(std::uint64_t(offsets_[chunk]), index, payload) || index != std::uint64_t(chunk)) {
    throw Error(chunk_name(chunk) + " is no longer whole where it was written (the file changed meanwhile)");
  }
  set_checked(chunk, payload, r);
}

} // namespace slipwalk
