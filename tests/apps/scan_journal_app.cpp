// scan_grid's journal against what else may write it: a second run on the output of a running
// one, records whose checksums hold but whose values no run makes (forged, duplicated, filed
// under another chunk's index), and a resume whose tolerance differs in its seventh digit.
#include <catch2/catch.hpp>

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <functional>
#include <limits>
#include <string>
#include <thread>
#include <vector>

#include <slipwalk/io/config.hpp>
#include <slipwalk/io/error.hpp>
#include <slipwalk/io/integrators.hpp>
#include <slipwalk/io/scan_file.hpp>
#include <slipwalk/io/scan_journal.hpp>
#include "../regression/same_results.hpp"
#include "process.hpp"

using namespace slipwalk;
using namespace slipwalk::testing;
namespace fs = std::filesystem;

namespace {

const std::string kScanGrid = SLIPWALK_SCAN_GRID;

/// The names in `dir`, to see that a refused run leaves no file of its own behind.
std::vector<std::string> names_in(const fs::path& dir) {
  std::vector<std::string> names;
  for (const fs::directory_entry& e : fs::directory_iterator(dir))
    names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

/// The grid of scan_grid's options `kTiny`: 36 configurations in chunks of 10.
ScanSpec tiny_spec() {
  ScanSpec spec;
  spec.grid.energy = {810.0, 840.0, 3};
  spec.grid.alpha = {1.05, 1.25, 4};
  spec.grid.y0_fraction = {0.0, 1.0, 3};
  return spec;
}
const std::string kTiny =
    " --energy-count 3 --energy-min 810 --energy-max 840 --alpha-count 4 --alpha-min 1.05 "
    "--alpha-max 1.25 --y0-count 3 --chunk-size 10 -q";

} // namespace

TEST_CASE(
    "A second run on the output of a running scan is refused naming its process, and the first "
    "run's file is its own",
    "[app][scan_grid][journal]") {
  const ScratchDir dir;
  const std::string out = (dir / "race.h5").string();
  const fs::path journal = out + ".partial";
  // 19200 configurations, some 1 to 2 s on one thread.
  const std::vector<std::string> args{kScanGrid, "--energy-count",
                                      "24",      "--alpha-count",
                                      "32",      "--y0-count",
                                      "25",      "--threads",
                                      "1",       "--chunk-size",
                                      "400",     "-q",
                                      "-o",      out};
  const pid_t first = fork();
  REQUIRE(first >= 0);
  if (first == 0) {
    std::vector<char*> argv;
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    const int null = open("/dev/null", O_WRONLY);
    dup2(null, STDOUT_FILENO);
    execv(argv[0], argv.data());
    _exit(127);
  }
  // Stopped once its journal is there, so that the second run meets it running whatever the
  // machine's speed.
  int status = 0;
  while (!is_scan_journal(journal.string()) && waitpid(first, &status, WNOHANG) == 0) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  REQUIRE(kill(first, SIGSTOP) == 0);
  std::string common;
  for (std::size_t i = 1; i + 2 < args.size(); ++i) common += " " + args[i];
  const std::string holder = "process " + std::to_string(first);
  for (const char* second : {" --overwrite --mass 81", " --resume", " --overwrite"}) {
    const Run r = run(kScanGrid + common + second + " -o " + out);
    INFO(second << " -> exit " << r.exit_code << ", stderr: " << r.err);
    CHECK(r.exit_code == 1);
    CHECK(lines(r.err) == 1);
    CHECK(r.err.find("is in use by another run (" + holder + ")") != std::string::npos);
  }
  CHECK(names_in(dir.path()) == std::vector<std::string>{"race.h5.partial"});
  REQUIRE(kill(first, SIGCONT) == 0);
  REQUIRE(waitpid(first, &status, 0) == first);
  REQUIRE(WIFEXITED(status));
  REQUIRE(WEXITSTATUS(status) == 0);
  CHECK(names_in(dir.path()) == std::vector<std::string>{"race.h5"});
  // The file holds the first run's scan, 80 kg, each configuration as the library computes it.
  const ScanFile f = read_scan_file(out);
  CHECK(f.run.spec.model.mass == 80.0);
  ScanResults direct(f.run.spec);
  run_scan(f.run.spec, 0, direct.size, direct);
  check_same_results(f.results, direct);
}

TEST_CASE(
    "Journal records whose checksums hold but whose values no run makes are refused, never "
    "counted",
    "[app][scan_grid][journal][bad-input]") {
  const ScratchDir dir;
  const std::string out = (dir / "out.h5").string();
  const fs::path journal = out + ".partial";
  const ScanSpec spec = tiny_spec();
  const Chunking chunks{spec.grid.size(), 10};
  REQUIRE(chunks.count() == 4);
  const std::string identity = scan_identity(spec, {}, 10);
  std::vector<ScanResults> computed;
  for (std::int64_t c = 0; c < chunks.count(); ++c) {
    computed.emplace_back(spec, chunks.begin(c), chunks.end(c) - chunks.begin(c));
    run_scan(spec, chunks.begin(c), chunks.end(c), computed.back());
  }
  // A configuration of chunk 1 that walks its strides and gets the survival test.
  const ScanResults& one = computed[1];
  const auto walked = std::find(one.status.begin(), one.status.end(), Status::ok);
  REQUIRE(walked != one.status.end());
  const std::size_t ok = std::size_t(walked - one.status.begin());

  // Each forgery: the chunks it writes (index, results), through the journal's own append, so
  // that every record's checksum holds; and what the refusal says.
  struct Forgery {
    const char* what;
    std::function<void(ScanJournal&)> write;
    const char* says;
  };
  const auto changed = [&](const std::function<void(ScanResults&)>& change) {
    return [&computed, change](ScanJournal& j) {
      j.append(0, computed[0]);
      ScanResults r = computed[1];
      change(r);
      j.append(1, r);
    };
  };
  const std::vector<Forgery> forgeries{
      {"127 touchdowns survived of 10", changed([&](ScanResults& r) { r.steps_survived[ok] = 127; }),
       "127 touchdowns survived of a test to 10"},
      {"a survival test below zero", changed([&](ScanResults& r) { r.steps_survived[ok] = -2; }),
       "touchdowns"},
      {"more strides than the scan's", changed([&](ScanResults& r) { r.strides_completed[ok] = 5; }),
       "5 strides of 2"},
      {"a status outside its enumeration",
       changed([&](ScanResults& r) { r.survival_status[ok] = static_cast<Status>(42); }), "enumeration"},
      {"a not finite VLO", changed([&](ScanResults& r) { r.y_vlo[ok * 3 + 2] = ScanResults::kNaN; }),
       "not finite"},
      {"an energy error of infinity",
       changed([&](ScanResults& r) { r.energy_error[ok] = std::numeric_limits<double>::infinity(); }),
       "energy error"},
      {"a chunk twice",
       [&](ScanJournal& j) {
         j.append(0, computed[0]);
         j.append(0, computed[0]);
       },
       "two records of chunk 0"},
      {"chunk 2's results filed as chunk 1's",
       [&](ScanJournal& j) {
         ScanResults r = computed[2];
         r.first = computed[1].first;
         j.append(1, r);
       },
       "a start other than its own"},
  };
  for (const Forgery& f : forgeries) {
    INFO(f.what);
    {
      ScanJournal j = ScanJournal::create(journal.string(), identity, spec, 10);
      f.write(j);
    }
    const std::string before = read_text(journal);
    CHECK_THROWS_WITH(ScanJournal::open(journal.string(), identity, spec, 10), Catch::Contains(f.says));
    const Run r = run(kScanGrid + kTiny + " --resume -o " + out);
    INFO("stderr: " << r.err);
    CHECK(r.exit_code == 1);
    CHECK(lines(r.err) == 1);
    CHECK(r.err.find(f.says) != std::string::npos);
    CHECK(r.err.find("--overwrite") != std::string::npos);
    // Neither a file nor a temporary of one, and the journal as it was.
    CHECK(names_in(dir.path()) == std::vector<std::string>{"out.h5.partial"});
    CHECK(read_text(journal) == before);
  }

  // The journal's own records, whole, resume to the scan; a record changed after the opening
  // (as another process would) is refused when it is read back for the file.
  {
    ScanJournal j = ScanJournal::create(journal.string(), identity, spec, 10);
    j.append(0, computed[0]);
    j.append(1, computed[1]);
  }
  ScanJournal reopened = ScanJournal::open(journal.string(), identity, spec, 10);
  CHECK(reopened.chunks_done() == 2);
  ScanResults back(spec, chunks.begin(1), chunks.end(1) - chunks.begin(1));
  reopened.read(1, back);
  check_same_results(back, computed[1]);
  {
    ScanJournal other = ScanJournal::create((dir / "other.partial").string(), identity, spec, 10);
    other.append(1, computed[2]);
  }
  // Chunk 1's record, rewritten in place with chunk 2's results under its index and checksum.
  const std::string text = read_text(journal);
  const std::string other = read_text(dir / "other.partial");
  const std::size_t second = text.rfind("SWCHUNK1");
  const std::size_t forged = other.rfind("SWCHUNK1");
  REQUIRE(text.size() - second == other.size() - forged);
  write_text(journal, text.substr(0, second) + other.substr(forged));
  CHECK_THROWS_WITH(reopened.read(1, back), Catch::Contains("a start other than its own"));
}

TEST_CASE("A chunk filed as another whose starts are the same is refused on resume",
          "[app][scan_grid][journal][bad-input]") {
  // Two energies, a chunk each: the chunks' starts (y0, vy0) are the same, so the record's own
  // checks pass a chunk filed under the other's index; its first configuration, recomputed,
  // tells them apart.
  const ScratchDir dir;
  const std::string out = (dir / "out.h5").string();
  const fs::path journal = out + ".partial";
  ScanSpec spec = tiny_spec();
  spec.grid.energy = {810.0, 840.0, 2};
  const Chunking chunks{spec.grid.size(), 12};
  REQUIRE(chunks.count() == 2);
  const std::string identity = scan_identity(spec, {}, 12);
  ScanResults low(spec, chunks.begin(0), 12);
  run_scan(spec, chunks.begin(0), chunks.end(0), low);
  {
    ScanJournal j = ScanJournal::create(journal.string(), identity, spec, 12);
    low.first = chunks.begin(1);
    j.append(1, low);
  }
  CHECK(ScanJournal::open(journal.string(), identity, spec, 12).chunks_done() == 1);
  const std::string before = read_text(journal);
  const Run r = run(kScanGrid +
                    " --energy-count 2 --energy-min 810 --energy-max 840 --alpha-count 4 --alpha-min 1.05 "
                    "--alpha-max 1.25 --y0-count 3 --chunk-size 12 -q --resume -o " +
                    out);
  INFO("stderr: " << r.err);
  CHECK(r.exit_code == 1);
  CHECK(lines(r.err) == 1);
  CHECK(r.err.find("the partial scan's chunk 1 does not hold its configurations'") != std::string::npos);
  CHECK(r.err.find("--overwrite") != std::string::npos);
  CHECK(names_in(dir.path()) == std::vector<std::string>{"out.h5.partial"});
  CHECK(read_text(journal) == before);
}

TEST_CASE("A CVODE scan resumed with a tolerance differing in its seventh digit is another scan",
          "[app][scan_grid][journal][cvode]") {
  Integrator cvode;
  cvode.name = "cvode";
  cvode.cvode.relative_tolerance = 1e-6;
  Integrator nearby = cvode;
  nearby.cvode.relative_tolerance = 1.000004e-6;
  const ScanSpec spec = tiny_spec();
  const std::string made = scan_identity(spec, cvode, 10);
  CHECK(made != scan_identity(spec, nearby, 10));
  CHECK(made.find("rtol 1e-06 ") != std::string::npos);
  CHECK(scan_identity(spec, nearby, 10).find("rtol 1.000004e-06 ") != std::string::npos);
  // Every number of the identity reads back as the double it was: a step one ulp from 1e-3.
  ScanSpec next = spec;
  next.dt = std::nextafter(1e-3, 1.0);
  CHECK(describe({}, next.dt) == "rk4 dt 0.0010000000000000002 s");
  CHECK(describe({}, spec.dt) == "rk4 dt 0.001 s");
  CHECK(scan_identity(next, {}, 10) != scan_identity(spec, {}, 10));
  if (!cvode_built()) return;
  const ScratchDir dir;
  const std::string out = (dir / "out.h5").string();
  const fs::path journal = out + ".partial";
  ScanJournal::create(journal.string(), made, spec, 10);
  const Run r = run(kScanGrid + kTiny + " --integrator cvode --rtol 1.000004e-6 --resume -o " + out);
  INFO(r.err);
  CHECK(r.exit_code == 1);
  CHECK(lines(r.err) == 1);
  CHECK(r.err.find("rtol 1e-06") != std::string::npos);
  CHECK(r.err.find("rtol 1.000004e-06") != std::string::npos);
  CHECK(!fs::exists(out));
  // The tolerance it was made with continues it.
  const Run same = run(kScanGrid + kTiny + " --integrator cvode --rtol 1e-6 --resume -o " + out);
  INFO(same.err);
  CHECK(same.exit_code == 0);
  CHECK(read_scan_file(out).run.integrator.cvode.relative_tolerance == 1e-6);
}
