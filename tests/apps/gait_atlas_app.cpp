// gait_atlas as a user runs it: the families at 839 J, alpha 1.15 as JSON, a small region to a file
// with the groups xarray opens, and bad input refused in one line with a non-zero exit and no
// file touched.
#include <catch2/catch.hpp>

#include <filesystem>
#include <string>
#include <utility>

#include "h5.hpp"
#include "process.hpp"

using namespace slipwalk;
using namespace slipwalk::testing;

namespace {

const std::string kGaitAtlas = SLIPWALK_GAIT_ATLAS;

int count(const std::string& text, const std::string& what) {
  int n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

} // namespace

TEST_CASE("gait_atlas families as JSON: the families at 839 J, alpha 1.15", "[app][gait_atlas]") {
  const Run r = run(kGaitAtlas + " --energy 839 --alpha 1.15 --vary alpha --json -q");
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  CHECK(r.err.empty());
  CHECK(r.out.rfind("{\"branches\": [", 0) == 0);
  CHECK(r.out.find("\"bifurcations\": [") != std::string::npos);
  // The symmetric family through the gait, its flip with the period-two family born there, and
  // its Neimark-Sacker point (tests/numeric/continuation.cpp checks where they lie).
  CHECK(count(r.out, "\"kind\": \"symmetric\"") == 1);
  CHECK(count(r.out, "\"kind\": \"period_two\"") == 1);
  CHECK(count(r.out, "\"kind\": \"flip\"") >= 1);
  CHECK(count(r.out, "\"kind\": \"neimark_sacker\"") >= 1);
  CHECK(r.out.find("\"reason\"") != std::string::npos);
}

TEST_CASE("gait_atlas --region writes a file with branches, bifurcations and curves", "[app][gait_atlas]") {
  const ScratchDir dir;
  const std::string out = (dir / "atlas.h5").string();
  const Run r = run(kGaitAtlas +
                    " --region alpha,energy --range alpha=1.10,1.125 --range energy=836,840 --lines 2"
                    " --seed-points 1 -q -o " +
                    out);
  INFO(r.out << r.err);
  REQUIRE(r.exit_code == 0);
  const h5::Reader file(out);
  CHECK(file.string_attribute("program") == "gait_atlas");
  CHECK(file.string_attribute("mode") == "region");
  CHECK(file.string_attribute("command_line").find("--region alpha,energy") != std::string::npos);
  for (const char* group : {"branches", "bifurcations", "curves"}) CHECK(file.has(group));
  CHECK(file.shape("branches/y")[0] > 0);
  // Which end an end's curve follows, and the curve at whose end a curve goes on.
  for (const char* name : {"curves/curve_end", "curves/curve_continues"}) CHECK(file.has(name));
  CHECK(r.out.find("wrote " + out) != std::string::npos);
}

TEST_CASE("gait_atlas refuses bad input in one line and touches no file", "[app][gait_atlas][bad-input]") {
  const ScratchDir dir;
  const std::string sentinel = (dir / "existing.h5").string();
  write_text(sentinel, "precious");
  const struct {
    std::string args;
    std::string says;
  } cases[] = {
      {" --energy 839 --alpha 1.15 --vary speed", "unknown parameter 'speed'"},
      {" --region alpha,speed", "unknown parameter 'speed'"},
      {" --region alpha", "--region takes two parameter names"},
      {" --region alpha,alpha", "the region needs two different parameters"},
      {" --energy 839 --alpha 1.15 --range alpha=1.3,1.1", "the range of alpha is empty or inverted"},
      {" --region alpha,energy --range energy=840,800", "the range of energy is empty or inverted"},
      {" --energy 839 --alpha 1.15 --range alpha=1.1", "--range takes NAME=MIN,MAX"},
      {" --energy 839 --alpha 1.15 --start 0.80,0.4", "is not near a fixed point"},
      {" --energy 839 --alpha 1.15 --start 0.9", "--start takes Y,VY"},
      {" --energy 700 --alpha 1.15", "below the potential energy"},
      {" --energy 839 --alpha 1.15 --rules fancy", "unknown rule set 'fancy'"},
      {" --energy 839 --alpha 1.15 --rules flight",
       "gait_atlas does not follow gaits under the flight rules"},
      {" --energy 839 --alpha 1.15 --bogus 3", "--bogus"},
      // Every numeric setting within its registry row's range, as in every other app: a difference
      // step of 1e-17 made rounding noise of the Jacobian (30 s and garbage), 10^5 threads crashed
      // libgomp, and 10^9 lines ended in bad_alloc.
      {" --energy 839 --alpha 1.15 --jacobian differences --difference-step 1e-17",
       "difference step 1e-17 is below"},
      {" --energy 839 --alpha 1.15 --difference-step 0.1", "difference step must lie in"},
      {" --energy 839 --alpha 1.15 --threads 100000",
       "threads must be at least 1 and at most 1024, got 100000"},
      {" --energy 839 --alpha 1.15 --threads 0", "threads must be at least 1 and at most 1024, got 0"},
      {" --region alpha,energy --lines 1000000000",
       "lines must be at least 1 and at most 1000, got 1000000000"},
      {" --region alpha,energy --seed-points 0", "seed_points must be at least 1 and at most 1000, got 0"},
      {" --energy 839 --alpha 1.15 --map-dt 1", "map dt must lie in [1e-06, 0.01] s, got 1"},
      {" --energy 839 --alpha 1.15 --stiffness -5", "stiffness must be positive and finite"},
  };
  for (const auto& c : cases) {
    const Run r = run(kGaitAtlas + c.args + " --overwrite -o " + sentinel);
    INFO("gait_atlas" << c.args << " -> exit " << r.exit_code << ", stderr: " << r.err);
    CHECK(r.exit_code != 0);
    CHECK(lines(r.err) == 1);
    CHECK(r.err.rfind("gait_atlas: error: ", 0) == 0);
    CHECK(r.err.find(c.says) != std::string::npos);
    CHECK(r.out.empty());
    CHECK(read_text(sentinel) == "precious");
  }
  SECTION("an experiment file that is no file, or nests too deeply for the TOML parser") {
    // The scan's reader refused these already; the atlas's crashed on the second (toml++
    // recursing once a dotted key's part) and read a directory as an empty experiment.
    const std::string deep = (dir / "deep.toml").string();
    std::string key = "a";
    for (int i = 0; i < 60000; ++i) key += ".a";
    write_text(deep, key + " = 1\n");
    const std::string big = (dir / "big.toml").string();
    write_text(big, "mode = \"region\"\nlines = 100000\n");
    for (const auto& [config, says] :
         {std::pair{deep, std::string("nested too deeply")},
          std::pair{big, std::string("lines must be at least 1 and at most 1000")},
          std::pair{dir.path().string(), std::string("is a directory")}}) {
      const Run r =
          run(kGaitAtlas + " --config " + config + " --energy 839 --alpha 1.15 --overwrite -o " + sentinel);
      INFO("--config " << config << " -> exit " << r.exit_code << ", stderr: " << r.err);
      CHECK(r.exit_code == 1);
      CHECK(lines(r.err) == 1);
      CHECK(r.err.find(says) != std::string::npos);
      CHECK(read_text(sentinel) == "precious");
    }
  }
  SECTION("an existing output without --overwrite") {
    const Run r = run(kGaitAtlas + " --energy 839 --alpha 1.15 -o " + sentinel);
    CHECK(r.exit_code != 0);
    CHECK(lines(r.err) == 1);
    CHECK(r.err.find("exists; pass --overwrite") != std::string::npos);
    CHECK(read_text(sentinel) == "precious");
  }
}

TEST_CASE("gait_atlas refuses an output that is its experiment file, by any name",
          "[app][gait_atlas][bad-input][output]") {
  const ScratchDir dir;
  const std::string config = (dir / "self.toml").string();
  const std::string text = "# the experiment\n";
  write_text(config, text);
  std::filesystem::create_symlink(config, dir / "link.toml");
  std::filesystem::create_hard_link(config, dir / "hard.toml");
  for (const std::string& output : {config, (dir / "link.toml").string(), (dir / "hard.toml").string()}) {
    const Run r =
        run(kGaitAtlas + " --config " + config + " --energy 839 --alpha 1.15 -q --overwrite -o " + output);
    INFO("-o " << output << " -> exit " << r.exit_code << ", stderr: " << r.err);
    CHECK(r.exit_code == 1);
    CHECK(lines(r.err) == 1);
    CHECK(r.err ==
          "gait_atlas: error: output " + output + " is the input " + config + "; choose another output\n");
    CHECK(read_text(config) == text);
  }
  const Run r = run(kGaitAtlas + " --energy 839 --alpha 1.15 -q --overwrite -o /dev/null");
  CHECK(r.exit_code == 1);
  CHECK(r.err == "gait_atlas: error: output /dev/null is not a regular file\n");
}

TEST_CASE("gait_atlas with its standard output lost exits 1 in one line", "[app][gait_atlas][write-error]") {
  const Run r = run("(" + kGaitAtlas + " --energy 839 --alpha 1.15 -q --json >/dev/full)");
  CHECK(r.exit_code == 1);
  CHECK(r.err == "gait_atlas: error: cannot write standard output: No space left on device\n");
}
