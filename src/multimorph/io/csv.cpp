// CSV tables (RFC 4180).
#include "multimorph/io/csv.h"

#include "multimorph/core/errors.h"
#include "multimorph/io/detail/readers.h"
#include "multimorph/io/detail/text.h"

namespace mm {

using detail::trim;

DataTable parse_csv(std::string_view text, std::string_view source) {
  DataTable table;
  table.source = std::string(source);
  std::vector<std::vector<std::string>> rows;
  std::vector<int> row_lines;
  std::vector<std::string> row;
  std::string cell;
  bool quoted = false, cell_started = false, row_has_content = false;
  int line = 1, quote_line = 0, row_line = 1;  // row_line: where the current record starts
  auto end_cell = [&] {
    row.push_back(cell);
    cell.clear();
    cell_started = false;
  };
  auto end_row = [&] {
    end_cell();
    if (row_has_content) {
      rows.push_back(std::move(row));
      row_lines.push_back(row_line);
    }
    row.clear();
    row_has_content = false;
  };
  if (text.size() >= 3 && text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);  // UTF-8 BOM
  for (size_t i = 0; i < text.size(); ++i) {
    const char ch = text[i];
    if (quoted) {
      if (ch == '"') {
        if (i + 1 < text.size() && text[i + 1] == '"') {
          cell += '"';
          ++i;
        } else {
          quoted = false;
        }
      } else {
        if (ch == '\n') ++line;
        cell += ch;
      }
      continue;
    }
    if (ch == '"' && !cell_started) {
      quoted = cell_started = row_has_content = true;
      quote_line = line;
    } else if (ch == ',') {
      end_cell();
      row_has_content = true;
    } else if (ch == '\n' || ch == '\r') {
      end_row();
      if (ch == '\r' && i + 1 < text.size() && text[i + 1] == '\n') ++i;
      row_line = ++line;
    } else {
      cell += ch;
      cell_started = true;
      if (!detail::is_space(ch)) row_has_content = true;
    }
  }
  if (quoted) throw IoError(table.source + ":" + std::to_string(quote_line) + ": unterminated quoted cell");
  end_row();
  if (rows.empty()) throw IoError(table.source + ": empty table (no header line)");
  for (auto& c : rows[0]) table.columns.emplace_back(trim(c));
  for (size_t r = 1; r < rows.size(); ++r) {
    if (rows[r].size() != table.columns.size())
      throw IoError(table.source + ":" + std::to_string(row_lines[r]) + ": " + std::to_string(rows[r].size()) +
                    " cells, the header has " + std::to_string(table.columns.size()));
    table.records.push_back(std::move(rows[r]));
    table.lines.push_back(row_lines[r]);
  }
  return table;
}

DataTable read_csv(const std::filesystem::path& path) {
  const detail::FileBytes file = detail::read_file(path);
  return parse_csv(file.view(), path.string());
}
}  // namespace mm
