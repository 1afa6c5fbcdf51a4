// Every writer on a full disk (a small tmpfs, mounted for the test: root only): one line of
// error, the output printed before the write intact, no temporary file left, no crash at exit
// (HDF5 1.10 crashed at exit after a failed flush). Where no tmpfs can be mounted the test
// exits with kSkipped, which ctest reports as skipped: it does not pass without running.
#include <catch2/catch.hpp>

#include <sys/mount.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>

#include "process.hpp"

using namespace slipwalk::testing;

namespace {

constexpr int kSkipped = 77; // SKIP_RETURN_CODE in tests/CMakeLists.txt

/// A 300 KiB tmpfs at `path`, filled to within a few KiB, unmounted at the end.
class FullDisk {
 public:
  explicit FullDisk(const std::filesystem::path& path) : path_(path) {
    std::filesystem::create_directory(path_);
    if (mount("tmpfs", path_.c_str(), "tmpfs", 0, "size=300k") != 0) {
      std::fprintf(
          stderr, "SKIPPED: cannot mount a tmpfs at %s (%s; it needs root): the full-disk test did not run\n",
          path_.c_str(), std::strerror(errno));
      std::exit(kSkipped);
    }
    write_text(path_ / "filler", std::string(296 * 1024, 'f'));
  }
  ~FullDisk() { umount(path_.c_str()); }
  std::string operator/(const std::string& name) const { return (path_ / name).string(); }
  int entries() const {
    int n = 0;
    for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(path_)) ++n;
    return n;
  }

 private:
  std::filesystem::path path_;
};

} // namespace

TEST_CASE("Every writer on a full disk fails in one line, keeps its stdout and leaves nothing",
          "[app][full-disk]") {
  const ScratchDir dir;
  const FullDisk disk(dir / "disk");
  const struct {
    std::string program;
    std::string command;
    std::string output;
    std::string printed; ///< stdout before the write
  } writers[] = {
      {"walk", std::string(SLIPWALK_WALK) + " --energy 839 --alpha 1.068 --y0 0.995 --steps 4 -o ",
       disk / "walk.h5", "end: ok"},
      {"scan_grid", std::string(SLIPWALK_SCAN_GRID) + " --energy-count 3 --alpha-count 4 --y0-count 3 -q -o ",
       disk / "scan.h5", ""},
      {"find_fixed_points", std::string(SLIPWALK_FIND_FIXED_POINTS) + " --energy 812 --alpha 1.236 -o ",
       disk / "fixed_points.h5", ""},
  };
  for (const auto& w : writers) {
    const Run r = run(w.command + w.output);
    INFO(w.command << w.output << " -> exit " << r.exit_code << ", stderr: " << r.err);
    CHECK(r.exit_code == 1);
    CHECK(lines(r.err) == 1);
    CHECK(r.err.rfind(w.program + ": error: cannot write " + w.output + ".partial", 0) == 0);
    CHECK(r.err.find("No space left on device") != std::string::npos);
    CHECK(r.out.find(w.printed) != std::string::npos);
    // The filler, and scan_grid's journal (whatever of it fitted: --resume goes on from there).
    CHECK(disk.entries() == (w.program == "scan_grid" ? 2 : 1));
    if (w.program == "scan_grid") std::filesystem::remove(w.output + ".partial");
  }
}

TEST_CASE("scan_grid on a disk that holds its journal but not its file keeps the journal",
          "[app][full-disk]") {
  const ScratchDir dir;
  const FullDisk disk(dir / "disk");
  // The filler leaves a few KiB; the journal of 16 configurations is 2 KiB, the file more.
  const std::string out = disk / "scan.h5";
  const Run r =
      run(std::string(SLIPWALK_SCAN_GRID) + " --energy-count 2 --alpha-count 4 --y0-count 2 -q -o " + out);
  INFO("exit " << r.exit_code << ", stderr: " << r.err);
  CHECK(r.exit_code == 1);
  CHECK(lines(r.err) == 1);
  CHECK(r.err.rfind("scan_grid: error: ", 0) == 0);
  CHECK(!std::filesystem::exists(out));
  CHECK(disk.entries() == 2); // the filler and the whole journal: --resume writes the file later
}
