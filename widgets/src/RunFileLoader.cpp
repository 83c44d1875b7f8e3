#include "mtp/widgets/RunFileLoader.h"

#include <QMetaObject>
#include <algorithm>
#include <cmath>
#include <cstdint>

#include "mtp/io/RunFileReader.h"
#include "mtp/widgets/WorkbenchErrc.h"

namespace mtp {

RunFileLoader::RunFileLoader(QObject* parent) : QObject(parent), done_(std::make_shared<std::atomic<bool>>(true)) {}

RunFileLoader::~RunFileLoader() {
  if (worker_.joinable()) worker_.join();
}

Result<RecordedRun> RunFileLoader::read(const QString& file) {
  auto reader = RunFileReader::open(file.toStdString());
  if (!reader) return reader.error();
  // Streamed one tick at a time (RunFileReader::forEachTick): the memory kept is the decimated
  // samples, whatever the run's length.
  const RunFileSummary& s = reader.value().summary();
  RecordedRun run;
  run.file = file;
  run.pathName = s.path_name;
  run.kind = s.kind;
  run.status = toString(s.status);
  run.samples.reserve(static_cast<std::size_t>(std::max<std::int64_t>(s.samples, 0) / 10 + 2));
  double t0 = 0, next = 0;
  TickRecord last;
  bool lastTaken = false;
  auto take = [&run, &t0](const TickRecord& r) {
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
  };
  const Status streamed = reader.value().forEachTick([&](const TickRecord& r) {
    if (run.ticks++ == 0) {
      t0 = next = r.t_s;
      run.truth = std::isfinite(r.x.true_um) && std::isfinite(r.y.true_um);
    }
    last = r;
    lastTaken = r.t_s >= next;
    if (lastTaken) {
      next = r.t_s + RecordedRun::kStepS * (1 - 1e-9);
      take(r);
    }
    return true;
  });
  if (!streamed) return streamed.error();
  if (run.ticks == 0)
    return Error{WorkbenchErrc::RunFileEmpty, "run file " + file.toStdString() + " has no control ticks to plot"};
  if (!lastTaken) take(last);  // the run's end
  run.durationS = last.t_s - t0;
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
