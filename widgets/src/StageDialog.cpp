#include "mtp/widgets/StageDialog.h"

#include <QComboBox>
#include <QDir>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QVBoxLayout>

#include "mtp/widgets/StageConnection.h"

namespace mtp {

namespace {

QString hex32(std::uint32_t v) {
  return QStringLiteral("0x") + QString::number(v, 16).rightJustified(8, '0').toUpper();
}

}  // namespace

StageDialog::StageDialog(StageConnection* connection, QWidget* parent) : QDialog(parent), connection_(connection) {
  setWindowTitle(tr("StageLink stage"));
  auto* layout = new QVBoxLayout(this);
  auto* row = new QHBoxLayout;
  spec_ = new QComboBox;
  spec_->setObjectName("stageSpec");
  spec_->setEditable(true);
  spec_->setMinimumContentsLength(28);
  spec_->addItems(serialCandidates());
  spec_->lineEdit()->setPlaceholderText(tr("serial:/dev/ttyACM0 or udp:HOST:PORT"));
  spec_->setToolTip(tr("a StageLink board on a serial device, or on UDP (e.g. `mtp stage-emulator --pty`)"));
  connect_ = new QPushButton(tr("Connect"));
  connect_->setObjectName("stageConnect");
  disconnect_ = new QPushButton(tr("Disconnect"));
  disconnect_->setObjectName("stageDisconnect");
  row->addWidget(spec_, 1);
  row->addWidget(connect_);
  row->addWidget(disconnect_);
  layout->addLayout(row);
  status_ = new QLabel;
  status_->setObjectName("stageStatus");
  status_->setWordWrap(true);
  layout->addWidget(status_);
  auto* form = new QFormLayout;
  handshake_ = new QLabel;
  handshake_->setObjectName("stageHandshake");
  handshake_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  counters_ = new QLabel;
  counters_->setObjectName("stageCounters");
  form->addRow(tr("Handshake"), handshake_);
  form->addRow(tr("Link"), counters_);
  layout->addLayout(form);
  auto* close = new QPushButton(tr("Close"));
  connect(close, &QPushButton::clicked, this, &QDialog::accept);
  layout->addWidget(close, 0, Qt::AlignRight);

  connect(connect_, &QPushButton::clicked, this, &StageDialog::connectToSpec);
  connect(disconnect_, &QPushButton::clicked, this, &StageDialog::disconnectStage);
  connect(connection_, &StageConnection::stateChanged, this, [this] { showState(); });
  connect(connection_, &StageConnection::failed, this, [this](const QString&, const QString& reason) {
    lastError_ = reason;
    showState();
  });
  refresh_.setInterval(1000 / kRefreshHz);
  connect(&refresh_, &QTimer::timeout, this, &StageDialog::refreshCounters);
  refresh_.start();
  if (!connection_->spec().isEmpty()) setSpecText(connection_->spec());
  showState();
}

QStringList StageDialog::serialCandidates() {
  QStringList out;
  for (const QString& dir : {QStringLiteral("/dev/serial/by-id"), QStringLiteral("/dev")}) {
    const QStringList filters = dir == QLatin1String("/dev") ? QStringList{"ttyACM*", "ttyUSB*"} : QStringList{"*"};
    for (const QFileInfo& f : QDir(dir).entryInfoList(filters, QDir::System | QDir::Files | QDir::NoDotAndDotDot))
      out << QStringLiteral("serial:") + f.absoluteFilePath();
  }
  return out;
}

QString StageDialog::specText() const { return spec_->currentText().trimmed(); }

void StageDialog::setSpecText(const QString& spec) { spec_->setEditText(spec); }

void StageDialog::connectToSpec() {
  lastError_.clear();
  const QString spec = specText();
  if (spec.isEmpty()) {
    lastError_ = tr("enter a stage: serial:/dev/ttyACM0 or udp:HOST:PORT");
    showState();
    return;
  }
  connection_->connectTo(spec);
}

void StageDialog::disconnectStage() {
  lastError_.clear();
  connection_->disconnectFrom();
  emit stageReleased();
}

void StageDialog::showState() {
  const StageConnection::State st = connection_->state();
  connect_->setEnabled(st == StageConnection::State::Disconnected);
  disconnect_->setEnabled(st != StageConnection::State::Disconnected);
  spec_->setEnabled(st == StageConnection::State::Disconnected);
  if (st == StageConnection::State::Connecting) {
    status_->setText(tr("connecting to %1 …").arg(connection_->spec()));
  } else if (st == StageConnection::State::Connected) {
    status_->setText(tr("connected: %1").arg(QString::fromStdString(connection_->driver()->describe())));
  } else {
    status_->setText(lastError_.isEmpty() ? tr("not connected: runs use the simulated stage")
                                          : tr("not connected: %1").arg(lastError_));
  }
  if (st != StageConnection::State::Connected) {
    handshake_->setText(tr("—"));
    counters_->setText(tr("—"));
    return;
  }
  const StageLinkHandshake& h = connection_->driver()->handshake();
  auto triple = [](const auto& a) { return QStringLiteral("%1 / %2 / %3").arg(a[0]).arg(a[1]).arg(a[2]); };
  handshake_->setText(tr("protocol version %1, device id %2\n"
                         "axes %3, counts per revolution (X/Y/θ) %4\n"
                         "control period %5 µs, watchdog after %6 missed replies\n"
                         "travel min (counts) %7\ntravel max (counts) %8\n"
                         "voltage range %9 … %10 mV")
                          .arg(h.protocolVersion)
                          .arg(hex32(h.deviceId))
                          .arg(h.axes)
                          .arg(triple(h.countsPerRev))
                          .arg(h.controlPeriodUs)
                          .arg(h.missedReplyLimit)
                          .arg(triple(h.travelMinCounts), triple(h.travelMaxCounts))
                          .arg(h.voltageMinMv)
                          .arg(h.voltageMaxMv));
  refreshCounters();
}

void StageDialog::refreshCounters() {
  if (!connection_->isConnected()) return;
  const auto d = connection_->driver();
  const StageLinkCounters c = d->counters();
  QString text = tr("frames %1, late replies %2, CRC errors %3 (device %4), sequence gaps %5, missed max %6, "
                    "framing errors %7")
                     .arg(c.frames)
                     .arg(c.lateReplies)
                     .arg(c.crcErrors)
                     .arg(c.deviceCrcErrors)
                     .arg(c.seqGaps)
                     .arg(c.missedMax)
                     .arg(c.framingErrors);
  if (d->linkLost()) text += tr("\nLINK LOST: %1").arg(QString::fromStdString(d->linkError()));
  counters_->setText(text);
}

QString StageDialog::handshakeText() const { return handshake_->text(); }
QString StageDialog::countersText() const { return counters_->text(); }
QString StageDialog::statusText() const { return status_->text(); }

}  // namespace mtp
