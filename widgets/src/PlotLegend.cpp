#include "mtp/widgets/PlotLegend.h"

#include <qcustomplot.h>

#include <algorithm>

namespace mtp {

void placeLegendBelow(QCustomPlot& plot, int columns, bool shown) {
  QCPLegend* legend = plot.legend;
  legend->setFillOrder(QCPLayoutGrid::foColumnsFirst, false);
  legend->setWrap(columns > 0 ? columns : 0);
  legend->setMargins(QMargins(4, 1, 4, 1));
  legend->setRowSpacing(0);
  legend->setColumnSpacing(10);
  legend->setBorderPen(Qt::NoPen);
  setLegendShown(plot, shown);
}

void setLegendShown(QCustomPlot& plot, bool shown) {
  QCPLegend* legend = plot.legend;
  QCPLayoutGrid* grid = plot.plotLayout();
  if (legend->layout()) legend->layout()->take(legend);
  grid->simplify();
  legend->setVisible(shown);
  if (shown) {
    const int row = grid->rowCount();
    grid->addElement(row, 0, legend);
    grid->setRowStretchFactor(row, 0.001);  // its minimum height; the axis rect takes the rest
  }
}

void fitLegendColumns(QCustomPlot& plot, int maxColumns) {
  QCPLegend* legend = plot.legend;
  int widest = 0, entries = 0;
  for (int i = 0; i < legend->itemCount(); ++i) {
    if (QCPAbstractLegendItem* item = legend->item(i)) {
      widest = std::max(widest, item->minimumOuterSizeHint().width());
      ++entries;
    }
  }
  if (entries == 0 || widest <= 0) return;
  const QMargins m = legend->margins();
  const int room = plot.width() - m.left() - m.right();
  const int fit = (room + legend->columnSpacing()) / (widest + legend->columnSpacing());
  const int columns = std::clamp(fit, 1, std::max(1, std::min(maxColumns, entries)));
  if (columns == legend->wrap()) return;
  legend->setWrap(columns);
  legend->setFillOrder(QCPLayoutGrid::foColumnsFirst, true);  // re-flows the entries
}

}  // namespace mtp
