#pragma once
// JSON forms of the library's reports (report.json, --report files).
#include <nlohmann/json.hpp>

#include "multimorph/compat/make_compatible.h"
#include "multimorph/param/sphere_map.h"

namespace mm::cli {

nlohmann::json stage_seconds_json(const std::vector<std::pair<std::string, double>>& stages);
nlohmann::json sphere_map_report_json(const SphereMapReport& r);
nlohmann::json compat_report_json(const CompatReport& r);

}  // namespace mm::cli
