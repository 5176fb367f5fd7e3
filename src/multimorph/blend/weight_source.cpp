#include "multimorph/blend/weight_source.h"

#include <cstdlib>
#include <type_traits>

#include "multimorph/blend/detail/space_common.h"
#include "multimorph/core/errors.h"

namespace mm {

namespace {

constexpr int kDigits = 6;  // of every number a description prints

template <class Point>
std::string point_text(const Point& p) {
  return detail::point_text(p, kDigits);
}

template <class Point>
std::string clamped_text(const SpaceWeights<Point>& sw) {
  if (!sw.clamped) return "";
  std::string s = ": outside, clamped to ";
  s += point_text(sw.point);
  return s;
}

// A relative-mode list without the base's entry: the targets' values, in order.
bool short_list(const BlendOptions& blend) { return blend.mode == BlendMode::relative && !blend.base_weight_counts; }

// Values for the entries of a list: N (one per object) or, for short_list, N-1 (the targets).
std::vector<double> per_object(const std::vector<double>& values, const CompatibleSet& set, const BlendOptions& blend) {
  const int n = set.num_objects();
  if (static_cast<int>(values.size()) == n) return values;
  if (short_list(blend) && static_cast<int>(values.size()) == n - 1) return weights_without_base(values, n, blend.base);
  throw InvalidInput("columns: " + std::to_string(values.size()) + " entries for " + std::to_string(n) +
                     " objects (give one per object" +
                     (blend.mode == BlendMode::relative ? std::string(", or one per object other than the base") : "") +
                     ")");
}

// How a record's values were read, for the origin line.
std::string normalization_words(Normalization n) {
  switch (n) {
    case Normalization::minmax:
      return "min/max normalized";
    case Normalization::rank:
      return "rank normalized";
    case Normalization::none:
      return "raw values";
  }
  return "?";
}

}  // namespace

ResolvedWeights resolve_weights(const WeightSource& source, const CompatibleSet& set, const BlendOptions& blend) {
  const int n = set.num_objects();
  if (blend.base < 0 || blend.base >= n)
    throw InvalidInput("base " + std::to_string(blend.base) + " is not an object of the set (0.." +
                       std::to_string(n - 1) + ")");
  return std::visit(
      [&](const auto& s) -> ResolvedWeights {
        using S = std::decay_t<decltype(s)>;
        if constexpr (std::is_same_v<S, std::monostate>) {
          std::vector<double> w(n, 0.0);
          if (blend.mode != BlendMode::mean) w[blend.base] = 1.0;  // the base object alone
          return {w, ""};
        } else if constexpr (std::is_same_v<S, WeightList>) {
          return {parse_weights(s.text, set.names, short_list(blend) ? blend.base : -1), ""};
        } else if constexpr (std::is_same_v<S, PolygonPoint>) {
          const auto sw = polygon_weights(n, s.point, s.options);
          return {sw.weights, "point " + point_text(s.point) + " in the " +
                                  (n == 2 ? "segment of 2 objects" : std::to_string(n) + "-gon") + ", " +
                                  to_string(s.options.coordinates) + " coordinates" + clamped_text(sw)};
        } else if constexpr (std::is_same_v<S, PolyhedronPoint>) {
          const auto sw = polyhedron_weights(n, s.point, s.options);
          return {sw.weights, "point " + point_text(s.point) + " in the " +
                                  (n == 4 ? std::string("tetrahedron")
                                          : "regular solid of " + std::to_string(n) + " vertices, " +
                                                to_string(s.options.coordinates) + " coordinates") +
                                  clamped_text(sw)};
        } else {
          const auto values = record_weights(s.table, s.record, s.columns, s.options);
          return {per_object(values, set, blend), "record " + std::to_string(s.record) + " of " + s.table.source +
                                                      ", " + normalization_words(s.options.normalization)};
        }
      },
      source);
}

std::string describe_weights(const CompatibleSet& set, const BlendOptions& blend, const std::vector<double>& weights,
                             bool given) {
  const int n = set.num_objects();
  std::string line = "weights (" + to_string(blend.mode);
  if (blend.mode == BlendMode::relative) line += ", base " + set.names.at(blend.base);
  if (blend.base_weight_counts) line += ", base weight counts";
  if (blend.method == BlendMethod::rigid) line += ", rigid";
  line += "):";
  if (blend.mode == BlendMode::mean && !given) return line + " every object 1/" + std::to_string(n);
  if (!given) return line + " none given: " + set.names.at(blend.base) + " (the base) alone";
  for (int i = 0; i < n && i < static_cast<int>(weights.size()); ++i) {
    line += " " + set.names[i] + "=" + detail::fmt(weights[i], kDigits);
    if (blend.mode == BlendMode::relative && i == blend.base && !blend.base_weight_counts) line += " (base, ignored)";
  }
  if (blend.mode == BlendMode::mean) line += " (ignored in mean mode)";
  return line;
}

Inbetween parse_inbetween(std::string_view text, const CompatibleSet& set) {
  const size_t eq = text.find('='), at = text.rfind('@');
  if (eq == std::string_view::npos || at == std::string_view::npos || at < eq || eq == 0 || at == eq + 1)
    throw InvalidInput("in-between '" + std::string(text) +
                       "': expected NAME=TARGET@W (object NAME is TARGET at weight W)");
  const std::string weight(text.substr(at + 1));
  char* end = nullptr;
  const double w = std::strtod(weight.c_str(), &end);
  if (weight.empty() || end != weight.c_str() + weight.size() || !(w > 0 && w < 1))
    throw InvalidInput("in-between '" + std::string(text) + "': the weight " + weight +
                       " is not a number strictly between 0 and 1");
  return {.target = set.index_of(std::string(text.substr(eq + 1, at - eq - 1))),
          .object = set.index_of(std::string(text.substr(0, eq))),
          .weight = w};
}

}  // namespace mm
