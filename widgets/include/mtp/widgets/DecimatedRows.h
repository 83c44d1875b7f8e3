#pragma once
// DecimatedRows<K>: keeps every stride-th row of a stream of K-column rows, in memory bounded by
// its capacity whatever the stream's length. When 2·capacity rows are held, every other row is
// dropped and the stride doubles, so the rows kept are always evenly spaced in the stream
// (row indices 0, s, 2s, …). Used by the reports to plot runs of any length.

#include <array>
#include <cstddef>
#include <vector>

namespace mtp {

template <std::size_t K>
class DecimatedRows {
 public:
  using Row = std::array<double, K>;

  /// `capacity` ≥ 1: the rows kept stay within [capacity, 2·capacity) once that many were seen;
  /// `stride` ≥ 1: the initial stride (e.g. expected length / capacity, when known).
  explicit DecimatedRows(std::size_t capacity, std::size_t stride = 1)
      : capacity_(capacity > 0 ? capacity : 1), stride_(stride > 0 ? stride : 1) {}

  /// Offers the stream's next row; kept when its index is a multiple of the stride.
  void add(const Row& row) {
    if (seen_++ % stride_ != 0) return;
    rows_.push_back(row);
    if (rows_.size() >= 2 * capacity_) compact();
  }

  const std::vector<Row>& rows() const { return rows_; }
  /// Column `c` of the rows kept.
  std::vector<double> column(std::size_t c) const {
    std::vector<double> out;
    out.reserve(rows_.size());
    for (const Row& r : rows_) out.push_back(r[c]);
    return out;
  }
  std::size_t stride() const { return stride_; }
  std::size_t seen() const { return seen_; }

 private:
  void compact() {
    // Rows kept have stream indices 0, s, 2s, …; keeping the even ones leaves 0, 2s, 4s, … and
    // the next index offered is a multiple of s, so seen_ % 2s decides from here on.
    std::size_t w = 0;
    for (std::size_t r = 0; r < rows_.size(); r += 2) rows_[w++] = rows_[r];
    rows_.resize(w);
    stride_ *= 2;
  }

  std::size_t capacity_;
  std::size_t stride_;
  std::size_t seen_ = 0;
  std::vector<Row> rows_;
};

}  // namespace mtp
