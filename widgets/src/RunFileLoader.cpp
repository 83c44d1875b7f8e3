#include "mtp/widgets/RunFileLoader.h"

#include <QMetaObject>
#include <cmath>

#include "mtp/io/RunFileReader.h"

namespace mtp {

RunFileLoader::RunFileLoader(QObject* parent) : QObject(parent), done_(std::make_shared<std::atomic<bool>>(true)) {}

RunFileLoader::~RunFileLoader() {
  if (worker_.joinable()) worker_.join();
}

Result<RecordedRun> RunFileLoader::read(const QString& file) {
  auto reader = RunFileReader::open(file.toStdString());
  if (!reader) return reader.error();
  auto ticks = reader.value().ticks();
  if (!ticks) return ticks.error();
  const std::vector<TickRecord>& t = ticks.value();
  if (t.empty()) return Error{"run_file_empty", "run file " + file.toStdString() + " has no control ticks to plot"};
  const RunFileSummary& s = reader.value().summary();
  RecordedRun run;
  run.file = file;
  run.pathName = s.path_name;
  run.kind = s.kind;
  run.status = toString(s.status);
  run.truth = std::isfinite(t.front().x.true_um) && std::isfinite(t.front().y.true_um);
  run.ticks = t.size();
  run.durationS = t.back().t_s - t.front().t_s;
  run.samples.reserve(static_cast<std::size_t>(run.durationS / RecordedRun::kStepS) + 2);
  const double t0 = t.front().t_s;
  double next = t0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    const TickRecord& r = t[i];
    if (r.t_s < next && i + 1 < t.size()) continue;  // every kStepS, and the last tick (the run's end)
    next = r.t_s + RecordedRun::kStepS * (1 - 1e-9);
    RecordedRun::Sample p;
    p.tS = r.t_s - t0;
    p.xUm = run.truth ? r.x.true_um : r.x.encoder_um;
    p.yUm = run.truth ? r.y.true_um : r.y.encoder_um;
    p.desiredXUm = r.x.desired_um;
    p.desiredYUm = r.y.desired_um;
    p.correctionXUm = r.x.correction_um;
    p.correctionYUm = r.y.correction_um;
    p.predictorErrorXUm = r.x.predictor_error_um;
    p.predictorErrorYUm = r.y.predictor_error_um;
    p.voltageX = r.x.voltage_v;
    p.voltageY = r.y.voltage_v;
    run.samples.push_back(p);
  }
  return run;
}

void RunFileLoader::load(const QString& file) {
  if (busy()) {  // one read at a time; the GUI never waits for one
    emit failed(file, tr("still reading the previous run file: open it again in a moment"));
    return;
  }
  if (worker_.joinable()) worker_.join();  // finished: returns at once
  const unsigned generation = ++generation_;
  done_ = std::make_shared<std::atomic<bool>>(false);
  worker_ = std::thread([this, file, generation, done = done_] {
    Result<RecordedRun> r = read(file);
    QMetaObject::invokeMethod(
        this,
        [this, file, generation, r = std::move(r)] {
          if (generation != generation_) return;
          if (r)
            emit loaded(r.value());
          else
            emit failed(file, QString::fromStdString(r.error().message));
        },
        Qt::QueuedConnection);
    *done = true;
  });
}

}  // namespace mtp
