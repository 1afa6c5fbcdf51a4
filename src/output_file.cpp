#include <slipwalk/io/output_file.hpp>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include <slipwalk/io/error.hpp>

namespace slipwalk {
namespace {

namespace fs = std::filesystem;

std::atomic<int> interrupts{0};

// The temporaries a second interrupt removes before ending the process: names copied where the
// handler can read them without allocating (it may only make async-signal-safe calls).
constexpr int kSlots = 4;
constexpr std::size_t kNameSize = 4200;
char slot_names[kSlots][kNameSize];
std::atomic<bool> slot_used[kSlots];

extern "C" void on_interrupt(int signal) {
  if (interrupts.fetch_add(1) == 0) return;
  for (int i = 0; i < kSlots; ++i) {
    if (slot_used[i].load()) ::unlink(slot_names[i]);
  }
  static const char message[] = "interrupted again: stopping now\n";
  [[maybe_unused]] const ssize_t written = ::write(STDERR_FILENO, message, sizeof message - 1);
  _exit(128 + signal);
}

int register_temporary(const std::string& name) {
  if (name.size() >= kNameSize) return -1; // longer than any path the system can create
  for (int i = 0; i < kSlots; ++i) {
    if (slot_used[i].load()) continue;
    std::memcpy(slot_names[i], name.c_str(), name.size() + 1);
    slot_used[i].store(true);
    return i;
  }
  return -1;
}

std::string directory_of(const std::string& path) {
  const fs::path parent = fs::path(path).parent_path();
  return parent.empty() ? std::string(".") : parent.string();
}

std::string temporary_suffix(pid_t pid) { return ".partial-" + std::to_string(pid); }

/// What `path` names as an output: itself, or the file a symbolic link there points to.
struct Target {
  std::string path;
  bool exists = false;
  struct stat info {};
};

Target resolve(const std::string& path) {
  Target t{path, false, {}};
  if (::lstat(path.c_str(), &t.info) != 0) {
    if (errno == ENOENT || errno == ENOTDIR) return t; // the directory check says which
    throw Error("cannot examine output " + excerpt(path, 200) + ": " + std::strerror(errno));
  }
  t.exists = true;
  if (!S_ISLNK(t.info.st_mode)) return t;
  std::error_code ec;
  const fs::path link_target = fs::read_symlink(path, ec);
  if (::stat(path.c_str(), &t.info) != 0) {
    throw Error("output " + excerpt(path, 200) + " is a symbolic link to " +
                excerpt(link_target.string(), 200) + ", which does not exist");
  }
  t.path = fs::canonical(path, ec).string();
  if (ec) throw Error("cannot follow the symbolic link " + excerpt(path, 200) + ": " + ec.message());
  return t;
}

/// Removes `<target>.partial-<pid>` files whose process no longer exists on this machine.
void remove_stale_temporaries(const std::string& target) {
  const std::string prefix = fs::path(target).filename().string() + ".partial-";
  std::error_code ec;
  for (const fs::directory_entry& entry : fs::directory_iterator(directory_of(target), ec)) {
    const std::string name = entry.path().filename().string();
    if (name.size() <= prefix.size() || name.size() > prefix.size() + 10 || name.rfind(prefix, 0) != 0)
      continue;
    const std::string digits = name.substr(prefix.size());
    if (digits.find_first_not_of("0123456789") != std::string::npos) continue;
    const long pid = std::stol(digits);
    if (pid <= 0 || pid == ::getpid()) continue;
    if (::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH) fs::remove(entry.path(), ec);
  }
}

/// Creates and removes a file of the temporary's name beside `target`: whatever keeps that
/// from working (a read-only or pseudo file system such as /proc, permissions, a name too long
/// with the suffix) is found now rather than after the work.
void probe_temporary(const std::string& target, const std::string& shown) {
  const std::string probe = target + temporary_suffix(::getpid());
  for (int attempt = 0; attempt < 2; ++attempt) {
    const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
    if (fd >= 0) {
      ::close(fd);
      ::unlink(probe.c_str());
      return;
    }
    // Left by an earlier process with our pid: it cannot be in use.
    if (errno == EEXIST && attempt == 0 && ::unlink(probe.c_str()) == 0) continue;
    if (errno == ENAMETOOLONG) {
      const long limit = ::pathconf(directory_of(target).c_str(), _PC_NAME_MAX);
      throw Error("output name " + shown + " is too long: with the suffix " + temporary_suffix(::getpid()) +
                  " of its temporary file it exceeds the file system's " + std::to_string(limit) +
                  " characters");
    }
    break;
  }
  throw Error("cannot create files beside output " + shown + ": " + std::strerror(errno));
}

} // namespace

void check_output_path(const std::string& path, bool overwrite, const std::vector<std::string>& inputs) {
  if (path.empty()) throw Error("output path is empty");
  const std::string shown = excerpt(path, 200);
  const Target target = resolve(path);
  const std::string directory = directory_of(target.path);
  if (!fs::is_directory(directory))
    throw Error("output directory " + excerpt(directory, 200) + " does not exist");
  if (target.exists) {
    if (S_ISDIR(target.info.st_mode)) throw Error("output " + shown + " is a directory");
    if (!S_ISREG(target.info.st_mode)) throw Error("output " + shown + " is not a regular file");
    for (const std::string& input : inputs) {
      struct stat info {};
      if (!input.empty() && ::stat(input.c_str(), &info) == 0 && info.st_dev == target.info.st_dev &&
          info.st_ino == target.info.st_ino) {
        throw Error("output " + shown + " is the input " + excerpt(input, 200) + "; choose another output");
      }
    }
    if (!overwrite) throw Error("output " + shown + " exists; pass --overwrite to replace it");
  }
  remove_stale_temporaries(target.path);
  probe_temporary(target.path, shown);
}

PendingOutput::PendingOutput(std::string path, bool overwrite)
    : path_(resolve(path).path), temporary_(path_ + temporary_suffix(::getpid())), overwrite_(overwrite) {
  slot_ = register_temporary(temporary_);
}

PendingOutput::~PendingOutput() {
  if (slot_ >= 0) slot_used[slot_].store(false);
  if (!committed_) std::remove(temporary_.c_str());
}

void PendingOutput::commit() {
  if (overwrite_) {
    if (std::rename(temporary_.c_str(), path_.c_str()) != 0) {
      throw Error("cannot move " + temporary_ + " to " + path_ + ": " + std::strerror(errno));
    }
  } else {
    // link() refuses to replace an existing file, where rename() would replace it silently. A
    // file system without hard links gets the check and the rename, a moment apart.
    if (::link(temporary_.c_str(), path_.c_str()) != 0) {
      const int error = errno;
      const bool no_links = error == EPERM || error == EOPNOTSUPP || error == ENOSYS;
      if (error == EEXIST || (no_links && fs::exists(fs::symlink_status(path_)))) {
        throw Error("output " + path_ + " exists; pass --overwrite to replace it");
      }
      if (!no_links) throw Error("cannot create " + path_ + ": " + std::strerror(error));
      if (std::rename(temporary_.c_str(), path_.c_str()) != 0) {
        throw Error("cannot move " + temporary_ + " to " + path_ + ": " + std::strerror(errno));
      }
    } else {
      std::remove(temporary_.c_str());
    }
  }
  committed_ = true;
}

void install_interrupt_handler() {
  struct sigaction action {};
  action.sa_handler = on_interrupt;
  action.sa_flags = SA_RESTART; // a write to stdout or a file goes on rather than failing with EINTR
  sigemptyset(&action.sa_mask);
  for (int signal : {SIGINT, SIGTERM, SIGHUP}) sigaction(signal, &action, nullptr);
}

bool interrupted() { return interrupts.load(std::memory_order_relaxed) != 0; }

} // namespace slipwalk
