// The plain progress line of a campaign in a log (stderr not a terminal).
#include <algorithm>
#include <catch2/catch.hpp>
#include <cstdio>
#include <string>
#include <thread>

#include "progress.hpp"

using Catch::Matchers::Contains;
using Catch::Matchers::StartsWith;
using pipelines::Progress;

namespace {

std::string contents(std::FILE* f) {
  std::fflush(f);
  std::rewind(f);
  std::string s;
  char buf[256];
  std::size_t n = 0;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) s.append(buf, n);
  return s;
}

}  // namespace

TEST_CASE("in a log, progress is plain lines at the interval and a final line", "[campaign][progress]") {
  std::FILE* f = std::tmpfile();
  REQUIRE(f);
  {
    // A 10 ms interval stands in for the 5 s of a real log.
    Progress p(10, false, f, 0.01);
    p.set_initial(2);
    p.update(3);  // before the interval: nothing
    std::this_thread::sleep_for(std::chrono::milliseconds(30));
    p.update(5);
    p.finish();
  }
  const std::string log = contents(f);
  std::fclose(f);
  INFO(log);
  CHECK_THAT(log, StartsWith("twmock: 5/10 tasks, "));
  CHECK_THAT(log, Contains(" tasks/s, ETA "));
  CHECK_THAT(log, Contains("\ntwmock: 10/10 tasks done in "));
  // Two lines, no carriage returns or terminal escapes.
  CHECK(std::count(log.begin(), log.end(), '\n') == 2);
  CHECK(log.find('\r') == std::string::npos);
  CHECK(log.find('\033') == std::string::npos);
}

TEST_CASE("quiet progress prints nothing", "[campaign][progress]") {
  std::FILE* f = std::tmpfile();
  REQUIRE(f);
  {
    Progress p(4, true, f, 0.0);
    p.update(1);
    p.update(2);
    p.finish();
  }
  CHECK(contents(f).empty());
  std::fclose(f);
}
