#include "mtp/widgets/GenicamFeaturesPanel.h"

#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QSpinBox>
#include <QStandardItemModel>
#include <cmath>

#include "mtp/hw/MonoDepth.h"

namespace mtp {
namespace {

QString num(double v) { return QString::number(v, 'g', 10); }

QString limits(const GenicamNumber& n) {
  if (!n.available)
    return QObject::tr("the camera has no %1")
        .arg(QString::fromStdString(n.feature.empty() ? "such feature" : n.feature));
  QString s = QStringLiteral("%1 … %2").arg(num(n.min), num(n.max));
  if (!n.unit.empty()) s += " " + QString::fromStdString(n.unit);
  if (n.increment > 0) s += QObject::tr(", step %1").arg(num(n.increment));
  return s + QStringLiteral("  (%1)").arg(QString::fromStdString(n.feature));
}

// Decimals that show the increment (or three).
int decimalsFor(const GenicamNumber& n) {
  if (n.increment <= 0) return 3;
  int d = 0;
  while (d < 6 && std::fabs(n.increment * std::pow(10.0, d) - std::round(n.increment * std::pow(10.0, d))) > 1e-9) ++d;
  return d;
}

void setNumber(QDoubleSpinBox* box, const GenicamNumber& n) {
  box->setEnabled(n.available);
  if (!n.available) return;
  box->setDecimals(decimalsFor(n));
  box->setRange(std::min(n.min, n.max), std::max(n.min, n.max));
  box->setSingleStep(n.increment > 0 ? n.increment : std::max(1e-3, (n.max - n.min) / 100.0));
  box->setValue(n.value);
}

void setInteger(QSpinBox* box, const GenicamNumber& n) {
  box->setEnabled(n.available);
  if (!n.available) return;
  const auto clampInt = [](double v) { return static_cast<int>(std::clamp(v, -2147483647.0, 2147483647.0)); };
  box->setRange(clampInt(std::min(n.min, n.max)), clampInt(std::max(n.min, n.max)));
  box->setSingleStep(n.increment >= 1 ? clampInt(n.increment) : 1);
  box->setValue(clampInt(n.value));
}

QDoubleSpinBox* numberBox(const char* name, const QString& suffix, QWidget* parent) {
  auto* b = new QDoubleSpinBox(parent);
  b->setObjectName(name);
  b->setSuffix(suffix);
  b->setKeyboardTracking(false);
  return b;
}

QSpinBox* pixelBox(const char* name, QWidget* parent) {
  auto* b = new QSpinBox(parent);
  b->setObjectName(name);
  b->setKeyboardTracking(false);
  return b;
}

}  // namespace

GenicamFeaturesPanel::GenicamFeaturesPanel(QWidget* parent) : QWidget(parent) {
  setObjectName("genicamFeatures");
  identity_ = new QLabel(this);
  identity_->setObjectName("genicamIdentity");
  identity_->setWordWrap(true);
  exposure_ = numberBox("genicamExposure", QStringLiteral(" µs"), this);
  gain_ = numberBox("genicamGain", QString(), this);
  frameRate_ = numberBox("genicamFrameRate", QStringLiteral(" Hz"), this);
  roiX_ = pixelBox("genicamRoiX", this);
  roiY_ = pixelBox("genicamRoiY", this);
  roiWidth_ = pixelBox("genicamRoiWidth", this);
  roiHeight_ = pixelBox("genicamRoiHeight", this);
  pixelFormat_ = new QComboBox(this);
  pixelFormat_->setObjectName("genicamPixelFormat");
  trigger_ = new QComboBox(this);
  trigger_->setObjectName("genicamTrigger");
  auto limitLabel = [this](const char* name) {
    auto* l = new QLabel(this);
    l->setObjectName(name);
    l->setStyleSheet("color: gray");
    return l;
  };
  exposureLimits_ = limitLabel("genicamExposureLimits");
  gainLimits_ = limitLabel("genicamGainLimits");
  frameRateLimits_ = limitLabel("genicamFrameRateLimits");
  roiLimits_ = limitLabel("genicamRoiLimits");

  auto* form = new QFormLayout(this);
  form->setContentsMargins(0, 0, 0, 0);
  form->addRow(identity_);
  form->addRow(tr("Exposure"), exposure_);
  form->addRow(QString(), exposureLimits_);
  form->addRow(tr("Gain"), gain_);
  form->addRow(QString(), gainLimits_);
  form->addRow(tr("Frame rate"), frameRate_);
  form->addRow(QString(), frameRateLimits_);
  auto* roi = new QHBoxLayout;
  for (auto [label, box] : {std::pair{tr("x"), roiX_}, {tr("y"), roiY_}, {tr("w"), roiWidth_}, {tr("h"), roiHeight_}}) {
    roi->addWidget(new QLabel(label, this));
    roi->addWidget(box, 1);
  }
  form->addRow(tr("Region (px)"), roi);
  form->addRow(QString(), roiLimits_);
  form->addRow(tr("Pixel format"), pixelFormat_);
  form->addRow(tr("Trigger"), trigger_);
  // A triggered camera's frame rate is its trigger's.
  connect(trigger_, &QComboBox::currentTextChanged, this,
          [this](const QString& t) { frameRate_->setEnabled(has_ && features_.frameRateHz.available && t == "free"); });
  clear();
}

void GenicamFeaturesPanel::clear() {
  has_ = false;
  features_ = {};
  identity_->setText(tr("No camera read yet: pick one from the list, or Read features of the source."));
  for (QWidget* w : std::initializer_list<QWidget*>{exposure_, gain_, frameRate_, roiX_, roiY_, roiWidth_, roiHeight_,
                                                    pixelFormat_, trigger_})
    w->setEnabled(false);
  for (QLabel* l : {exposureLimits_, gainLimits_, frameRateLimits_, roiLimits_}) l->clear();
}

void GenicamFeaturesPanel::setFeatures(const GenicamFeatures& f) {
  features_ = f;
  has_ = true;
  identity_->setText(tr("%1 %2, serial %3")
                         .arg(QString::fromStdString(f.vendor), QString::fromStdString(f.model),
                              QString::fromStdString(f.serial.empty() ? "—" : f.serial)));
  setNumber(exposure_, f.exposureUs);
  exposureLimits_->setText(limits(f.exposureUs));
  setNumber(gain_, f.gain);
  gain_->setSuffix(f.gain.unit.empty() ? tr(" (raw)") : " " + QString::fromStdString(f.gain.unit));
  gainLimits_->setText(limits(f.gain));
  setNumber(frameRate_, f.frameRateHz);
  frameRateLimits_->setText(limits(f.frameRateHz));
  setInteger(roiX_, f.roiX);
  setInteger(roiY_, f.roiY);
  setInteger(roiWidth_, f.roiWidth);
  setInteger(roiHeight_, f.roiHeight);
  roiLimits_->setText(f.roiWidth.available && f.roiHeight.available
                          ? tr("width %1 … %2, height %3 … %4 px; offsets x ≤ %5, y ≤ %6")
                                .arg(num(f.roiWidth.min), num(f.roiWidth.max), num(f.roiHeight.min),
                                     num(f.roiHeight.max), num(f.roiX.max), num(f.roiY.max))
                          : tr("the camera has no region of interest"));
  // Every format the camera offers; the run's estimators take Mono8/10/12/16 only.
  pixelFormat_->clear();
  auto* model = qobject_cast<QStandardItemModel*>(pixelFormat_->model());
  for (const std::string& e : f.pixelFormat.entries) {
    const bool usable = monoFormatBits(e).ok();
    pixelFormat_->addItem(
        usable ? QString::fromStdString(e) : tr("%1 (not for the estimators)").arg(QString::fromStdString(e)),
        QString::fromStdString(e));
    if (!usable && model) model->item(pixelFormat_->count() - 1)->setEnabled(false);
  }
  pixelFormat_->setCurrentIndex(pixelFormat_->findData(QString::fromStdString(f.pixelFormat.value)));
  pixelFormat_->setEnabled(f.pixelFormat.available && pixelFormat_->count() > 0);
  trigger_->clear();
  for (const std::string& e : f.trigger.entries) trigger_->addItem(QString::fromStdString(e));
  trigger_->setCurrentText(QString::fromStdString(f.trigger.value));
  trigger_->setEnabled(f.trigger.available);
  frameRate_->setEnabled(f.frameRateHz.available && trigger_->currentText() == "free");
}

AravisCameraSettings GenicamFeaturesPanel::settings(AravisCameraSettings s) const {
  if (!has_) return s;
  if (features_.exposureUs.available) s.exposureUs = exposure_->value();
  if (features_.gain.available) s.gain = gain_->value();
  if (features_.roiX.available && features_.roiY.available && features_.roiWidth.available &&
      features_.roiHeight.available) {
    s.roiX = roiX_->value(), s.roiY = roiY_->value();
    s.roiWidth = roiWidth_->value(), s.roiHeight = roiHeight_->value();
  }
  const std::string format = pixelFormat_->currentData().toString().toStdString();
  if (monoFormatBits(format).ok()) s.pixelFormat = format;
  const std::string t = trigger_->currentText().toStdString();
  s.frameRateHz.reset();
  if (t == "software") {
    s.trigger = TriggerMode::Software;
  } else if (t.rfind("Line", 0) == 0) {
    s.trigger = TriggerMode::Hardware;
    s.triggerLine = t;
  } else {
    s.trigger = TriggerMode::FreeRun;
    if (features_.frameRateHz.available) s.frameRateHz = frameRate_->value();
  }
  return s;
}

}  // namespace mtp
