#pragma once
/// \file
/// Output files that appear whole or not at all: written to a temporary name beside the target
/// and moved into place at the end; an existing file is replaced only when asked to.
#include <string>

namespace slipwalk {

/// Throws Error unless `path` can be written: its directory exists, and it is not an existing
/// file unless `overwrite`. Call before the work, so a long run does not end in a refusal.
void check_output_path(const std::string& path, bool overwrite);

/// A temporary file beside `path`, removed unless committed.
class PendingOutput {
 public:
  PendingOutput(std::string path, bool overwrite);
  PendingOutput(const PendingOutput&) = delete;
  PendingOutput& operator=(const PendingOutput&) = delete;
  ~PendingOutput();

  const std::string& temporary() const { return temporary_; }
  /// Moves the temporary file to `path`. Without `overwrite` this fails, and leaves any file at
  /// `path` as it was, if one appeared there meanwhile.
  void commit();

 private:
  std::string path_;
  std::string temporary_;
  bool overwrite_;
  bool committed_ = false;
};

/// Installs handlers so that SIGINT and SIGTERM set a flag instead of killing the process
/// (which would leave the temporary file behind); long loops poll interrupted().
void install_interrupt_handler();
bool interrupted();

} // namespace slipwalk
