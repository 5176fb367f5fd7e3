// Independent weights and weights from a data record.
#include "multimorph/blend/weights.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <limits>
#include <map>

#include "multimorph/core/errors.h"

namespace mm {
namespace {

std::string join(const std::vector<std::string>& names) {
  std::string s;
  for (const std::string& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  return s;
}

bool parse_double(std::string_view text, double& value) {
  text = trim(text);
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  if (text.empty()) return false;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  return ec == std::errc() && ptr == text.data() + text.size() && std::isfinite(value);
}

std::vector<std::string_view> split(std::string_view text, char sep) {
  std::vector<std::string_view> parts;
  size_t start = 0;
  while (true) {
    const size_t end = text.find(sep, start);
    parts.push_back(text.substr(start, end == std::string_view::npos ? std::string_view::npos : end - start));
    if (end == std::string_view::npos) break;
    start = end + 1;
  }
  return parts;
}

}  // namespace

std::vector<double> parse_weights(std::string_view text, const std::vector<std::string>& names, int short_list_base) {
  const int n = static_cast<int>(names.size());
  if (trim(text).empty()) throw InvalidInput("empty weight list");
  const auto parts = split(text, ',');
  const bool named = std::string_view(text).find('=') != std::string_view::npos;
  std::vector<double> w(n, 0.0);
  if (named) {
    std::vector<bool> seen(n, false);
    for (std::string_view part : parts) {
      const size_t eq = part.find('=');
      if (eq == std::string_view::npos)
        throw InvalidInput("weight '" + std::string(trim(part)) +
                           "' has no name (give all weights by name or all by position)");
      const std::string name(trim(part.substr(0, eq)));
      double value = 0.0;
      if (!parse_double(part.substr(eq + 1), value))
        throw InvalidInput("weight of '" + name + "' is not a finite number: '" +
                           std::string(trim(part.substr(eq + 1))) + "'");
      const auto it = std::find(names.begin(), names.end(), name);
      if (it == names.end()) throw InvalidInput("no object named '" + name + "' (objects: " + join(names) + ")");
      const auto i = static_cast<size_t>(it - names.begin());
      if (seen[i]) throw InvalidInput("weight of '" + name + "' given twice");
      seen[i] = true;
      w[i] = value;
    }
    return w;
  }
  std::vector<double> values;
  for (std::string_view part : parts) {
    double value = 0.0;
    if (!parse_double(part, value))
      throw InvalidInput("weight '" + std::string(trim(part)) + "' is not a finite number");
    values.push_back(value);
  }
  const int k = static_cast<int>(values.size());
  if (k == n) return values;
  if (short_list_base >= 0 && short_list_base < n && k == n - 1)
    return weights_without_base(values, n, short_list_base);
  std::string expected = std::to_string(n);
  if (short_list_base >= 0 && n > 1)
    expected += " (or " + std::to_string(n - 1) + " for the objects other than the base)";
  throw InvalidInput("expected " + expected + " weights, one per object (" + join(names) + "), got " +
                     std::to_string(k));
}

std::vector<double> weights_without_base(std::span<const double> values, int n, int base) {
  std::vector<double> w(n, 0.0);
  for (int i = 0, j = 0; i < n; ++i)
    if (i != base) w[i] = values[j++];
  return w;
}

std::string to_string(Normalization normalization) {
  switch (normalization) {
    case Normalization::minmax:
      return "minmax";
    case Normalization::rank:
      return "rank";
    case Normalization::none:
      return "none";
  }
  return "?";
}

Normalization parse_normalization(std::string_view name) {
  for (Normalization n : {Normalization::minmax, Normalization::rank, Normalization::none})
    if (name == to_string(n)) return n;
  throw InvalidInput("unknown normalization '" + std::string(name) + "' (minmax, rank or none)");
}

namespace {

// Fractional ranks divided by R − 1: tied values share their mean rank, so equal values get equal
// weights and the result does not depend on the records' order.
std::vector<double> rank_fractions(const std::vector<double>& values) {
  const size_t n = values.size();
  std::vector<size_t> order(n);
  for (size_t i = 0; i < n; ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return values[a] < values[b]; });
  std::vector<double> out(n, 0.0);
  for (size_t first = 0; first < n;) {
    size_t last = first;
    while (last + 1 < n && values[order[last + 1]] == values[order[first]]) ++last;
    const double mean_rank = 0.5 * static_cast<double>(first + last);
    for (size_t k = first; k <= last; ++k) out[order[k]] = n > 1 ? mean_rank / static_cast<double>(n - 1) : 0.0;
    first = last + 1;
  }
  return out;
}

}  // namespace

TableWeights table_weights(const DataTable& table, const std::vector<std::string>& columns,
                           const DataWeightOptions& options) {
  const size_t nr = table.records.size();
  TableWeights out;
  out.weights.assign(nr, std::vector<double>(columns.size(), 0.0));
  for (size_t k = 0; k < columns.size(); ++k) {
    const std::string& name = columns[k];
    out.min.push_back(0.0);
    out.max.push_back(0.0);
    if (name == "-") continue;
    const auto it = std::find(table.columns.begin(), table.columns.end(), name);
    if (it == table.columns.end())
      throw InvalidInput(table.source + ": no column '" + name + "' (columns: " + join(table.columns) + ")");
    const size_t c = static_cast<size_t>(it - table.columns.begin());
    std::vector<double> values(nr);
    for (size_t r = 0; r < nr; ++r) {
      const std::string& cell = table.records[r][c];
      if (!parse_double(cell, values[r])) {
        std::string where = table.source;
        if (r < table.lines.size()) where += ':' + std::to_string(table.lines[r]);
        where += ": record " + std::to_string(r) + ", column '" + name + "': ";
        throw InvalidInput(where + (trim(cell).empty() ? std::string("missing value (empty cell)")
                                                       : "'" + cell + "' is not a finite number"));
      }
    }
    const auto [lo, hi] = std::minmax_element(values.begin(), values.end());
    if (nr > 0) out.min[k] = *lo, out.max[k] = *hi;
    const std::vector<double> ranks =
        options.normalization == Normalization::rank ? rank_fractions(values) : std::vector<double>{};
    for (size_t r = 0; r < nr; ++r) {
      double& w = out.weights[r][k];
      switch (options.normalization) {
        case Normalization::minmax:
          w = out.max[k] > out.min[k] ? (values[r] - out.min[k]) / (out.max[k] - out.min[k]) : 0.0;
          break;
        case Normalization::rank:
          w = out.max[k] > out.min[k] ? ranks[r] : 0.0;
          break;
        case Normalization::none:
          w = values[r];
          break;
      }
    }
  }
  return out;
}

std::vector<double> record_weights(const DataTable& table, int record, const std::vector<std::string>& columns,
                                   const DataWeightOptions& options) {
  const int nr = static_cast<int>(table.records.size());
  if (record < 0 || record >= nr)
    throw InvalidInput(table.source + ": no record " + std::to_string(record) + " (records are numbered 0 to " +
                       std::to_string(nr - 1) + ", the header is not one)");
  return table_weights(table, columns, options).weights[record];
}

}  // namespace mm
