// step_size_study as a user runs it: two markdown tables, and bad input refused in one line.
#include <catch2/catch.hpp>

#include "process.hpp"

using namespace slipwalk::testing;

namespace {
const std::string kStudy = SLIPWALK_STEP_SIZE_STUDY;
}

TEST_CASE("step_size_study smoke test: a table of seven steps for each example gait",
          "[app][step_size_study]") {
  const Run r = run(kStudy + " --strides 2");
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  CHECK(r.err.empty());
  CHECK(r.out.find("stable gait, E = 839 J") != std::string::npos);
  CHECK(r.out.find("unstable gait, E = 812 J") != std::string::npos);
  int rows = 0;
  for (std::size_t at = r.out.find("\n| 0."); at != std::string::npos; at = r.out.find("\n| 0.", at + 1))
    ++rows;
  CHECK(rows == 14);
}

TEST_CASE("step_size_study refuses bad input in one line", "[app][step_size_study][bad-input]") {
  for (const char* args : {"--rules fancy", "--rules flight", "--rtol -1", "--strides 0", "--bogus"}) {
    const Run r = run(kStudy + " " + args);
    INFO("step_size_study " << args << " -> exit " << r.exit_code << ", stderr: " << r.err);
    CHECK(r.exit_code != 0);
    CHECK(lines(r.err) == 1);
    CHECK(r.err.rfind("step_size_study: error: ", 0) == 0);
    CHECK(r.out.empty());
  }
}
