#pragma once
//! Weight definition (REFERENCE §4): independent weights and weights from one record of a data
//! table (REFERENCE §10); the morphing spaces' coordinates (a regular n-gon, a tetrahedron, a
//! regular polyhedron) are in polygon_space.h and polyhedron_space.h, included here.
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "multimorph/blend/polygon_space.h"
#include "multimorph/blend/polyhedron_space.h"
#include "multimorph/core/data_table.h"

namespace mm {

// ---------------------------------------------------------------------------------------------
// Independent weights

//! Weights from text: "0.25,0.25,0.5" (one per object, by position) or "cube=0.25,G=0.5" (by
//! name; objects not named get 0). When `short_list_base` >= 0, a positional list may also have
//! N-1 values: they go to the objects other than that base, in order, and the base gets 0 (for
//! relative mode, where the base's weight is ignored). Any finite real is accepted (outside
//! [0, 1] extrapolates).
//! \throw InvalidInput on a bad number, an unknown or repeated name, a wrong count, a mix of
//! both forms.
[[nodiscard]] std::vector<double> parse_weights(std::string_view text, const std::vector<std::string>& names,
                                                int short_list_base = -1);

//! #N weights from the N−1 `values` of the objects other than `base`, in order (the base gets 0):
//! relative mode's short lists. \pre values.size() + 1 == n, 0 <= base < n.
[[nodiscard]] std::vector<double> weights_without_base(std::span<const double> values, int n, int base);

// ---------------------------------------------------------------------------------------------
// Data-driven weights (REFERENCE §10: one glyph per data record)

//! How a column's values become weights, per column over all records.
enum class Normalization {
  //! w = (v − min)/(max − min): the smallest value gets 0, the largest 1; a constant column 0.
  minmax,
  //! w = (rank of v)/(R − 1), ranks from 0, tied values sharing their mean rank: robust to
  //! outliers, evenly spread; a constant column (or one record) 0.
  rank,
  //! The raw values.
  none,
};
[[nodiscard]] std::string to_string(Normalization normalization);  //!< "minmax", "rank", "none"
//! \throw InvalidInput for a name other than minmax, rank, none.
[[nodiscard]] Normalization parse_normalization(std::string_view name);

struct DataWeightOptions {
  Normalization normalization = Normalization::minmax;
};

//! The numbers of some columns of a table: every record's weights and each column's raw range.
struct TableWeights {
  std::vector<std::vector<double>> weights;  //!< #R records of #columns weights, normalized
  std::vector<double> min, max;              //!< #columns: the raw values' range (0, 0 for "-")
};

//! One weight per entry of `columns` for every record. An entry "-" stands for no column (weight 0,
//! e.g. for the neutral base object).
//! \throw InvalidInput "<source>:<line>: record R, column 'C': ..." for a cell of a used column that
//! is empty (a missing value) or not a finite number (any record: normalizing needs all), or
//! "<source>: no column 'C' (columns: ...)".
[[nodiscard]] TableWeights table_weights(const DataTable& table, const std::vector<std::string>& columns,
                                         const DataWeightOptions& options = {});

//! One weight per entry of `columns` for record `record` (0-based, the header is not a record):
//! row `record` of table_weights. \throw InvalidInput as table_weights, or for a record out of range.
[[nodiscard]] std::vector<double> record_weights(const DataTable& table, int record,
                                                 const std::vector<std::string>& columns,
                                                 const DataWeightOptions& options = {});

}  // namespace mm
