// The apps against hostile input and hostile stops: steps that would never end, outputs that
// cannot work or would replace an input, experiment files that are not files, a write that
// fails, and interrupts during the work, during a file's write and twice.
#include <catch2/catch.hpp>

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "h5.hpp"
#include "process.hpp"

using namespace slipwalk::testing;

namespace {

namespace fs = std::filesystem;

const std::string kScanGrid = SLIPWALK_SCAN_GRID;
const std::string kFind = SLIPWALK_FIND_FIXED_POINTS;
const std::string kWalk = SLIPWALK_WALK;
const std::string kCompareScans = SLIPWALK_COMPARE_SCANS;
const std::string kTiny =
    " --energy-count 3 --energy-min 810 --energy-max 840 --alpha-count 4 --alpha-min 1.05 "
    "--alpha-max 1.25 --y0-count 3 -q";
const std::string kStable = " --energy 839 --alpha 1.068 --y0 0.995";

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

/// An app run in the background: its stdout read as it comes, its stderr to a file.
class Child {
 public:
  Child(const std::vector<std::string>& args, const fs::path& stderr_file) {
    int out[2];
    REQUIRE(pipe(out) == 0);
    pid_ = fork();
    REQUIRE(pid_ >= 0);
    if (pid_ == 0) {
      dup2(out[1], STDOUT_FILENO);
      const int err = open(stderr_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      dup2(err, STDERR_FILENO);
      std::vector<char*> argv;
      for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
      argv.push_back(nullptr);
      execv(argv[0], argv.data());
      _exit(127);
    }
    close(out[1]);
    out_ = out[0];
  }
  ~Child() {
    if (pid_ > 0) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
    close(out_);
  }

  /// Reads stdout until `marker` has appeared (true) or it ends (false).
  bool read_until(const std::string& marker) {
    char buffer[4096];
    while (out_text_.find(marker) == std::string::npos) {
      const ssize_t n = read(out_, buffer, sizeof buffer);
      if (n <= 0) return false;
      out_text_.append(buffer, static_cast<std::size_t>(n));
    }
    return true;
  }

  void signal(int s) const { kill(pid_, s); }

  /// Waits up to `limit` seconds; the exit code, 128 + the signal that ended it, or -1 (then
  /// the child is killed).
  int wait(double limit) {
    const Clock::time_point start = Clock::now();
    int status = 0;
    while (waitpid(pid_, &status, WNOHANG) == 0) {
      if (seconds_since(start) > limit) return -1;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    pid_ = -1;
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  }

 private:
  pid_t pid_ = -1;
  int out_ = -1;
  std::string out_text_;
};

int partial_files(const fs::path& dir) {
  int n = 0;
  for (const auto& e : fs::directory_iterator(dir))
    n += e.path().filename().string().find(".partial-") != std::string::npos;
  return n;
}

void check_refused(const std::string& command, const std::string& program, const std::string& says) {
  const Run r = run(command);
  INFO(command << " -> exit " << r.exit_code << ", stderr: " << r.err);
  CHECK(r.exit_code != 0);
  CHECK(r.exit_code < 124); // not `timeout`'s 124, nor a signal's 128 + n
  CHECK(lines(r.err) == 1);
  CHECK(r.err.rfind(program + ": error: ", 0) == 0);
  CHECK(r.err.find(says) != std::string::npos);
  CHECK(r.out.empty());
}

} // namespace

TEST_CASE("Steps that would never end are refused, with their ranges in --help", "[app][bad-input][steps]") {
  const ScratchDir dir;
  const std::string out = " -o " + (dir / "out.h5").string();
  check_refused(kWalk + kStable + " --dt 1e-308", "walk", "dt must lie in [1e-06, 0.01] s, got 1e-308");
  check_refused(kWalk + kStable + " --dt 10 --max-stride-time 5", "walk",
                "dt must lie in [1e-06, 0.01] s, got 10");
  check_refused(kWalk + kStable + " --max-stride-time 1e300", "walk",
                "max stride time must lie in [0.1, 100] s");
  check_refused(kFind + " --energy 839 --alpha 1.068 --map-dt 1e-308", "find_fixed_points",
                "map dt must lie in [1e-06, 0.01] s");
  check_refused(kScanGrid + kTiny + out + " --dt 1e-308", "scan_grid", "dt must lie in [1e-06, 0.01] s");
  check_refused(kScanGrid + kTiny + out + " --survival-dt 1e-308", "scan_grid", "survival dt must lie in");
#if SLIPWALK_WITH_CVODE
  check_refused(kScanGrid + kTiny + out + " --integrator cvode --max-step 1e-300", "scan_grid",
                "max step must lie in [1e-06, 1] s, got 1e-300");
  check_refused(kFind + " --energy 839 --alpha 1.068 --integrator cvode --rtol 1e-300", "find_fixed_points",
                "rtol must lie in [1e-15, 0.01]");
#endif
  CHECK(run(kWalk + " --help").out.find("RK4 step [s], 1e-06 to 0.01") != std::string::npos);
  CHECK(run(kFind + " --help").out.find("RK4 step of the stride map [s], 1e-06 to 0.01") !=
        std::string::npos);
  CHECK(std::filesystem::is_empty(dir.path()));
}

TEST_CASE("Hostile option values are refused in one short line", "[app][bad-input]") {
  const ScratchDir dir;
  // The longest argument Linux passes is 128 KiB; an experiment file takes 1 MiB.
  const Run r = run(kWalk + kStable + " --rules " + std::string(100000, 'x'));
  CHECK(r.exit_code == 1);
  CHECK(lines(r.err) == 1);
  CHECK(r.err.size() < 300);
  CHECK(r.err.find("(100000 characters)") != std::string::npos);
  write_text(dir / "rules.toml", "rules = \"" + std::string(1000000, 'x') + "\"\n");
  const Run config = run(kScanGrid + kTiny + " -o " + (dir / "o.h5").string() + " --config " +
                         (dir / "rules.toml").string());
  CHECK(config.exit_code == 1);
  CHECK(lines(config.err) == 1);
  CHECK(config.err.size() < 300);
  CHECK(config.err.find("(1000000 characters)") != std::string::npos);
  fs::remove(dir / "rules.toml");
  const Run newline = run(kWalk + kStable + " --rules 'a\nb'");
  CHECK(lines(newline.err) == 1);
  // CLI11 2.1 looped for ever on an empty argument where an app has an option group (walk's
  // start): fuzz_walk_command found it.
  check_refused("timeout 60 " + kWalk + " '' --steps 30", "walk", "argument 1 is empty");
  check_refused("timeout 60 " + kWalk + kStable + " --rules seed ''", "walk", "argument 9 is empty");
  check_refused(kFind + " --energy 839 --alpha 1.068 --threads 100000", "find_fixed_points",
                "threads must be at least 1 and at most 1024, got 100000");
  check_refused(kScanGrid + kTiny + " -o " + (dir / "o.h5").string() + " --threads 100000", "scan_grid",
                "threads must be at least 1 and at most 1024");
  check_refused(kFind + " --energy 839 --alpha 1.068 --guess nan,nan", "find_fixed_points",
                "--guess 'nan,nan': Y must lie in (0, l0] m and VY be finite");
  // 1e-17 made every difference zero: lambda = 0, "stable", for a gait with |lambda| = 1.118.
  check_refused(kFind + " --energy 839 --alpha 1.068 --jacobian differences --difference-step 1e-17",
                "find_fixed_points",
                "difference step 1e-17 is below 1e-09, 1e5 times the accuracy of the stride map");
  check_refused(kFind + " --energy 839 --alpha 1.068 --jacobian differences --difference-step 0.1",
                "find_fixed_points", "difference step must lie in");
  // A trajectory that could outgrow the memory budget, refused before the walk.
  check_refused(kWalk + kStable + " --steps 10000 -o " + (dir / "w.h5").string(), "walk",
                "more than the 512 MiB a walk may keep; sample every 32 steps");
  CHECK(std::filesystem::is_empty(dir.path()));
}

TEST_CASE("Experiment files that are not files, or nest too deeply, are refused",
          "[app][bad-input][config]") {
  const ScratchDir dir;
  const std::string out = " -o " + (dir / "out.h5").string();
  const std::string fifo = (dir / "fifo.toml").string();
  REQUIRE(mkfifo(fifo.c_str(), 0600) == 0);
  std::string deep = "[a";
  for (int i = 0; i < 50000; ++i) deep += ".a";
  write_text(dir / "deep.toml", deep + "]\n");
  // `timeout`: before these were refused, the FIFO blocked and /dev/zero was read for ever.
  const std::string scan = "timeout 60 " + kScanGrid + kTiny + out;
  check_refused(scan + " --config " + dir.path().string(), "scan_grid", "is a directory");
  check_refused(scan + " --config /dev/zero", "scan_grid", "/dev/zero is not a regular file");
  check_refused(scan + " --config " + fifo, "scan_grid", "fifo.toml is not a regular file");
  check_refused(scan + " --config " + (dir / "deep.toml").string(), "scan_grid",
                "deep.toml:1: nested too deeply");
  check_refused("timeout 60 " + kCompareScans + " " + fifo + " " + fifo, "compare_scans",
                "is not a regular file");
  CHECK(!fs::exists(dir / "out.h5"));
}

TEST_CASE("An output that cannot work, or would replace an input, is refused before the work",
          "[app][bad-input][output]") {
  const ScratchDir dir;
  const std::string scan = (dir / "in.h5").string();
  REQUIRE(run(kScanGrid + kTiny + " -o " + scan).exit_code == 0);
  const std::string scan_bytes = read_text(scan);
  check_refused(kFind + " " + scan + " -o " + (dir / "." / "in.h5").string() + " --overwrite",
                "find_fixed_points", "is the input");
  fs::create_symlink(scan, dir / "link.h5");
  check_refused(kFind + " " + (dir / "link.h5").string() + " -o " + scan + " --overwrite",
                "find_fixed_points", "is the input");
  CHECK(read_text(scan) == scan_bytes);
  const std::string config = (dir / "c.toml").string();
  write_text(config, "strides = 2\n");
  check_refused(kScanGrid + kTiny + " --config " + config + " -o " + config + " --overwrite", "scan_grid",
                "is the input");
  CHECK(read_text(config) == "strides = 2\n");

  check_refused(kScanGrid + kTiny + " -o " + (dir / std::string(245, 'n')).string(), "scan_grid",
                "is too long");
  check_refused(kScanGrid + kTiny + " -o /proc/scan.h5", "scan_grid",
                "cannot create files beside output /proc/scan.h5");
  fs::create_symlink(dir / "nowhere.h5", dir / "dangling.h5");
  check_refused(kWalk + kStable + " -o " + (dir / "dangling.h5").string() + " --overwrite", "walk",
                "which does not exist");
  check_refused(kWalk + kStable + " -o /dev/null --overwrite", "walk", "/dev/null is not a regular file");
  CHECK(partial_files(dir.path()) == 0);
}

TEST_CASE(
    "walk --overwrite on a symbolic link replaces its target and keeps the link, and stale temporaries go",
    "[app][output]") {
  const ScratchDir dir;
  write_text(dir / "target.h5", "old");
  fs::create_symlink(dir / "target.h5", dir / "link.h5");
  const pid_t child = fork();
  if (child == 0) _exit(0);
  waitpid(child, nullptr, 0);
  const fs::path stale = dir / ("target.h5.partial-" + std::to_string(child));
  write_text(stale, std::string(1000, 'p'));
  const Run r = run(kWalk + kStable + " --steps 2 --overwrite -o " + (dir / "link.h5").string());
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  CHECK(fs::is_symlink(dir / "link.h5"));
  CHECK(slipwalk::h5::Reader((dir / "target.h5").string()).string_attribute("slipwalk_file") == "walk");
  CHECK(!fs::exists(stale));
}

TEST_CASE("A write that fails ends in one line, its stdout intact and nothing left behind",
          "[app][write-error]") {
  const ScratchDir dir;
  // A file size limit (ulimit -f, with SIGXFSZ ignored) fails the write as a full disk does.
  const std::string out = (dir / "walk.h5").string();
  const Run r = run("trap '' XFSZ; ulimit -f 64; exec " + kWalk + kStable + " --steps 4 -o " + out);
  INFO(r.err);
  CHECK(r.exit_code == 1); // not 139: HDF5 crashed at exit after its flush had failed
  CHECK(lines(r.err) == 1);
  CHECK(r.err.find("walk: error: cannot write " + out + ".partial-") == 0);
  CHECK(r.err.find("File too large") != std::string::npos);
  CHECK(r.out.find("end: ok at t = ") != std::string::npos);
  CHECK(fs::is_empty(dir.path()));
}

TEST_CASE("find_fixed_points stops at SIGINT, SIGTERM or SIGHUP during its search", "[app][signal]") {
  const ScratchDir dir;
  const std::string out = (dir / "fp.h5").string();
  // At a map dt of 1 us on one thread the whole search takes minutes; it stops within a
  // Newton search from one start (a second or two), whatever the load.
  const std::vector<std::string> args{kFind,  "--energy",  "839", "--alpha", "1.068", "--map-dt",
                                      "1e-6", "--threads", "1",   "-o",      out};
  for (int signal : {SIGINT, SIGTERM, SIGHUP}) {
    INFO("signal " << signal);
    Child child(args, dir / "err");
    std::this_thread::sleep_for(std::chrono::milliseconds(1500));
    child.signal(signal);
    CHECK(child.wait(60.0) == 130);
    CHECK(read_text(dir / "err") == "find_fixed_points: interrupted; no output written\n");
    fs::remove(dir / "err");
    CHECK(fs::is_empty(dir.path()));
  }
}

TEST_CASE("An interrupt during a file's write stops the write", "[app][signal]") {
  const ScratchDir dir;
  const std::string out = (dir / "walk.h5").string();
  // A stable gait (E = 807 J, alpha_17 of the seed grid) for 5000 steps: a million samples, a
  // 20 MB file whose compression and write take seconds.
  const std::vector<std::string> args{kWalk,  "--energy",          "807",     "--alpha", "1.2985249",
                                      "--y0", "0.96840448181104",  "--steps", "5000",    "--every",
                                      "3",    "--max-stride-time", "1",       "-o",      out};
  double whole = 0.0;
  {
    Child child(args, dir / "err");
    REQUIRE(child.read_until("end: ok"));
    const Clock::time_point printed = Clock::now();
    REQUIRE(child.wait(300.0) == 0);
    whole = seconds_since(printed);
    REQUIRE(fs::exists(out));
  }
  fs::remove(out);
  Child child(args, dir / "err");
  REQUIRE(child.read_until("end: ok")); // the table is out: the write has begun
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  const Clock::time_point sent = Clock::now();
  child.signal(SIGINT);
  CHECK(child.wait(300.0) == 130);
  const double stopped = seconds_since(sent);
  INFO("the whole write took " << whole << " s, the interrupted one " << stopped << " s");
  CHECK(stopped < 0.5 * whole);
  CHECK(read_text(dir / "err") == "walk: interrupted; no output written\n");
  fs::remove(dir / "err");
  CHECK(fs::is_empty(dir.path()));
}

TEST_CASE("Standard output lost (a full device) ends in one line and exit 1", "[app][write-error]") {
  const ScratchDir dir;
  const std::string scan = (dir / "scan.h5").string();
  REQUIRE(run(kScanGrid + kTiny + " -o " + scan).exit_code == 0);
  std::vector<std::pair<std::string, std::string>> apps{
      {kFind + " --energy 839 --alpha 1.068 --json", "find_fixed_points"},
      {kFind + " " + scan + " -o " + (dir / "fixed_points.h5").string(), "find_fixed_points"},
      {kWalk + kStable + " --steps 3", "walk"},
      {kScanGrid + kTiny + " --overwrite -o " + (dir / "again.h5").string(), "scan_grid"},
      {kCompareScans + " " + scan + " " + scan, "compare_scans"},
  };
#ifdef SLIPWALK_STEP_SIZE_STUDY
  apps.emplace_back(std::string(SLIPWALK_STEP_SIZE_STUDY) + " --strides 1", "step_size_study");
#endif
  for (const auto& [command, program] : apps) {
    const Run r = run("(" + command + " >/dev/full)");
    INFO(command << " -> exit " << r.exit_code << ", stderr: " << r.err);
    CHECK(r.exit_code == 1);
    CHECK(r.err == program + ": error: cannot write standard output: No space left on device\n");
  }
}

TEST_CASE("A scan file that disagrees with itself is refused by find_fixed_points and compare_scans",
          "[app][bad-input][files]") {
  const ScratchDir dir;
  const std::string scan = (dir / "scan.h5").string();
  const std::string edited = (dir / "edited.h5").string();
  REQUIRE(run(kScanGrid + kTiny + " -o " + scan).exit_code == 0);
  const auto edit = [&](auto change) {
    write_text(edited, read_text(scan));
    const hid_t file = H5Fopen(edited.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    REQUIRE(file >= 0);
    change(file);
    H5Fclose(file);
  };
  // The configuration moved to another energy range: gaits would be reported at its energies.
  edit([&](hid_t file) {
    std::string configuration = slipwalk::h5::Reader(scan).string_attribute("configuration");
    const std::size_t at = configuration.find("min = 810");
    REQUIRE(at != std::string::npos);
    configuration.replace(at, 9, "min = 830");
    slipwalk::h5::write_attribute(file, "configuration", configuration);
  });
  const std::string says = edited +
                           ": its configuration attribute disagrees with coordinate energy at index 0 "
                           "(810 in the file, 830 configured)";
  const std::string found = " -o " + (dir / "fixed_points.h5").string();
  check_refused(kFind + " " + edited + found, "find_fixed_points", says);
  check_refused(kCompareScans + " " + scan + " " + edited, "compare_scans", says);
  // A survival count beyond the survival test's steps.
  edit([&](hid_t file) {
    const hid_t ds = H5Dopen2(file, "steps_survived", H5P_DEFAULT);
    std::vector<std::int8_t> values(36, -1);
    values[20] = 127;
    H5Dwrite(ds, H5T_NATIVE_INT8, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data());
    H5Dclose(ds);
  });
  check_refused(kCompareScans + " " + scan + " " + edited, "compare_scans",
                edited + ": configuration 20 has steps_survived 127, outside -1 to the survival test's 10");
  check_refused(kFind + " " + edited + found, "find_fixed_points", "configuration 20 has steps_survived 127");
  CHECK(!fs::exists(dir / "fixed_points.h5"));
}
