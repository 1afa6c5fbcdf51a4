// scan_grid at scale: results streamed through its journal and resumed after SIGKILL and SIGTERM
// with the data of an uninterrupted run, any parameter as an axis (read back by xarray), and
// the bad inputs of resuming, of axes and of MPI refused in one line with no file touched. The
// MPI tests (their own executable, label mpi) run mpirun -n 2 and -n 3 against one process.
#include <catch2/catch.hpp>

#include <fcntl.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include <slipwalk/io/config.hpp>
#include <slipwalk/io/error.hpp>
#include <slipwalk/io/scan_file.hpp>
#include <slipwalk/io/scan_journal.hpp>
#include "../regression/same_results.hpp"
#include "process.hpp"

using namespace slipwalk;
using namespace slipwalk::testing;
namespace fs = std::filesystem;

namespace {

const std::string kScanGrid = SLIPWALK_SCAN_GRID;

/// 19200 configurations of the seed's ranges, 0.2 to 2 s on one thread: in 48 chunks, streamed
/// (no results held in memory), so that each chunk is in the journal as soon as it is done.
const std::vector<std::string> kKillable{
    "--energy-count", "24",  "--alpha-count", "32", "--y0-count", "25", "--threads", "1",
    "--chunk-size",   "400", "--memory",      "0",  "-q"};
/// The bytes of a chunk's record in the journal (kResultFields of 2 strides: 112 a configuration).
constexpr std::uintmax_t kRecord = 400 * 112 + 32;

std::string joined(const std::vector<std::string>& args) {
  std::string s;
  for (const std::string& a : args) s += " " + a;
  return s;
}

std::uintmax_t size_of(const fs::path& p) {
  std::error_code ec;
  const std::uintmax_t n = fs::file_size(p, ec);
  return ec ? 0 : n;
}

/// scan_grid started with `args` in the background, its stderr discarded; returns its pid.
pid_t start(const std::vector<std::string>& args) {
  const pid_t pid = fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    std::vector<char*> argv{const_cast<char*>(kScanGrid.c_str())};
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    const int null = open("/dev/null", O_WRONLY);
    dup2(null, STDERR_FILENO);
    execv(argv[0], argv.data());
    _exit(127);
  }
  return pid;
}

/// scan_grid run with `args` in the background until its journal holds `records` chunks, then
/// sent `signal`; returns its exit code (128 + the signal if it ended by it).
int stop_when(const std::vector<std::string>& args, const fs::path& journal, int records, int signal) {
  const pid_t pid = start(args);
  int status = 0;
  while (waitpid(pid, &status, WNOHANG) == 0) {
    if (size_of(journal) >= 4096 + records * kRecord) {
      kill(pid, signal);
      waitpid(pid, &status, 0);
      break;
    }
    std::this_thread::sleep_for(std::chrono::microseconds(500));
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

/// scan_grid run with `args` in the background and sent `signal` after `delay`; returns its exit
/// code (128 + the signal if it ended by it).
int stop_after(const std::vector<std::string>& args, std::chrono::milliseconds delay, int signal) {
  const pid_t pid = start(args);
  std::this_thread::sleep_for(delay);
  kill(pid, signal);
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

std::vector<std::string> with_output(std::vector<std::string> args, const std::string& out) {
  args.push_back("-o");
  args.push_back(out);
  return args;
}

} // namespace

TEST_CASE("A scan killed by SIGKILL at several points and resumed is the uninterrupted scan",
          "[app][scan_grid][resume]") {
  const ScratchDir dir;
  const std::string whole = (dir / "whole.h5").string();
  REQUIRE(run(kScanGrid + joined(with_output(kKillable, whole))).exit_code == 0);

  const std::string out = (dir / "resumed.h5").string();
  const fs::path journal = out + ".partial";
  std::vector<std::string> args = with_output(kKillable, out);
  CHECK(stop_when(args, journal, 6, SIGKILL) == 128 + SIGKILL);
  args.push_back("--resume");
  for (int records : {18, 30}) {
    INFO("killed at " << records << " chunks");
    CHECK(stop_when(args, journal, records, SIGKILL) == 128 + SIGKILL);
    CHECK(!fs::exists(out));
  }
  // A record torn as a SIGKILL in the middle of its write leaves it: dropped, and recomputed.
  const std::uintmax_t size = size_of(journal);
  REQUIRE(size > 30 * kRecord);
  fs::resize_file(journal, size - kRecord / 2);
  const Run r = run(kScanGrid + joined(args));
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  CHECK(!fs::exists(journal));
  const ScanFile a = read_scan_file(whole);
  const ScanFile b = read_scan_file(out);
  CHECK(to_toml(a.run.spec) == to_toml(b.run.spec));
  check_same_results(a.results, b.results);
  // Not a vacuous comparison: the scan has walkers and survivors.
  CHECK(std::count(b.results.status.begin(), b.results.status.end(), Status::ok) > 1000);
}

TEST_CASE("SIGTERM leaves a partial scan that --resume finishes, and readers refuse it meanwhile",
          "[app][scan_grid][resume][signal]") {
  const ScratchDir dir;
  const std::string out = (dir / "scan.h5").string();
  const fs::path journal = out + ".partial";
  std::vector<std::string> args = with_output(kKillable, out);
  CHECK(stop_when(args, journal, 10, SIGTERM) == 130);
  CHECK(!fs::exists(out));
  REQUIRE(is_scan_journal(journal.string()));
  CHECK_THROWS_WITH(read_scan_file(journal.string()), Catch::Contains("a partial scan"));
  const Run refused = run(std::string(SLIPWALK_FIND_FIXED_POINTS) + " " + journal.string() + " -o " +
                          (dir / "fp.h5").string());
  CHECK(refused.exit_code == 1);
  CHECK(lines(refused.err) == 1);
  CHECK(refused.err.find("a partial scan") != std::string::npos);
  // Without --resume, the partial scan is neither continued nor replaced.
  const std::string before = read_text(journal);
  const Run again = run(kScanGrid + joined(args));
  CHECK(again.exit_code == 1);
  CHECK(again.err.find("--resume") != std::string::npos);
  CHECK(read_text(journal) == before);

  args.push_back("--resume");
  const Run resumed = run(kScanGrid + joined(args));
  INFO(resumed.err);
  REQUIRE(resumed.exit_code == 0);
  const ScanFile f = read_scan_file(out);
  // The results of the chunks before the stop and after it, as the library computes them.
  ScanResults direct(f.run.spec);
  run_scan(f.run.spec, 0, direct.size, direct);
  check_same_results(f.results, direct);
}

TEST_CASE("A scan held in memory gives its journal every chunk done when stopped, and --resume ends it",
          "[app][scan_grid][resume][signal]") {
  const ScratchDir dir;
  const std::string out = (dir / "scan.h5").string();
  const fs::path journal = out + ".partial";
  // 57600 configurations in 144 chunks, held in memory (the default budget): the journal gets
  // them once a second, or when the scan is stopped, here a third of the way through a whole run
  // (about 0.2 s on a laptop).
  // clang-format off
  std::vector<std::string> args{"--energy-count", "72", "--alpha-count", "32", "--y0-count", "25",
                                "--threads", "1", "--chunk-size", "400", "-q", "-o"};
  // clang-format on
  const auto start = std::chrono::steady_clock::now();
  REQUIRE(run(kScanGrid + joined(args) + " " + (dir / "whole.h5").string()).exit_code == 0);
  const auto whole = std::chrono::steady_clock::now() - start;
  args.push_back(out);
  CHECK(stop_after(args, std::chrono::duration_cast<std::chrono::milliseconds>(whole / 3), SIGTERM) == 130);
  CHECK(!fs::exists(out));
  REQUIRE(is_scan_journal(journal.string()));
  CHECK(size_of(journal) >= 4096 + 10 * kRecord);
  args.push_back("--resume");
  const Run resumed = run(kScanGrid + joined(args));
  INFO(resumed.err);
  REQUIRE(resumed.exit_code == 0);
  CHECK(!fs::exists(journal));
  const ScanFile f = read_scan_file(out);
  ScanResults direct(f.run.spec);
  run_scan(f.run.spec, 0, direct.size, direct);
  check_same_results(f.results, direct);
}

TEST_CASE("Any parameter is an axis: a 4-axis grid reads back in xarray with its coordinates",
          "[app][scan_grid][axes]") {
  const ScratchDir dir;
  const std::string out = (dir / "four.h5").string();
  const Run r =
      run(kScanGrid +
          " --energy-min 700 --energy-max 840 --energy-count 4 --alpha-min 1.1 --alpha-max 1.3 "
          "--alpha-count 3 --y0-count 5 --stiffness-min 10000 --stiffness-max 22000 --stiffness-count 3 "
          "--vy0 0.25 --chunk-size 7 -q -o " +
          out);
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const ScanFile f = read_scan_file(out);
  CHECK(f.run.spec.grid.size() == 4 * 3 * 5 * 3);
  CHECK(f.run.spec.grid.vy0 == 0.25);
  // The file holds what the library computes, stiffness varying fastest.
  ScanResults direct(f.run.spec);
  run_scan(f.run.spec, 0, direct.size, direct);
  check_same_results(f.results, direct);
  const Run py = run(std::string(SLIPWALK_PYTHON) + " " + SLIPWALK_CHECK_AXES + " " + out);
  INFO(py.out << py.err);
  CHECK(py.exit_code == 0);
}

TEST_CASE("scan_grid refuses bad axes and resumes of another scan in one line, touching no file",
          "[app][scan_grid][bad-input]") {
  const ScratchDir dir;
  const std::string out = (dir / "out.h5").string();
  const std::string tiny =
      " --energy-count 3 --energy-min 810 --energy-max 840 --alpha-count 4 --alpha-min 1.05 "
      "--alpha-max 1.25 --y0-count 3 --chunk-size 10 -q -o " +
      out;
  const auto refused = [&](const std::string& args, const std::string& says) {
    const Run r = run(kScanGrid + tiny + args);
    INFO(args << " -> exit " << r.exit_code << ", stderr: " << r.err);
    CHECK(r.exit_code == 1);
    CHECK(lines(r.err) == 1);
    CHECK(r.err.find(says) != std::string::npos);
    CHECK(!fs::exists(out));
  };
  refused(" --stiffness-min 1e4 --stiffness-max 2e4 --stiffness-count 0", "stiffness count must be positive");
  refused(" --vy0-min 0.5 --vy0-max 0.1 --vy0-count 3", "vy0 range is inverted");
  refused(" --mass-min -1 --mass-max 80 --mass-count 3", "mass must be positive");
  refused(" --energy-count 100000 --alpha-count 100000 --y0-count 100000 --gravity-count 100000",
          "more than 1125899906842624 configurations");
  refused(" --vy0 0.1 --vy0-count 3", "--vy0 fixes what --vy0-count makes an axis");
  refused(" --chunk-size 0", "chunk size must be between");
  refused(" --memory -1", "--memory must be between 0 and 1073741824 MiB, got -1");
  CHECK(fs::is_empty(dir.path()));

  // A journal of this very grid but another version, another grid, another configuration.
  ScanSpec spec;
  spec.grid.energy = {810.0, 840.0, 3};
  spec.grid.alpha = {1.05, 1.25, 4};
  spec.grid.y0_fraction = {0.0, 1.0, 3};
  const std::string here = scan_identity(spec, {}, 10);
  const std::string version = here.substr(0, here.find('\n'));
  ScanSpec finer = spec;
  finer.grid.alpha.count = 5;
  ScanSpec other_dt = spec;
  other_dt.dt = 5e-4;
  const struct {
    std::string identity;
    std::string says;
  } journals[] = {{"version 0.0.1-other" + here.substr(version.size()), "version 0.0.1-other"},
                  {scan_identity(finer, {}, 10), "count = 5"},
                  {scan_identity(other_dt, {}, 10), "dt 0.0005 s"}};
  const fs::path journal = out + ".partial";
  for (const auto& j : journals) {
    ScanJournal::create(journal.string(), j.identity, spec, 10);
    const std::string before = read_text(journal);
    refused(" --resume", "partial scan of another grid, configuration or version");
    refused(" --resume", j.says);
    CHECK(read_text(journal) == before);
  }
  // The same identity resumes: the journal names exactly what the run computes.
  ScanJournal::create(journal.string(), here, spec, 10);
  CHECK(run(kScanGrid + tiny + " --resume").exit_code == 0);
  CHECK(fs::exists(out));
  CHECK(!fs::exists(journal));
}
