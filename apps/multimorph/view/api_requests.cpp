#include "view/api_requests.h"

#include <nlohmann/json.hpp>
#include <tuple>

#include "multimorph/core/errors.h"

namespace mm::cli::view {

using nlohmann::json;

BlendRequest blend_request(const std::string& body, int objects) {
  json j;
  try {
    j = json::parse(body);
  } catch (const json::exception& e) {
    throw InvalidInput(std::string("blend request: not valid JSON (") + e.what() + ")");
  }
  if (!j.is_object()) throw InvalidInput("blend request: expected a JSON object");
  for (auto it = j.begin(); it != j.end();) it = it->is_null() ? j.erase(it) : std::next(it);  // null: not given
  BlendRequest r;
  if (!j.contains("weights") || !j["weights"].is_array()) throw InvalidInput("weights: expected a list of numbers");
  for (const json& w : j["weights"]) {
    if (!w.is_number()) throw InvalidInput("weights: expected a list of numbers");
    r.weights.push_back(w.get<double>());
  }
  if (static_cast<int>(r.weights.size()) != objects)
    throw InvalidInput("weights: " + std::to_string(r.weights.size()) + " values for " + std::to_string(objects) +
                       " objects");
  if (j.contains("mode")) {
    if (!j["mode"].is_string()) throw InvalidInput("mode: expected relative, average or mean");
    r.mode = j["mode"].get<std::string>();
  }
  if (j.contains("base")) {
    if (!j["base"].is_number_integer() || j["base"].get<long long>() < 0 || j["base"].get<long long>() >= objects)
      throw InvalidInput("base: expected an object index from 0 to " + std::to_string(objects - 1));
    r.base = j["base"].get<int>();
  }
  for (auto [name, field] : {std::pair{"base_weight_counts", &r.base_weight_counts}, {"normals", &r.normals}}) {
    if (!j.contains(name)) continue;
    if (!j[name].is_boolean()) throw InvalidInput(std::string(name) + ": expected true or false");
    *field = j[name].get<bool>();
  }
  for (auto [name, field, choices] : {std::tuple{"method", &r.method, "linear or rigid"},
                                      {"inbetween_path", &r.inbetween_path, "linear or smooth"}}) {
    if (!j.contains(name)) continue;
    if (!j[name].is_string()) throw InvalidInput(std::string(name) + ": expected " + choices);
    *field = j[name].get<std::string>();
  }
  if (j.contains("inbetweens")) {
    // The settings files' form (anim/settings.h): {"object": I, "target": T, "weight": W}.
    const json& list = j["inbetweens"];
    if (!list.is_array()) throw InvalidInput("inbetweens: expected a list of {\"object\", \"target\", \"weight\"}");
    for (std::size_t k = 0; k < list.size(); ++k) {
      const json& b = list[k];
      const std::string where = "inbetweens[" + std::to_string(k) + "]";
      if (!b.is_object()) throw InvalidInput(where + ": expected {\"object\", \"target\", \"weight\"}");
      const auto index = [&](const char* field) {
        if (!b.contains(field) || !b[field].is_number_integer() || b[field].get<long long>() < 0 ||
            b[field].get<long long>() >= objects)
          throw InvalidInput(where + "." + field + ": expected an object index from 0 to " +
                             std::to_string(objects - 1));
        return b[field].get<int>();
      };
      if (!b.contains("weight") || !b["weight"].is_number()) throw InvalidInput(where + ".weight: expected a number");
      r.inbetweens.push_back(
          {.target = index("target"), .object = index("object"), .weight = b["weight"].get<double>()});
    }
  }
  return r;
}

}  // namespace mm::cli::view
