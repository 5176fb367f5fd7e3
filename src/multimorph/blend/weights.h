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

struct DataWeightOptions {
  //! Min/max normalization per column over all records: w = (v − min)/(max − min), so the
  //! record with the column's smallest value gets 0 and the largest 1; a constant column gives 0.
  //! false: the raw values.
  bool normalize = true;
};

//! One weight per entry of `columns` for record `record` (0-based, the header is not a record).
//! An entry "-" stands for no column (weight 0, e.g. for the neutral base object).
//! \throw InvalidInput for an unknown column (message lists them), a record out of range, a
//! cell of a used column that is not a finite number (in any record, since min/max needs all).
[[nodiscard]] std::vector<double> record_weights(const DataTable& table, int record,
                                                 const std::vector<std::string>& columns,
                                                 const DataWeightOptions& options = {});

}  // namespace mm
