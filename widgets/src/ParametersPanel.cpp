#include "mtp/widgets/ParametersPanel.h"

#include <QCheckBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QLabel>
#include <QPushButton>
#include <QTabWidget>
#include <QVBoxLayout>

namespace mtp {

namespace {

QDoubleSpinBox* field(QWidget* parent, const QString& name, double lo, double hi, int decimals, const QString& suffix,
                      const QString& tip) {
  auto* s = new QDoubleSpinBox(parent);
  s->setObjectName(name);
  s->setRange(lo, hi);
  s->setDecimals(decimals);
  s->setSuffix(suffix);
  s->setToolTip(tip);
  s->setKeyboardTracking(false);
  s->setSingleStep((hi - lo) / 200.0);
  return s;
}

}  // namespace

ParametersPanel::ParametersPanel(QWidget* parent) : QWidget(parent) {
  setObjectName("parametersPanel");
  auto* tabs = new QTabWidget(this);
  const char* names[] = {"X", "Y", "θ"};
  const QString units[] = {QStringLiteral("µm"), QStringLiteral("µm"), QStringLiteral("rad")};
  for (int a = 0; a < 3; ++a) tabs->addTab(axisPage(axes_[size_t(a)], units[a]), QString::fromUtf8(names[a]));
  axes_[0].kp->setObjectName("kpX");

  saturation_ = field(this, "saturationV", 0.1, 24.0, 2, " V", tr("drive saturation ±V (Fig 6.25)"));
  encoderAided_ = new QCheckBox(tr("encoder-aided model (eq. 6.14)"), this);
  encoderAided_->setToolTip(
      tr("friction threshold: freeze the model while the encoder does not move (static friction)"));
  predictor_ = new QCheckBox(tr("Smith predictor (eq. 5.12)"), this);
  predictor_->setToolTip(tr("takes effect from the next start"));
  predictor_->setObjectName("predictorBox");
  predictor_->setChecked(true);
  apply_ = new QPushButton(tr("Apply"), this);
  apply_->setObjectName("applyParameters");
  status_ = new QLabel(this);
  status_->setWordWrap(true);

  auto* common = new QFormLayout;
  common->addRow(tr("Saturation"), saturation_);
  auto* layout = new QVBoxLayout(this);
  layout->addWidget(tabs);
  layout->addLayout(common);
  layout->addWidget(encoderAided_);
  layout->addWidget(predictor_);
  layout->addWidget(apply_);
  layout->addWidget(status_);
  layout->addStretch(1);

  connect(apply_, &QPushButton::clicked, this, [this] { emit applyRequested(params()); });
  connect(predictor_, &QCheckBox::toggled, this, &ParametersPanel::predictorChanged);
  setParams(ControllerParams{});
}

QWidget* ParametersPanel::axisPage(AxisFields& f, const QString& u) {
  auto* page = new QWidget(this);
  auto* form = new QFormLayout(page);
  f.kp = field(page, "kp", 0.0, 1000.0, 4, QStringLiteral(" V/%1").arg(u), tr("proportional gain"));
  f.tiS = field(page, "tiS", 0.0, 600.0, 4, " s", tr("integral time T_i (0 = no integral action); 1 min = 60 s"));
  f.tdS = field(page, "tdS", 0.0, 60.0, 4, " s", tr("derivative time T_d; Fig 6.30 uses 0.05 min = 3 s"));
  f.derivFilterS = field(page, "derivFilterS", 0.0, 1.0, 4, " s", tr("derivative low-pass time constant"));
  f.leadS = field(page, "leadS", 0.0, 60.0, 5, " s", tr("lead time of LL(s) = (lead·s + 1)/(lag·s + 1), eq. 6.15"));
  f.lagS = field(page, "lagS", 0.0, 60.0, 5, " s", tr("lag time of eq. 6.15 (0.005 min = 0.3 s in Fig 6.30)"));
  f.feedforward = field(page, "feedforward", 0.0, 2.0, 3, "", tr("fraction of the path velocity fed forward"));
  form->addRow(tr("K_p"), f.kp);
  form->addRow(tr("T_i"), f.tiS);
  form->addRow(tr("T_d"), f.tdS);
  form->addRow(tr("T_d filter"), f.derivFilterS);
  form->addRow(tr("lead"), f.leadS);
  form->addRow(tr("lag"), f.lagS);
  form->addRow(tr("velocity FF"), f.feedforward);
  return page;
}

void ParametersPanel::load(AxisFields& f, const AxisGains& g) {
  f.kp->setValue(g.kp);
  f.tiS->setValue(g.tiS);
  f.tdS->setValue(g.tdS);
  f.derivFilterS->setValue(g.derivFilterS);
  f.leadS->setValue(g.leadS);
  f.lagS->setValue(g.lagS);
  f.feedforward->setValue(g.velocityFeedforward);
}

AxisGains ParametersPanel::read(const AxisFields& f, const AxisGains& base) {
  AxisGains g = base;
  g.kp = f.kp->value();
  g.tiS = f.tiS->value();
  g.tdS = f.tdS->value();
  g.derivFilterS = f.derivFilterS->value();
  g.leadS = f.leadS->value();
  g.lagS = f.lagS->value();
  g.velocityFeedforward = f.feedforward->value();
  return g;
}

void ParametersPanel::setParams(const ControllerParams& p) {
  base_ = p;
  load(axes_[0], p.x);
  load(axes_[1], p.y);
  load(axes_[2], p.theta);
  saturation_->setValue(p.saturationV);
  encoderAided_->setChecked(p.encoderAidedModel);
}

ControllerParams ParametersPanel::params() const {
  ControllerParams p = base_;
  p.x = read(axes_[0], base_.x);
  p.y = read(axes_[1], base_.y);
  p.theta = read(axes_[2], base_.theta);
  p.saturationV = saturation_->value();
  p.encoderAidedModel = encoderAided_->isChecked();
  return p;
}

void ParametersPanel::setPredictor(bool on) { predictor_->setChecked(on); }
bool ParametersPanel::predictor() const { return predictor_->isChecked(); }
void ParametersPanel::setStatus(const QString& text) { status_->setText(text); }

}  // namespace mtp
