#pragma once
// Where a plot's legend goes: in its own row under the axis rect, never on the data (issue #19:
// legends sat on the data in the live plots, the wizards and the reports). GUI thread.

class QCustomPlot;

namespace mtp {

/// Moves `plot`'s legend into a row under the axis rect, its entries in `columns` columns (then
/// wrapping), and shows it when `shown`. Call after the plot's graphs exist or before: entries
/// added later land in the same place.
void placeLegendBelow(QCustomPlot& plot, int columns, bool shown = true);

/// Shows or hides the legend placed by placeLegendBelow(); hidden, its row is removed so that
/// the axis rect takes the room.
void setLegendShown(QCustomPlot& plot, bool shown);

/// As many columns (at most `maxColumns`) as fit the plot's width with no entry cut; call when
/// the plot is resized or gains entries.
void fitLegendColumns(QCustomPlot& plot, int maxColumns);

}  // namespace mtp
