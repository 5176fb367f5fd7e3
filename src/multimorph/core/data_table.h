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
  //! #R: the line of the file each record starts on (io/csv.h fills it), for messages that name
  //! the row; empty for a table made in code (messages then give the record number alone).
  std::vector<int> lines;
};

}  // namespace mm
