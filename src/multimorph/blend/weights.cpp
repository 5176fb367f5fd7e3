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

std::vector<double> record_weights(const DataTable& table, int record, const std::vector<std::string>& columns,
                                   const DataWeightOptions& options) {
  const int nr = static_cast<int>(table.records.size());
  if (record < 0 || record >= nr)
    throw InvalidInput(table.source + ": no record " + std::to_string(record) + " (records are numbered 0 to " +
                       std::to_string(nr - 1) + ", the header is not one)");
  std::vector<double> w;
  for (const std::string& name : columns) {
    if (name == "-") {
      w.push_back(0.0);
      continue;
    }
    const auto it = std::find(table.columns.begin(), table.columns.end(), name);
    if (it == table.columns.end())
      throw InvalidInput(table.source + ": no column '" + name + "' (columns: " + join(table.columns) + ")");
    const size_t c = static_cast<size_t>(it - table.columns.begin());
    double lo = std::numeric_limits<double>::infinity(), hi = -lo, value = 0.0;
    for (int r = 0; r < nr; ++r) {
      double x = 0.0;
      if (!parse_double(table.records[r][c], x))
        throw InvalidInput(table.source + ": record " + std::to_string(r) + ", column '" + name + "': '" +
                           table.records[r][c] + "' is not a finite number");
      lo = std::min(lo, x);
      hi = std::max(hi, x);
      if (r == record) value = x;
    }
    if (!options.normalize)
      w.push_back(value);
    else
      w.push_back(hi > lo ? (value - lo) / (hi - lo) : 0.0);
  }
  return w;
}

}  // namespace mm
