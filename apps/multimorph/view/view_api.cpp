#include "view/view_api.h"

#include <nlohmann/json.hpp>

#include "multimorph/anim/bake.h"
#include "multimorph/anim/settings.h"
#include "multimorph/core/errors.h"
#include "multimorph/io/anim_gltf.h"
#include "set_input.h"
#include "view/api_requests.h"

namespace mm::cli::view {
namespace {

using nlohmann::json;

// Where a request's source is named in messages (parse_settings' "<source>: <problem>").
constexpr const char* kSettingsSource = "settings";

std::string query_value(const ApiRequest& req, const std::string& name, std::initializer_list<const char*> allowed) {
  std::string list;
  for (const char* a : allowed) list += std::string(list.empty() ? "" : ", ") + a;
  const auto it = req.query.find(name);
  if (it == req.query.end()) throw InvalidInput("give ?" + name + "= one of " + list);
  for (const char* a : allowed)
    if (it->second == a) return it->second;
  throw InvalidInput(name + " '" + it->second + "': not one of " + list);
}

Animation settings_for(const ApiRequest& req, const CompatibleSet& set) {
  Animation animation = parse_settings(req.body, kSettingsSource);
  check_applies_to(animation, set);
  return animation;
}

}  // namespace

std::map<std::string, ApiHandler> api_handlers(std::shared_ptr<const CompatibleSet> set) {
  std::map<std::string, ApiHandler> api;

  // What `blend SET --weights ... --mode M --base NAME [--base-weight-counts] [--no-normals]
  // -o blend.FORMAT` writes, through the same functions.
  api["/api/blend"] = [set](const ApiRequest& req) {
    const std::string format = query_value(req, "format", {"obj", "glb", "ply", "stl"});
    const BlendRequest r = blend_request(req.body, set->num_objects());
    WeightArgs args;
    args.mode = r.mode;
    args.base_weight_counts = r.base_weight_counts;
    BlendOptions options = blend_options(args, *set);
    options.base = r.base;  // by index: a set read from a foreign file may repeat a name
    const std::string bytes =
        encode_blend(*set, r.weights, options, r.normals ? std::optional(kDefaultCreaseDeg) : std::nullopt, format);
    const char* type = format == "obj"   ? "model/obj"
                       : format == "glb" ? "model/gltf-binary"
                       : format == "stl" ? "model/stl"
                                         : "application/octet-stream";
    return Resource{type, bytes, "blend." + format};
  };

  // What `animate SET --keys settings -o anim.glb` writes (its default frame rate).
  api["/api/animation"] = [set](const ApiRequest& req) {
    const Animation animation = settings_for(req, *set);
    require_playable(animation, kSettingsSource);
    const GltfAnimation g = gltf_animation(*set, animation, {.fps = kDefaultFps});  // a rigid one baked
    return Resource{"model/gltf-binary", encode_animation_glb(g.set ? *g.set : *set, g.track), "animation.glb"};
  };

  // The settings file `animate --save-settings animation.FORMAT` writes.
  api["/api/settings"] = [set](const ApiRequest& req) {
    const bool xml = query_value(req, "format", {"xml", "json"}) == "xml";
    const Animation animation = settings_for(req, *set);
    return Resource{xml ? "application/xml" : "application/json",
                    format_settings(animation, xml ? SettingsFormat::xml : SettingsFormat::json),
                    xml ? "animation.xml" : "animation.json"};
  };

  // A settings file loaded by the page: the JSON schema, with the weights of every key (the
  // page shows and blends weights; a point key keeps its point, so it is saved back as given).
  api["/api/settings/parse"] = [set](const ApiRequest& req) {
    const Animation animation = settings_for(req, *set);
    nlohmann::ordered_json j = nlohmann::ordered_json::parse(format_settings(animation, SettingsFormat::json));
    for (std::size_t k = 0; k < animation.keys().size(); ++k) j["keys"][k]["weights"] = animation.keys()[k].weights;
    return Resource{"application/json", j.dump(2) + "\n", ""};
  };
  return api;
}

}  // namespace mm::cli::view
