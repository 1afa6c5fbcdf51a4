#include <slipwalk/io/output_file.hpp>

#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include <slipwalk/io/error.hpp>

namespace slipwalk {
namespace {

volatile std::sig_atomic_t interrupt_flag = 0;

extern "C" void on_interrupt(int) { interrupt_flag = 1; }

std::string directory_of(const std::string& path) {
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  return parent.empty() ? std::string(".") : parent.string();
}

} // namespace

void check_output_path(const std::string& path, bool overwrite) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (path.empty()) throw Error("output path is empty");
  const std::string directory = directory_of(path);
  if (!fs::is_directory(directory, ec)) throw Error("output directory " + directory + " does not exist");
  if (fs::is_directory(path, ec)) throw Error("output " + path + " is a directory");
  if (fs::exists(path, ec) && !overwrite) {
    throw Error("output " + path + " exists; pass --overwrite to replace it");
  }
  if (access(directory.c_str(), W_OK) != 0) throw Error("output directory " + directory + " is not writable");
}

PendingOutput::PendingOutput(std::string path, bool overwrite)
    : path_(std::move(path)),
      temporary_(path_ + ".partial-" + std::to_string(getpid())),
      overwrite_(overwrite) {}

PendingOutput::~PendingOutput() {
  if (!committed_) std::remove(temporary_.c_str());
}

void PendingOutput::commit() {
  if (overwrite_) {
    if (std::rename(temporary_.c_str(), path_.c_str()) != 0) {
      throw Error("cannot move " + temporary_ + " to " + path_ + ": " + std::strerror(errno));
    }
  } else {
    // link() refuses to replace an existing file, where rename() would replace it silently.
    if (link(temporary_.c_str(), path_.c_str()) != 0) {
      const int error = errno;
      if (error == EEXIST) throw Error("output " + path_ + " exists; pass --overwrite to replace it");
      throw Error("cannot create " + path_ + ": " + std::strerror(error));
    }
    std::remove(temporary_.c_str());
  }
  committed_ = true;
}

void install_interrupt_handler() {
  struct sigaction action {};
  action.sa_handler = on_interrupt;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

bool interrupted() { return interrupt_flag != 0; }

} // namespace slipwalk
