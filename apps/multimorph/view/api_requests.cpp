#include "view/api_requests.h"

#include <nlohmann/json.hpp>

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
  return r;
}

}  // namespace mm::cli::view
