#include "mtp/widgets/PositionReadout.h"

#include <QFontDatabase>
#include <QGridLayout>
#include <QLabel>
#include <cmath>

namespace mtp {

namespace {

/// Digits per row: X / Y in µm (2 decimals, 10 nm), θ in mrad (3 decimals, 1 µrad).
constexpr int kDecimals[3] = {2, 2, 3};
/// Display scale of the inputs (µm → µm, rad → mrad).
constexpr double kScale[3] = {1.0, 1.0, 1e3};

double axisOf(const Pose2& p, int row) { return row == 0 ? p.x : row == 1 ? p.y : p.theta; }

}  // namespace

PositionReadout::PositionReadout(QWidget* parent) : QWidget(parent) {
  setObjectName("positionReadout");
  auto* grid = new QGridLayout(this);
  grid->setContentsMargins(4, 2, 4, 2);
  grid->setHorizontalSpacing(6);
  grid->setVerticalSpacing(0);
  QFont digits = QFontDatabase::systemFont(QFontDatabase::FixedFont);
  digits.setPointSizeF(std::max(13.0, digits.pointSizeF() * 1.5));
  digits.setBold(true);
  QFont axisFont = font();
  axisFont.setPointSizeF(digits.pointSizeF());
  axisFont.setBold(true);

  const QString headers[4] = {tr("vision"), tr("encoder"), tr("following error"), tr("σ (still)")};
  const QString tips[4] = {
      tr("stage position from the latest valid vision measurement: target position − x̄ (stage axes)"),
      tr("stage position from the axis encoders (stage axes)"),
      tr("command − the position the loop uses (vision estimate or encoder)"),
      tr("uncertainty of the vision measurement: the estimator's σ when reported, else the sample standard "
         "deviation of the last %1 measurements while the stage is still")
          .arg(kSigmaWindow)};
  for (int c = 0; c < 4; ++c) {
    auto* h = new QLabel(headers[c], this);
    h->setAlignment(Qt::AlignRight | Qt::AlignBottom);
    h->setToolTip(tips[c]);
    grid->addWidget(h, 0, c + 1);
    if (c == 3) sigmaHeader_ = h;
  }
  const QString axes[3] = {QStringLiteral("X"), QStringLiteral("Y"), QStringLiteral("θ")};
  const QString units[3] = {QStringLiteral("µm"), QStringLiteral("µm"), QStringLiteral("mrad")};
  const char* names[3] = {"X", "Y", "Theta"};
  const char* columns[4] = {"Vision", "Encoder", "Error", "Sigma"};
  for (int r = 0; r < 3; ++r) {
    auto* a = new QLabel(axes[r], this);
    a->setFont(axisFont);
    grid->addWidget(a, r + 1, 0);
    for (int c = 0; c < 4; ++c) {
      auto* v = new QLabel(this);
      v->setObjectName(QStringLiteral("dro%1%2").arg(QLatin1String(columns[c]), QLatin1String(names[r])));
      v->setFont(digits);
      v->setAlignment(Qt::AlignRight | Qt::AlignVCenter);
      v->setToolTip(tips[c]);
      // Room for "−12345.67" (X/Y travel to 25 mm) without the column jumping as digits change.
      v->setMinimumWidth(QFontMetrics(digits).horizontalAdvance(QStringLiteral("-00000.00")));
      grid->addWidget(v, r + 1, c + 1);
      cells_[r][c] = v;
    }
    auto* u = new QLabel(units[r], this);
    grid->addWidget(u, r + 1, 5);
  }
  grid->setColumnStretch(6, 1);
  clear();
}

void PositionReadout::showPose(Column column, const std::optional<Pose2>& pose) {
  const int c = static_cast<int>(column);
  for (int r = 0; r < 3; ++r) {
    const double v = pose ? axisOf(*pose, r) * kScale[r] : 0.0;
    cells_[r][c]->setText(pose && std::isfinite(v) ? QString::number(v, 'f', kDecimals[r] + (c == 3 ? 1 : 0))
                                                   : QStringLiteral("—"));
  }
}

void PositionReadout::addVision(const Pose2& stage, const Pose2& encoder) {
  const bool moved = !window_.empty() && (std::abs(encoder.x - windowEncoder_.x) > kStillUm ||
                                          std::abs(encoder.y - windowEncoder_.y) > kStillUm ||
                                          std::abs(encoder.theta - windowEncoder_.theta) > kStillRad);
  if (moved) window_.clear();
  if (window_.empty()) windowEncoder_ = encoder;
  if (static_cast<int>(window_.size()) == kSigmaWindow) window_.erase(window_.begin());
  window_.push_back(stage);
  showPose(Column::Vision, stage);
  showPose(Column::Sigma, sigma());
}

void PositionReadout::showEncoder(const Pose2& stage) { showPose(Column::Encoder, stage); }

void PositionReadout::showFollowingError(const Pose2& error) { showPose(Column::FollowingError, error); }

void PositionReadout::setReportedSigma(const std::optional<Pose2>& sigma) {
  reported_ = sigma;
  sigmaHeader_->setText(reported_ ? tr("σ (estimator)") : tr("σ (still)"));
  showPose(Column::Sigma, this->sigma());
}

std::optional<Pose2> PositionReadout::runningSigma() const {
  const int n = static_cast<int>(window_.size());
  if (n < kSigmaMinSamples) return std::nullopt;
  // Sample standard deviation per axis (n − 1), two-pass for accuracy at µm offsets of mm positions.
  Pose2 mean{0, 0, 0};
  for (const Pose2& p : window_) {
    mean.x += p.x / n;
    mean.y += p.y / n;
    mean.theta += p.theta / n;
  }
  Pose2 s{0, 0, 0};
  for (const Pose2& p : window_) {
    s.x += (p.x - mean.x) * (p.x - mean.x);
    s.y += (p.y - mean.y) * (p.y - mean.y);
    s.theta += (p.theta - mean.theta) * (p.theta - mean.theta);
  }
  return Pose2{std::sqrt(s.x / (n - 1)), std::sqrt(s.y / (n - 1)), std::sqrt(s.theta / (n - 1))};
}

std::optional<Pose2> PositionReadout::sigma() const { return reported_ ? reported_ : runningSigma(); }

void PositionReadout::clear() {
  window_.clear();
  for (Column c : {Column::Vision, Column::Encoder, Column::FollowingError}) showPose(c, std::nullopt);
  showPose(Column::Sigma, sigma());
}

QString PositionReadout::cellText(int row, Column column) const {
  if (row < 0 || row > 2) return {};
  return cells_[static_cast<std::size_t>(row)][static_cast<std::size_t>(column)]->text();
}

}  // namespace mtp
