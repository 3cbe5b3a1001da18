// The child-process check that guards libhdf5's metadata pass
// (mock/src/snapshot/isolated_check.hpp): a library that dies in the child is
// reported, one that returns or throws a clean error is not.
#include <unistd.h>

#include <catch2/catch.hpp>
#include <csignal>
#include <stdexcept>

#include "snapshot/isolated_check.hpp"
#include "twcore/error.hpp"

using mock::detail::run_isolated;

TEST_CASE("run_isolated: a check that returns or throws twcore::Error passes", "[snapshot]") {
  int in_parent = 0;
  CHECK_FALSE(run_isolated([&] { in_parent = 1; }).has_value());
  CHECK(in_parent == 0);  // the check ran in the child, not here
  CHECK_FALSE(run_isolated([] { throw twcore::InputError("clean"); }).has_value());
}

TEST_CASE("run_isolated: a check that crashes, aborts or exits is reported", "[snapshot]") {
  const auto segv = run_isolated([] { std::raise(SIGSEGV); });
  REQUIRE(segv.has_value());
  CHECK(segv->find("signal 11") != std::string::npos);
  const auto abrt = run_isolated([] { std::raise(SIGABRT); });
  REQUIRE(abrt.has_value());
  CHECK(abrt->find("signal 6") != std::string::npos);
  // A sanitizer reports a bug with exit code 1.
  CHECK(run_isolated([] { _exit(1); }).value_or("") == "exit 1");
  CHECK(run_isolated([] { throw std::runtime_error("not ours"); }).value_or("") == "exit 1");
}

TEST_CASE("run_isolated: a signal meant for the whole job is not the library's failure", "[snapshot]") {
  CHECK_FALSE(run_isolated([] { std::raise(SIGTERM); }).has_value());
}
