#pragma once
//! CSV tables: the data records of `blend --csv` and glyphs.
#include <filesystem>
#include <string_view>

#include "multimorph/core/data_table.h"

namespace mm {

//! Parses CSV (RFC 4180: comma separated, "quoted" cells with "" for a quote, LF or CRLF; blank
//! lines skipped). \throw IoError "<source>:<line>: <problem>" for an empty table, a record with
//! the wrong number of cells, an unterminated quote.
[[nodiscard]] DataTable parse_csv(std::string_view text, std::string_view source);
//! \throw IoError as parse_csv, or when the file cannot be read.
[[nodiscard]] DataTable read_csv(const std::filesystem::path& path);

}  // namespace mm
