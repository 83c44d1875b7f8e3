#include "mtp/sim/SimulationTruth.h"

namespace mtp {

SimulationTruth SimulationTruth::forRuns(std::uint64_t seed, double controlPeriodS) {
  SimulationTruth t;
  t.friction = false;
  t.cameraThetaRad = 0.0;
  t.seed = seed;
  t.controlPeriodS = controlPeriodS;
  return t;
}

}  // namespace mtp
