#include "view/view_api.h"

#include <bit>
#include <cstring>
#include <mutex>
#include <nlohmann/json.hpp>

#include "multimorph/anim/bake.h"
#include "multimorph/anim/settings.h"
#include "multimorph/blend/rigid_blend.h"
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

// The blend options of a request, as `blend --mode M --base NAME [--base-weight-counts] --method X
// --inbetween ... --inbetween-path P` reads them. \throw InvalidInput as blend_options and check_inbetweens.
BlendOptions options_for(const BlendRequest& r, const CompatibleSet& set) {
  WeightArgs args;
  args.mode = r.mode;
  args.base_weight_counts = r.base_weight_counts;
  args.method = r.method;
  args.inbetween_path = r.inbetween_path;
  BlendOptions options = blend_options(args, set);
  options.base = r.base;  // by index: a set read from a foreign file may repeat a name
  options.inbetweens = r.inbetweens;
  check_inbetweens(set.num_objects(), options.base, options.inbetweens);
  return options;
}

// The rigid method's preparation (every triangle's rotations and stretches, the factored Poisson
// system: about 2 s at 100k vertices) is made once and kept for the requests that follow, for one
// base at a time (its memory is several times the set's). Requests for the kept base share it;
// RigidBlender's back-substitutions take turns.
class RigidCache {
 public:
  explicit RigidCache(std::shared_ptr<const CompatibleSet> set) : set_(std::move(set)) {}

  std::shared_ptr<const RigidBlender> blender(int base) {
    const std::lock_guard lock(mutex_);  // one preparation at a time; the others wait for it
    if (!blender_ || blender_->base() != base) {
      blender_.reset();  // freed before the next is made (unless a request still uses it)
      blender_ = std::make_shared<const RigidBlender>(*set_, base);
    }
    return blender_;
  }

 private:
  std::shared_ptr<const CompatibleSet> set_;
  std::mutex mutex_;
  std::shared_ptr<const RigidBlender> blender_;
};

// blend_positions(set, weights, options), the rigid ones from the kept preparation.
std::vector<Vec3> positions(const CompatibleSet& set, const BlendRequest& r, const BlendOptions& options,
                            RigidCache& rigid) {
  if (options.method == BlendMethod::rigid) return rigid.blender(options.base)->positions(r.weights, options);
  return blend_positions(set, r.weights, options);
}

}  // namespace

std::map<std::string, ApiHandler> api_handlers(std::shared_ptr<const CompatibleSet> set) {
  std::map<std::string, ApiHandler> api;
  auto rigid = std::make_shared<RigidCache>(set);

  // What `blend SET --weights ... --mode M --base NAME [--base-weight-counts] [--method X]
  // [--inbetween ...] [--inbetween-path P] [--no-normals] -o blend.FORMAT` writes, through the
  // same functions.
  api["/api/blend"] = [set, rigid](const ApiRequest& req) {
    const std::string format = query_value(req, "format", {"obj", "glb", "ply", "stl"});
    const BlendRequest r = blend_request(req.body, set->num_objects());
    const BlendOptions options = options_for(r, *set);
    const TriMesh mesh{positions(*set, r, options, *rigid), set->triangles};
    const std::string bytes = encode_blended(mesh, r.normals ? std::optional(kDefaultCreaseDeg) : std::nullopt, format);
    const char* type = format == "obj"   ? "model/obj"
                       : format == "glb" ? "model/gltf-binary"
                       : format == "stl" ? "model/stl"
                                         : "application/octet-stream";
    return Resource{type, bytes, "blend." + format};
  };

  // The blended positions alone, for the page to draw (the rigid method's are computed here, with
  // the library's RigidBlender): #V × 3 float32, little-endian, x y z per vertex.
  api["/api/positions"] = [set, rigid](const ApiRequest& req) {
    const BlendRequest r = blend_request(req.body, set->num_objects());
    const std::vector<Vec3> p = positions(*set, r, options_for(r, *set), *rigid);
    static_assert(std::endian::native == std::endian::little, "the answer is little-endian float32");
    std::string bytes(p.size() * 3 * sizeof(float), '\0');
    for (std::size_t v = 0; v < p.size(); ++v)
      for (int k = 0; k < 3; ++k) {
        const float x = static_cast<float>(p[v][k]);
        std::memcpy(bytes.data() + (3 * v + k) * sizeof x, &x, sizeof x);
      }
    return Resource{"application/octet-stream", std::move(bytes), ""};
  };

  // What `animate SET --keys settings -o anim.glb` writes (its default frame rate).
  api["/api/animation"] = [set](const ApiRequest& req) {
    const Animation animation = settings_for(req, *set);
    require_playable(animation, kSettingsSource);
    const GltfAnimation g = gltf_animation(*set, animation, {.fps = kDefaultFps, .bake = {}});  // a rigid one baked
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
