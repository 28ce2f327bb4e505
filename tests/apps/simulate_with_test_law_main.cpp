// gcm-simulate with the test-only law "linear_spring" registered: the same simulate_main.
#include "gcm/solver/contact_law.hpp"
#include "gcm_simulate/simulate_main.hpp"
#include "linear_spring_law.hpp"

int main(int argc, char** argv) {
  gcm::solver::register_contact_law({"linear_spring", &gcm::testing::LinearSpringLaw::make});
  return gcm::apps::simulate_main(argc, argv);
}
