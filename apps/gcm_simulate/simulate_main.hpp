#pragma once
// The whole of gcm-simulate behind its main, so that a program that registers a contact
// law of its own first (solver::register_contact_law; tests/apps/) runs the same code.

namespace gcm::apps {

/// Parses the command line, runs or resumes the simulation and returns the exit status
/// (docs/design.md §4). Installs the SIGINT/SIGTERM handlers and may re-execute the
/// program once for the OpenMP wait policy (wait_policy.hpp).
int simulate_main(int argc, char** argv);

}  // namespace gcm::apps
