#pragma once
// libgomp's threads spin while they wait for work unless OMP_WAIT_POLICY says passive, and
// on a machine shared with other jobs the spinning takes the cores the work needs (a
// 40,000-sphere step: 58 s on 2 spinning threads, 14 s passive; bench/RESULTS.md). libgomp
// reads the variable when it loads, before main, so a program started without it sets it
// and runs itself again. Results do not depend on the policy (only on the thread count's
// absence from every sum).
#include <unistd.h>

#include <cstdlib>
#include <string>

namespace gcm::apps {

/// Called first in main: without OMP_WAIT_POLICY in the environment, sets it to passive
/// and re-executes the program (/proc/self/exe, same arguments); a policy the user set
/// stands. When the re-execution fails the program goes on with libgomp's default.
inline void use_passive_wait_policy(char** argv) {
  if (std::getenv("OMP_WAIT_POLICY") != nullptr) return;
  if (setenv("OMP_WAIT_POLICY", "passive", 0) != 0) return;
  execv("/proc/self/exe", argv);
}

/// The policy in force, for --version: the variable's value, or libgomp's default.
inline std::string wait_policy() {
  const char* policy = std::getenv("OMP_WAIT_POLICY");
  return policy != nullptr ? policy : "libgomp default (spinning)";
}

}  // namespace gcm::apps
