#pragma once
//! A table of records (io/csv.h reads one; blend/weights.h turns a record into weights).
#include <string>
#include <vector>

namespace mm {

//! A table of text cells: a header line of column names, then records. Cells are parsed as
//! numbers only where used.
struct DataTable {
  std::string source;                             //!< file name, for messages
  std::vector<std::string> columns;               //!< header
  std::vector<std::vector<std::string>> records;  //!< #R records of #columns cells
};

}  // namespace mm
