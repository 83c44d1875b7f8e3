#include "mtp/widgets/CalibrationWorker.h"

#include <QMetaObject>
#include <QPointer>

#include "mtp/calib/CalibrationRunner.h"
#include "mtp/io/IoErrc.h"

namespace mtp {

CalibrationWorker::CalibrationWorker(QObject* parent) : QObject(parent) {}

CalibrationWorker::~CalibrationWorker() {
  alive_->store(false);
  if (thread_.joinable()) {
    thread_.request_stop();
    thread_.join();
  }
}

bool CalibrationWorker::startPreflight(CalibrationProcedure* procedure) {
  if (busy_ || !procedure) return false;
  if (thread_.joinable()) thread_.join();
  busy_ = true;
  pendingIsRun_ = false;
  QPointer<CalibrationWorker> self(this);
  auto alive = alive_;
  thread_ = std::jthread([this, self, alive, procedure](std::stop_token) {
    pendingChecks_ = procedure->preflight();
    if (!alive->load()) return;
    QMetaObject::invokeMethod(
        self.data(),
        [self] {
          if (self) self->finishJob();
        },
        Qt::QueuedConnection);
  });
  return true;
}

bool CalibrationWorker::startRun(CalibrationProcedure* procedure, std::optional<CalibrationRecording> recording) {
  if (busy_ || !procedure) return false;
  if (thread_.joinable()) thread_.join();
  busy_ = true;
  pendingIsRun_ = true;
  pendingRunFile_.clear();
  pendingRunFileError_.clear();
  QPointer<CalibrationWorker> self(this);
  auto alive = alive_;
  thread_ = std::jthread([this, self, alive, procedure, rec = std::move(recording)](std::stop_token stop) {
    std::optional<CalibrationRunFile> runFile;
    if (rec) {
      auto f = CalibrationRunFile::open(rec->file, rec->info, rec->setup);
      if (!f) {
        pendingRunFileError_ = f.error().message;
        pendingResult_ = Result<CalibrationReport>::fail(
            IoErrc::RunFileOpen, "the session cannot be recorded, nothing moved: " + f.error().message);
        procedure->abort();
      } else {
        runFile.emplace(std::move(*f));
      }
    }
    if (!rec || runFile) {
      RunnerOptions ro;
      ro.progressEvery = 25;
      ro.onPreflight = [this](const std::vector<PreflightCheck>& c) { pendingChecks_ = c; };
      ro.onProgress = [self, alive, &runFile](const RunnerProgress& p) {
        if (runFile) runFile->phase(p.phase);
        if (!alive->load()) return;
        const double f = p.fraction;
        const QString phase = QString::fromStdString(p.phase);
        QMetaObject::invokeMethod(
            self.data(),
            [self, f, phase] {
              if (self) emit self->progress(f, phase);
            },
            Qt::QueuedConnection);
      };
      pendingResult_ = runCalibration(*procedure, stop, ro);
      if (runFile) {
        const Status st = runFile->record(*pendingResult_);
        pendingRunFile_ = runFile->path().string();
        if (!st.ok()) pendingRunFileError_ = st.error().message;
      }
    }
    if (!alive->load()) return;
    QMetaObject::invokeMethod(
        self.data(),
        [self] {
          if (self) self->finishJob();
        },
        Qt::QueuedConnection);
  });
  return true;
}

void CalibrationWorker::cancel() {
  if (thread_.joinable()) thread_.request_stop();
}

void CalibrationWorker::waitIdle() {
  if (!busy_) return;
  if (thread_.joinable()) thread_.join();
  finishJob();
}

void CalibrationWorker::finishJob() {
  if (!busy_) return;  // already delivered (waitIdle, then the queued call)
  if (thread_.joinable()) thread_.join();
  busy_ = false;
  checks_ = pendingChecks_;
  if (pendingIsRun_) {
    result_ = pendingResult_;
    runFile_ = QString::fromStdString(pendingRunFile_);
    runFileError_ = QString::fromStdString(pendingRunFileError_);
    emit runDone(result_ && result_->ok());
  } else {
    emit preflightDone();
  }
}

}  // namespace mtp
