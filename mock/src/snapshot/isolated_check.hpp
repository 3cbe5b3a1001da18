// A check run in a child process, for libraries that can crash on a file no
// check of ours can vet first (mock/src/snapshot/isolated_check.cpp).
#pragma once

#include <functional>
#include <optional>
#include <string>

namespace mock::detail {

// Runs `check` in a forked child and waits for it. Returns nothing when the
// child finished, by returning or by throwing twcore::Error (the caller then
// runs the same code in process and gets the same result or the same clean
// error); otherwise how the child died ("killed by signal 11", "exit 1"). If
// the process cannot fork, `check` is not run and nothing is returned.
std::optional<std::string> run_isolated(const std::function<void()>& check);

}  // namespace mock::detail
