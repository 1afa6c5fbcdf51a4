// What the apps are given before any work: experiment files that are not files, too large or
// nested too deeply for the TOML parser; output paths that cannot work or name an input; and
// names quoted in messages without flooding them.
#include <catch2/catch.hpp>

#include <sys/stat.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>

#include <filesystem>
#include <string>

#include <slipwalk/io/config.hpp>
#include <slipwalk/io/error.hpp>
#include <slipwalk/io/output_file.hpp>
#include "../apps/process.hpp"

using namespace slipwalk;
using namespace slipwalk::testing;

namespace {

template <class F>
std::string error_of(F f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

std::string nested(const std::string& open, const std::string& step, int levels, const std::string& close) {
  std::string text = open;
  for (int i = 0; i < levels; ++i) text += step;
  return text + close;
}

} // namespace

TEST_CASE("Experiment files nested too deeply are refused before the TOML parser sees them",
          "[config][bad-input]") {
  const auto parse = [](const std::string& text) {
    return error_of([&] { parse_scan_config(text, "t.toml"); });
  };
  CHECK_THAT(parse(nested("[a", ".a", 50000, "]\n")), Catch::StartsWith("t.toml:1: nested too deeply"));
  CHECK_THAT(parse("dt = 1e-3\n" + nested("a", ".a", 50000, " = 1\n")),
             Catch::StartsWith("t.toml:2: nested too deeply"));
  CHECK_THAT(parse(nested("x = ", "[", 50000, "\n")), Catch::StartsWith("t.toml:1: nested too deeply"));
  CHECK_THAT(parse(nested("x = ", "{a=", 50000, "\n")), Catch::StartsWith("t.toml:1: nested too deeply"));
  CHECK_THAT(parse("[model]\n" + nested("[0", ".0", 40, "]\n")),
             Catch::StartsWith("t.toml:2: nested too deeply"));
  // Dots in strings, comments and numbers are no nesting, and an ordinary file passes.
  const std::string dotted = parse("rules = \"" + nested("", "a.", 100, "") + "\"");
  CHECK_THAT(dotted, Catch::StartsWith("t.toml:1: unknown rule set 'a.a.a."));
  CHECK_THAT(dotted, Catch::Contains("... (200 characters)"));
  CHECK(parse("# " + nested("", "[a.", 100, "") + "\ndt = 0.5e-3 # ...\n") == "");
  CHECK(parse("rules = '''\n" + nested("", "{[.", 100, "") + "'''\n").find("nested") == std::string::npos);
  CHECK(parse(to_toml(ScanSpec{})) == "");
  CHECK_THAT(parse(std::string((1 << 20) + 1, '#')), Catch::Contains("too long (1048577 bytes"));
}

TEST_CASE("An experiment file must be a regular file of a bounded size", "[config][bad-input]") {
  const ScratchDir dir;
  const auto read = [](const std::string& path) { return error_of([&] { read_scan_config(path); }); };
  CHECK_THAT(read(dir.path().string()), Catch::EndsWith("is a directory"));
  CHECK_THAT(read("/dev/zero"), Catch::EndsWith("is not a regular file"));
  const std::string fifo = (dir / "fifo").string();
  REQUIRE(mkfifo(fifo.c_str(), 0600) == 0);
  CHECK_THAT(read(fifo), Catch::EndsWith("is not a regular file")); // without waiting for a writer
  CHECK_THAT(read((dir / "missing.toml").string()),
             Catch::Contains("cannot be read: No such file or directory"));
  write_text(dir / "big.toml", std::string(3 << 20, '#'));
  CHECK_THAT(read((dir / "big.toml").string()), Catch::Contains("too long"));
  write_text(dir / "ok.toml", "dt = 5e-4\n");
  CHECK(read_scan_config((dir / "ok.toml").string()).dt == 5e-4);
}

TEST_CASE("An output is refused at the start where it cannot work", "[output][bad-input]") {
  namespace fs = std::filesystem;
  const ScratchDir dir;
  const auto check = [](const std::string& path, bool overwrite,
                        const std::vector<std::string>& inputs = {}) {
    return error_of([&] { check_output_path(path, overwrite, inputs); });
  };
  const std::string input = (dir / "in.h5").string();
  write_text(input, "input");
  CHECK(check((dir / "new.h5").string(), false).empty());
  CHECK(fs::is_regular_file(input));
  CHECK_THAT(check(input, false), Catch::Contains("exists; pass --overwrite"));
  CHECK(check(input, true).empty());
  // The input by another name: a path through "..", a hard link, a symbolic link.
  CHECK_THAT(check((dir / "." / "in.h5").string(), true, {input}), Catch::Contains("is the input"));
  fs::create_hard_link(input, dir / "hard.h5");
  CHECK_THAT(check((dir / "hard.h5").string(), true, {input}), Catch::Contains("is the input"));
  fs::create_symlink(input, dir / "soft.h5");
  CHECK_THAT(check((dir / "soft.h5").string(), true, {input}), Catch::Contains("is the input"));
  CHECK(check((dir / "soft.h5").string(), true, {(dir / "new.h5").string()}).empty());
  fs::create_symlink(dir / "nowhere.h5", dir / "dangling.h5");
  CHECK_THAT(check((dir / "dangling.h5").string(), true), Catch::Contains("is a symbolic link to"));
  CHECK_THAT(check((dir / "dangling.h5").string(), true), Catch::EndsWith("which does not exist"));
  CHECK_THAT(check("/dev/null", true), Catch::EndsWith("is not a regular file"));
  CHECK_THAT(check(dir.path().string(), true), Catch::EndsWith("is a directory"));
  CHECK_THAT(check((dir / std::string(250, 'x')).string(), false), Catch::Contains("is too long"));
  CHECK_THAT(check("/proc/slipwalk.h5", false), Catch::Contains("cannot create files beside output"));
  CHECK_THAT(check((dir / "no/such/dir/out.h5").string(), false), Catch::Contains("does not exist"));
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir.path()))
    files += e.path().filename().string().find(".partial-") != std::string::npos;
  CHECK(files == 0); // the probes leave nothing
}

TEST_CASE("Overwriting a symbolic link (--overwrite) replaces the file it points to, and the link stays",
          "[output]") {
  namespace fs = std::filesystem;
  const ScratchDir dir;
  write_text(dir / "target.h5", "old");
  fs::create_symlink(dir / "target.h5", dir / "link.h5");
  const std::string link = (dir / "link.h5").string();
  check_output_path(link, true);
  {
    PendingOutput pending(link, true);
    write_text(pending.temporary(), "new");
    pending.commit();
  }
  CHECK(fs::is_symlink(link));
  CHECK(read_text(dir / "target.h5") == "new");
}

TEST_CASE("The temporaries of dead processes are removed, a live one's kept", "[output]") {
  const ScratchDir dir;
  const pid_t child = fork();
  if (child == 0) _exit(0);
  int status = 0;
  REQUIRE(waitpid(child, &status, 0) == child); // its pid now names no process
  const std::string output = (dir / "out.h5").string();
  const std::string stale = output + ".partial-" + std::to_string(child);
  const std::string live = output + ".partial-1"; // init
  const std::string other = (dir / ("other.h5.partial-" + std::to_string(child))).string();
  for (const std::string& p : {stale, live, other}) write_text(p, "partial");
  check_output_path(output, false);
  CHECK(!std::filesystem::exists(stale));
  CHECK(std::filesystem::exists(live));
  CHECK(std::filesystem::exists(other)); // another output's
}

TEST_CASE("A second interrupt ends the process at once and removes the pending temporary",
          "[output][signal]") {
  const ScratchDir dir;
  const std::string output = (dir / "out.h5").string();
  const std::string err = (dir / "err").string();
  const pid_t child = fork();
  if (child == 0) {
    std::freopen(err.c_str(), "w", stderr);
    install_interrupt_handler();
    PendingOutput pending(output, false);
    write_text(pending.temporary(), "half a file");
    raise(SIGINT); // the first: noted, for the work to stop at its next check
    if (!interrupted()) _exit(1);
    raise(SIGINT); // the second: no waiting for that check
    _exit(2);
  }
  int status = 0;
  REQUIRE(waitpid(child, &status, 0) == child);
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 128 + SIGINT);
  CHECK(read_text(err) == "interrupted again: stopping now\n");
  std::filesystem::remove(err);
  CHECK(std::filesystem::is_empty(dir.path()));
}

TEST_CASE("Names in messages are cut and kept on one line", "[error]") {
  CHECK(quote("seed") == "'seed'");
  CHECK(quote("a\nb\033[2J") == "'a?b?[2J'");
  CHECK(quote(std::string(1000000, 'x'), 5) == "'xxxxx'... (1000000 characters)");
  CHECK(excerpt(std::string(600, 'y')).size() < 540);
}
