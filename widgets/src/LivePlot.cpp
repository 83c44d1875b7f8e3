#include "mtp/widgets/LivePlot.h"

#include <qcustomplot.h>

#include <QFile>
#include <QFileDialog>
#include <QFileInfo>
#include <QHBoxLayout>
#include <QLabel>
#include <QMenu>
#include <QMessageBox>
#include <QTextStream>
#include <QToolButton>
#include <QVBoxLayout>

namespace mtp {

LivePlot::LivePlot(const QString& title, QWidget* parent) : QWidget(parent) {
  plot_ = new QCustomPlot(this);
  plot_->setInteractions(QCP::iRangeDrag | QCP::iRangeZoom);
  plot_->setNoAntialiasingOnDrag(true);
  // Live plots repaint 30×/s while a run streams in: fast polylines, no antialiasing of the data.
  plot_->setPlottingHints(QCP::phFastPolylines | QCP::phCacheLabels);
  plot_->setNotAntialiasedElements(QCP::aePlottables);
  plot_->legend->setVisible(true);
  plot_->legend->setFont(QFont(font().family(), 8));
  plot_->setMinimumSize(200, 140);

  auto* titleLabel = new QLabel(QStringLiteral("<b>%1</b>").arg(title), this);
  pauseButton_ = new QToolButton(this);
  pauseButton_->setText(tr("Pause"));
  pauseButton_->setCheckable(true);
  // Clear, Export… and the legend toggle sit in the ⋯ menu: the title keeps its room at 1280 px (two plots a row).
  auto* moreButton = new QToolButton(this);
  moreButton->setObjectName("plotMenuButton");
  moreButton->setText(QStringLiteral("⋯"));
  moreButton->setToolTip(tr("Clear, Export…"));
  moreButton->setPopupMode(QToolButton::InstantPopup);
  auto* menu = new QMenu(moreButton);
  menu->addAction(tr("Clear"), this, [this] {
    clear();
    plot_->replot();
  });
  menu->addAction(tr("Export…"), this, &LivePlot::exportDialog);
  // The legend sits inside the axis rect: it can be hidden when it covers the data.
  QAction* legend = menu->addAction(tr("Legend"));
  legend->setObjectName("legendAction");
  legend->setCheckable(true);
  legend->setChecked(true);
  connect(legend, &QAction::toggled, this, [this](bool on) {
    plot_->legend->setVisible(on);
    plot_->replot();
  });
  moreButton->setMenu(menu);
  connect(pauseButton_, &QToolButton::toggled, this, &LivePlot::setPaused);

  auto* bar = new QHBoxLayout;
  bar->setContentsMargins(0, 0, 0, 0);
  bar->addWidget(titleLabel);
  bar->addStretch(1);
  bar->addWidget(pauseButton_);
  bar->addWidget(moreButton);
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(2, 2, 2, 2);
  layout->setSpacing(1);
  layout->addLayout(bar);
  layout->addWidget(plot_, 1);
}

void LivePlot::setPaused(bool paused) {
  paused_ = paused;
  if (pauseButton_->isChecked() != paused) pauseButton_->setChecked(paused);
  pauseButton_->setText(paused ? tr("Resume") : tr("Pause"));
}

void LivePlot::setWindowS(double seconds) { windowS_ = seconds > 0 ? seconds : windowS_; }

bool LivePlot::exportTo(const QString& file, QString* error) const {
  const QString suffix = QFileInfo(file).suffix().toLower();
  bool ok = false;
  if (suffix == "png") {
    ok = plot_->savePng(file, 0, 0, 2.0);
  } else if (suffix == "pdf") {
    ok = plot_->savePdf(file);
  } else if (suffix == "csv") {
    QFile f(file);
    if (f.open(QIODevice::WriteOnly | QIODevice::Truncate | QIODevice::Text)) {
      QTextStream(&f) << visibleCsv();
      ok = f.error() == QFile::NoError;
    }
  } else {
    if (error) *error = tr("unknown export format '%1' (use .png, .pdf or .csv)").arg(suffix);
    return false;
  }
  if (!ok && error) *error = tr("could not write %1").arg(file);
  return ok;
}

void LivePlot::exportDialog() {
  const QString file = QFileDialog::getSaveFileName(this, tr("Export visible range"), QString(),
                                                    tr("PNG image (*.png);;PDF (*.pdf);;CSV (*.csv)"));
  if (file.isEmpty()) return;
  QString error;
  if (!exportTo(file, &error)) QMessageBox::warning(this, tr("Export"), error);
}

}  // namespace mtp
