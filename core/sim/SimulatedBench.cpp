#include "mtp/sim/SimulatedBench.h"

namespace mtp {

SimulatedBench::SimulatedBench(const Setup& setup, const SimulationTruth& truth, bool realTime)
    : setup_(setup), truth_(truth) {
  stage_ = std::make_unique<SimulatedStage>(truth_);
  lcd_ = std::make_unique<SimulatedLcd>(setup_.target);
  CameraModel cam = setup_.camera;
  cam.invMagnification = trueInvMagnification();
  LcdGeometry lcd = setup_.lcd;
  lcd.pitchVUm = truePitchVUm();
  camera_ = std::make_unique<SimulatedCamera>(cam, lcd, setup_.target.pattern, truth_, *stage_, *lcd_);
  clock_ = std::make_unique<SimulatedClock>(*stage_, realTime);
  sensor_ = std::make_unique<ModelSensor>(setup_.lcd, setup_.target.pattern, centrePlacement(), *stage_, *lcd_);
}

Bench SimulatedBench::bench() { return Bench{stage_.get(), camera_.get(), lcd_.get(), clock_.get()}; }

void SimulatedBench::startAt(std::int64_t t0Ns) { stage_->startAt(t0Ns); }

TargetPlacement SimulatedBench::centrePlacement() const {
  TargetPlacement p;
  p.stripeIndex = 3 * (setup_.lcd.columns / 2) + 1;
  p.rowIndex = setup_.lcd.rows / 2;
  return p;
}

double SimulatedBench::trueInvMagnification() const {
  return truth_.invMagnification > 0 ? truth_.invMagnification : setup_.camera.invMagnification;
}

double SimulatedBench::truePitchVUm() const { return truth_.pitchVUm > 0 ? truth_.pitchVUm : setup_.lcd.pitchVUm; }

}  // namespace mtp
