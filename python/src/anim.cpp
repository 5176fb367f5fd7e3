// Animation: keys and settings (anim/keyframes.h, anim/settings.h) and the animated glTF binary.
#include "bindings.h"
#include "multimorph/anim/bake.h"
#include "multimorph/anim/settings.h"
#include "multimorph/anim/weight_track.h"
#include "multimorph/core/errors.h"
#include "multimorph/io/anim_gltf.h"
#include "multimorph/io/settings_file.h"

namespace mm::python {
namespace {

SettingsFormat settings_format(const std::string& name) {
  if (name == "json") return SettingsFormat::json;
  if (name == "xml") return SettingsFormat::xml;
  throw InvalidInput("format " + name + ": expected json or xml");
}

}  // namespace

void bind_anim(py::module_& m) {
  const AnimationOptions defaults;
  py::class_<Animation>(m, "Animation",
                        "Keyframe animation settings for a set of N objects (mm::Animation): keys (time, weights), "
                        "interpolation, blend mode, base, method; what a settings file (.xml / .json) holds.")
      .def(py::init([](int objects, const std::string& interpolation, const std::string& mode, int base,
                       const std::string& coordinates, std::vector<std::string> names, const std::string& method) {
             return Animation(objects, {.interpolation = parse_interpolation(interpolation),
                                        .mode = parse_blend_mode(mode),
                                        .base = base,
                                        .coordinates = parse_polygon_coordinates(coordinates),
                                        .names = std::move(names),
                                        .method = parse_blend_method(method)});
           }),
           py::arg("objects"), py::kw_only(), py::arg("interpolation") = to_string(defaults.interpolation),
           py::arg("mode") = to_string(defaults.mode), py::arg("base") = defaults.base,
           py::arg("coordinates") = to_string(defaults.coordinates), py::arg("names") = defaults.names,
           py::arg("method") = to_string(defaults.method),
           "interpolation: linear, step or cubic (Catmull-Rom); mode: relative, average or mean; coordinates: for "
           "keys given as points; names: empty or N; method: linear or rigid.")
      .def(
          "add_key",
          [](Animation& a, double time, py::handle weights) {
            a.add_key(time, doubles_from(weights, "weights", a.object_count()));
          },
          py::arg("time"), py::arg("weights"), "Adds a key of N weights at `time` seconds (unique, >= 0).")
      .def(
          "add_point_key",
          [](Animation& a, double time, py::handle point) {
            const std::vector<double> p = doubles_from(point, "point", 2);
            a.add_point_key(time, Vec2(p[0], p[1]));
          },
          py::arg("time"), py::arg("point"), "Adds a key with the weights of a point of the n-gon morphing space.")
      .def(
          "evaluate", [](const Animation& a, double t) { return to_array(a.evaluate(t)); }, py::arg("time"),
          "The N weights at time t (clamped to the first / last key outside them).")
      .def(
          "coefficients", [](const Animation& a, double t) { return to_array(a.coefficients(t)); }, py::arg("time"),
          "The N relative-form coefficients at time t (by mode and base).")
      .def_property_readonly(
          "keys",
          [](const Animation& a) {
            py::list keys;
            for (const Keyframe& k : a.keys())
              keys.append(
                  py::make_tuple(k.time, to_array(std::vector<double>(k.weights)),
                                 k.point ? py::object(py::make_tuple(k.point->x(), k.point->y())) : py::none()));
            return keys;
          },
          "The keys by time: (time, weights, point or None).")
      .def_property_readonly("objects", &Animation::object_count, "N.")
      .def_property_readonly("start_time", &Animation::start_time, "The first key's time (InvalidInput without keys).")
      .def_property_readonly("end_time", &Animation::end_time, "The last key's time (InvalidInput without keys).")
      .def_property(
          "interpolation", [](const Animation& a) { return to_string(a.options().interpolation); },
          [](Animation& a, const std::string& v) { a.set_interpolation(parse_interpolation(v)); },
          "\"linear\", \"step\" or \"cubic\".")
      .def_property(
          "mode", [](const Animation& a) { return to_string(a.options().mode); },
          [](Animation& a, const std::string& v) { a.set_mode(parse_blend_mode(v)); },
          "\"relative\", \"average\" or \"mean\".")
      .def_property(
          "method", [](const Animation& a) { return to_string(a.options().method); },
          [](Animation& a, const std::string& v) { a.set_method(parse_blend_method(v)); },
          "\"linear\" or \"rigid\" (write_animation bakes a rigid animation into glTF morph targets).")
      .def_property(
          "inbetweens",
          [](const Animation& a) {
            py::list out;
            for (const Inbetween& b : a.options().inbetweens) out.append(py::make_tuple(b.object, b.target, b.weight));
            return out;
          },
          [](Animation& a, const std::vector<std::tuple<int, int, double>>& list) {
            std::vector<Inbetween> inbetweens;
            for (const auto& [object, target, weight] : list)
              inbetweens.push_back({.target = target, .object = object, .weight = weight});
            a.set_inbetweens(std::move(inbetweens));
          },
          "In-between objects as (object, target, weight) tuples: object is target's shape at that weight.")
      .def_property(
          "inbetween_path", [](const Animation& a) { return to_string(a.options().inbetween_path); },
          [](Animation& a, const std::string& v) { a.set_inbetween_path(parse_inbetween_path(v)); },
          "\"linear\" or \"smooth\" (Catmull-Rom through the in-betweens; write_animation bakes it).")
      .def_property(
          "base", [](const Animation& a) { return a.options().base; }, &Animation::set_base,
          "The base object's index (relative mode).")
      .def_property(
          "names", [](const Animation& a) { return a.options().names; }, &Animation::set_names,
          "Empty, or the N object names (informational).")
      .def_property_readonly(
          "coordinates", [](const Animation& a) { return to_string(a.options().coordinates); },
          "The polygon coordinates of keys given as points.");

  m.def("read_settings", &read_settings, py::arg("path"),
        "Reads animation settings (.xml or .json, README 'Animation settings'). Raises IoError for a bad file.");
  m.def("write_settings", &write_settings, py::arg("path"), py::arg("animation"),
        "Writes animation settings atomically, the format from the extension (.xml or .json).");
  m.def(
      "format_settings",
      [](const Animation& a, const std::string& format) { return format_settings(a, settings_format(format)); },
      py::arg("animation"), py::arg("format") = "json", "The settings as text (json or xml).");
  m.def("parse_settings", &parse_settings, py::arg("text"), py::arg("source") = "<string>",
        "Parses settings text (XML or JSON, told by its first character).");
  m.def(
      "write_animation",
      [](const std::filesystem::path& path, const PySet& set, const Animation& animation, double fps,
         std::optional<int> bake, bool sparse_targets, bool normals, const std::string& name) {
        check_applies_to(animation, set.set);
        if (bake && *bake < 1)
          throw InvalidInput("bake: " + std::to_string(*bake) + " samples per key interval (at least 1)");
        GltfAnimation g;
        {
          py::gil_scoped_release unlocked;
          g = gltf_animation(set.set, animation, {.fps = fps, .bake = {.samples_per_interval = bake.value_or(0)}});
          write_animation_glb(path, g.set ? *g.set : set.set, g.track,
                              {.sparse_targets = sparse_targets, .normals = normals, .name = name});
        }
        py::dict report;
        report["samples"] = g.track.times.size();
        report["morph_targets"] = g.track.objects - 1;
        report["baked"] = g.bake.has_value();
        if (g.bake) {
          report["adaptive"] = g.bake->adaptive;
          report["capped"] = g.bake->capped;
          report["distance"] = g.bake->distance;
          report["distance_time"] = g.bake->distance_time;
          report["checked"] = g.bake->checked;
        }
        return report;
      },
      py::arg("path"), py::arg("set"), py::arg("animation"), py::kw_only(), py::arg("fps") = 30.0,
      py::arg("bake") = py::none(), py::arg("sparse_targets") = AnimationGlbOptions{}.sparse_targets,
      py::arg("normals") = AnimationGlbOptions{}.normals, py::arg("name") = AnimationGlbOptions{}.name,
      "Writes the set animated by `animation` as one glTF binary (anim.glb, as `multimorph animate -o`): morph "
      "targets and one weight animation, resampled at fps where average mode needs it. A rigid animation or a "
      "smooth in-between path is baked (anim/bake.h): samples chosen to stay within 0.1 % of the diagonal, or "
      "`bake` samples per key interval. Returns {samples, morph_targets, baked} and for a bake {adaptive, capped, "
      "distance (a fraction of the diagonal), distance_time, checked}. Raises InvalidInput for settings of another "
      "object count, fewer than two keys, or `bake` where nothing is baked; IoError when it cannot be written.");
}

}  // namespace mm::python
