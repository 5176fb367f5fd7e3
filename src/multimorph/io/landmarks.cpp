#include "multimorph/io/landmarks.h"

#include <nlohmann/json.hpp>

#include "multimorph/core/errors.h"
#include "multimorph/io/detail/readers.h"

namespace mm {

std::vector<std::vector<Landmark>> read_landmarks(const std::filesystem::path& file,
                                                  const std::vector<std::string>& names) {
  const detail::FileBytes bytes = detail::read_file(file);
  return parse_landmarks(bytes.view(), file.string(), names);
}

std::vector<std::vector<Landmark>> parse_landmarks(std::string_view text, std::string_view source,
                                                   const std::vector<std::string>& names) {
  const std::string file(source);
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw IoError(file + ": not valid JSON (" + std::string(e.what()) + ")");
  }
  auto entry = [&](size_t i) -> const nlohmann::json& {
    if (j.is_array()) {
      if (i >= j.size()) throw IoError(file + ": no landmark list for input " + std::to_string(i + 1));
      return j[i];
    }
    if (!j.is_object() || !j.contains(names[i])) throw IoError(file + ": no landmarks for '" + names[i] + "'");
    return j[names[i]];
  };
  std::vector<std::vector<Landmark>> out(names.size());
  for (size_t i = 0; i < names.size(); ++i) {
    const nlohmann::json& list = entry(i);
    if (!list.is_array()) throw IoError(file + ": landmarks of '" + names[i] + "' must be a list");
    for (const auto& item : list) {
      if (item.is_number_integer()) {
        out[i].push_back(item.get<int>());
      } else if (item.is_array() && item.size() == 3 && item[0].is_number() && item[1].is_number() &&
                 item[2].is_number()) {
        out[i].push_back(Vec3(item[0].get<double>(), item[1].get<double>(), item[2].get<double>()));
      } else {
        throw IoError(file + ": landmark " + std::to_string(out[i].size() + 1) + " of '" + names[i] +
                      "' must be a vertex index or [x, y, z]");
      }
    }
  }
  return out;
}

}  // namespace mm
