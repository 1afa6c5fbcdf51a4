#pragma once
/// \file
/// Output files that appear whole or not at all: written to a temporary name beside the target
/// and moved into place at the end; an existing file is replaced only when asked to.
///
/// The temporary is `<target>.partial-<pid>`. A process killed where no handler runs (SIGKILL,
/// a power cut) leaves its temporary behind; the next run to the same output removes those
/// whose process is gone. An output that is a symbolic link names its target: `--overwrite`
/// replaces the file it points to, and the link stays.
#include <string>
#include <vector>

namespace slipwalk {

/// Throws Error unless `path` can be written, checked before the work so that a long run does
/// not end in a refusal: it is not an existing file unless `overwrite`, not a directory, device,
/// FIFO or dangling symbolic link, not the same file (device and inode, whatever its name) as
/// any of `inputs`, and a file of its temporary's name can be created beside it (its directory
/// exists and is writable, the name is not too long for the file system). Also removes the
/// temporaries of earlier runs to `path` whose process is gone.
void check_output_path(const std::string& path, bool overwrite, const std::vector<std::string>& inputs = {});

/// A temporary file beside `path`, removed unless committed (also by a second interrupt).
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
  std::string path_; ///< the target: `path`, or the file a symbolic link there points to
  std::string temporary_;
  bool overwrite_;
  bool committed_ = false;
  int slot_ = -1; ///< where the interrupt handler finds the temporary's name
};

/// Installs handlers so that SIGINT, SIGTERM and SIGHUP set a flag instead of killing the
/// process (which would leave the temporary file behind); long loops poll interrupted(). A
/// second signal ends the process at once, removing the pending temporaries first.
void install_interrupt_handler();
bool interrupted();

} // namespace slipwalk
