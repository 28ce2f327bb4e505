// gcm-simulate --config FILE --out DIR [--resume] [--threads N] [--quiet] [--heartbeat S]
#include "simulate_main.hpp"

int main(int argc, char** argv) {
  return gcm::apps::simulate_main(argc, argv);
}
