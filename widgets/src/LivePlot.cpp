#include "mtp/widgets/LivePlot.h"

#include <qcustomplot.h>

#include <QDialog>
#include <QDialogButtonBox>
#include <QFile>
#include <QFileDialog>
#include <QFileInfo>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QMenu>
#include <QMessageBox>
#include <QSpinBox>
#include <QSvgGenerator>
#include <QTextStream>
#include <QToolButton>
#include <QVBoxLayout>
#include <algorithm>

#include "mtp/widgets/PlotLegend.h"

namespace mtp {

namespace {
constexpr int kLegendColumns = 4;  ///< at most: one row for the plots' two to four series
}  // namespace

LivePlot::LivePlot(const QString& title, QWidget* parent) : QWidget(parent), title_(title) {
  plot_ = new QCustomPlot(this);
  plot_->setInteractions(QCP::iRangeDrag | QCP::iRangeZoom);
  plot_->setNoAntialiasingOnDrag(true);
  // Live plots repaint 30×/s while a run streams in: fast polylines, no antialiasing of the data.
  plot_->setPlottingHints(QCP::phFastPolylines | QCP::phCacheLabels);
  plot_->setNotAntialiasedElements(QCP::aePlottables);
  plot_->legend->setFont(QFont(font().family(), 8));
  placeLegendBelow(*plot_, kLegendColumns);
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
  // The legend sits under the axis rect; hidden, the data takes its row.
  QAction* legend = menu->addAction(tr("Legend"));
  legend->setObjectName("legendAction");
  legend->setCheckable(true);
  legend->setChecked(true);
  connect(legend, &QAction::toggled, this, [this](bool on) {
    setLegendShown(*plot_, on);
    plot_->replot();
  });
  moreButton->setMenu(menu);
  connect(pauseButton_, &QToolButton::toggled, this, &LivePlot::setPaused);

  bar_ = new QHBoxLayout;
  bar_->setContentsMargins(0, 0, 0, 0);
  bar_->addWidget(titleLabel);
  bar_->addStretch(1);
  bar_->addWidget(pauseButton_);
  bar_->addWidget(moreButton);
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(2, 2, 2, 2);
  layout->setSpacing(1);
  layout->addLayout(bar_);
  layout->addWidget(plot_, 1);
}

void LivePlot::setPaused(bool paused) {
  paused_ = paused;
  if (pauseButton_->isChecked() != paused) pauseButton_->setChecked(paused);
  pauseButton_->setText(paused ? tr("Resume") : tr("Pause"));
}

void LivePlot::resizeEvent(QResizeEvent* event) {
  QWidget::resizeEvent(event);
  fitLegendColumns(*plot_, kLegendColumns);
  // About one x tick label per 70 px: five labels of "1500" ran together in a 150 px axis.
  plot_->xAxis->ticker()->setTickCount(std::clamp((plot_->width() - 60) / 70, 2, 6));
}

void LivePlot::addToBar(QWidget* widget) { bar_->insertWidget(bar_->indexOf(pauseButton_), widget); }

void LivePlot::setWindowS(double seconds) { windowS_ = seconds > 0 ? seconds : windowS_; }

bool LivePlot::exportTo(const QString& file, QString* error, const PlotExportOptions& options) const {
  const QString suffix = QFileInfo(file).suffix().toLower();
  if (suffix == "csv") {
    QFile f(file);
    bool ok = false;
    if (f.open(QIODevice::WriteOnly | QIODevice::Truncate | QIODevice::Text)) {
      QTextStream(&f) << visibleCsv();
      ok = f.error() == QFile::NoError;
    }
    if (!ok && error) *error = tr("could not write %1").arg(file);
    return ok;
  }
  if (suffix != "png" && suffix != "svg" && suffix != "pdf") {
    if (error) *error = tr("unknown export format '%1' (use .png, .svg, .pdf or .csv)").arg(suffix);
    return false;
  }
  const QSize size = options.size;
  if (!size.isEmpty() && (size.width() < 16 || size.height() < 16 || size.width() > 10000 || size.height() > 10000)) {
    if (error) *error = tr("export size %1×%2 must be 16…10000 on each side").arg(size.width()).arg(size.height());
    return false;
  }
  // The title is a text element above the axis rect for the export only (the widget has its own label).
  QCPTextElement* titleElement = nullptr;
  if (!options.title.isEmpty()) {
    plot_->plotLayout()->insertRow(0);
    titleElement = new QCPTextElement(plot_, options.title, QFont(font().family(), 11, QFont::Bold));
    plot_->plotLayout()->addElement(0, 0, titleElement);
  }
  const int w = size.isEmpty() ? 0 : size.width(), h = size.isEmpty() ? 0 : size.height();
  bool ok = false;
  if (suffix == "png") {
    ok = plot_->savePng(file, w, h, size.isEmpty() ? 2.0 : 1.0);
  } else if (suffix == "pdf") {
    ok = plot_->savePdf(file, w, h, QCP::epNoCosmetic, QStringLiteral("MTP Workbench"), options.title);
  } else {
    const int sw = w > 0 ? w : plot_->width(), sh = h > 0 ? h : plot_->height();
    QSvgGenerator svg;
    svg.setFileName(file);
    svg.setSize(QSize(sw, sh));
    svg.setViewBox(QRect(0, 0, sw, sh));
    svg.setTitle(options.title.isEmpty() ? title_ : options.title);
    svg.setDescription(QStringLiteral("MTP Workbench plot"));
    QCPPainter painter;
    if (painter.begin(&svg)) {
      plot_->toPainter(&painter, sw, sh);
      ok = painter.end();
    }
    ok = ok && QFileInfo(file).size() > 0;
  }
  if (titleElement) {
    plot_->plotLayout()->remove(titleElement);
    plot_->plotLayout()->simplify();
    plot_->replot();
  }
  if (!ok && error) *error = tr("could not write %1").arg(file);
  return ok;
}

void LivePlot::exportDialog() {
  QDialog dialog(this);
  dialog.setWindowTitle(tr("Export plot"));
  auto* form = new QFormLayout(&dialog);
  auto* title = new QLineEdit(title_, &dialog);
  auto* width = new QSpinBox(&dialog);
  auto* height = new QSpinBox(&dialog);
  for (QSpinBox* b : {width, height}) {
    b->setRange(16, 10000);
    b->setSuffix(tr(" px"));
  }
  width->setValue(std::max(16, plot_->width() * 2));
  height->setValue(std::max(16, plot_->height() * 2));
  form->addRow(tr("Title"), title);
  form->addRow(tr("Width"), width);
  form->addRow(tr("Height"), height);
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel, &dialog);
  connect(buttons, &QDialogButtonBox::accepted, &dialog, &QDialog::accept);
  connect(buttons, &QDialogButtonBox::rejected, &dialog, &QDialog::reject);
  form->addRow(buttons);
  if (dialog.exec() != QDialog::Accepted) return;
  const QString file =
      QFileDialog::getSaveFileName(this, tr("Export visible range"), QString(),
                                   tr("PNG image (*.png);;SVG image (*.svg);;PDF (*.pdf);;CSV (*.csv)"));
  if (file.isEmpty()) return;
  QString error;
  if (!exportTo(file, &error, {QSize(width->value(), height->value()), title->text()}))
    QMessageBox::warning(this, tr("Export"), error);
}

}  // namespace mtp
