// Settings files: XML through pugixml, JSON through nlohmann_json.
#include "multimorph/anim/settings.h"

#include <charconv>
#include <fstream>
#include <nlohmann/json.hpp>
#include <pugixml.hpp>
#include <sstream>

#include "multimorph/core/errors.h"

namespace mm {
namespace {

std::string number(double x) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);  // shortest round-trip
  return std::string(buf, r.ptr);
}

std::string number_list(std::span<const double> xs) {
  std::string s;
  for (std::size_t i = 0; i < xs.size(); ++i) {
    if (i) s += ',';
    s += number(xs[i]);
  }
  return s;
}

[[noreturn]] void bad(std::string_view source, const std::string& what) {
  throw IoError(std::string(source) + ": " + what);
}

double parse_number(std::string_view text, std::string_view source, const std::string& what) {
  while (!text.empty() && std::isspace(static_cast<unsigned char>(text.front()))) text.remove_prefix(1);
  while (!text.empty() && std::isspace(static_cast<unsigned char>(text.back()))) text.remove_suffix(1);
  double x = 0.0;
  const auto r = std::from_chars(text.data(), text.data() + text.size(), x);
  if (text.empty() || r.ec != std::errc() || r.ptr != text.data() + text.size() || !std::isfinite(x))
    bad(source, what + ": '" + std::string(text) + "' is not a finite number");
  return x;
}

std::vector<double> parse_list(std::string_view text, std::string_view source, const std::string& what) {
  std::vector<double> xs;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = text.find(',', start);
    xs.push_back(parse_number(
        text.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start), source, what));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return xs;
}

// The options and keys read from either format, applied in one place.
struct Parsed {
  int objects = 0;
  AnimationOptions options;
  struct Key {
    double time;
    std::vector<double> values;
    bool point;
  };
  std::vector<Key> keys;
};

Animation build(const Parsed& p, std::string_view source) {
  try {
    Animation a(p.objects, p.options);
    for (std::size_t k = 0; k < p.keys.size(); ++k) {
      const auto& key = p.keys[k];
      try {
        if (key.point) {
          if (key.values.size() != 2)
            throw InvalidInput("a point has 2 coordinates, got " + std::to_string(key.values.size()));
          a.add_point_key(key.time, {key.values[0], key.values[1]});
        } else {
          a.add_key(key.time, key.values);
        }
      } catch (const InvalidInput& e) {
        throw InvalidInput("key " + std::to_string(k + 1) + ": " + e.what());
      }
    }
    return a;
  } catch (const InvalidInput& e) {
    bad(source, e.what());
  }
}

template <class F>
auto field(std::string_view source, const std::string& name, F&& parse) {
  try {
    return parse();
  } catch (const InvalidInput& e) {
    bad(source, name + ": " + e.what());
  }
}

Animation parse_xml(std::string_view text, std::string_view source) {
  pugi::xml_document doc;
  const pugi::xml_parse_result r = doc.load_buffer(text.data(), text.size());
  if (!r) bad(source, std::string("malformed XML at byte ") + std::to_string(r.offset) + ": " + r.description());
  const pugi::xml_node root = doc.child("multimorph-animation");
  if (!root) bad(source, "no <multimorph-animation> element");
  if (const auto v = root.attribute("version"); v && std::string_view(v.value()) != "1")
    bad(source, std::string("unsupported version '") + v.value() + "' (this reads version 1)");
  Parsed p;
  const auto objects = root.attribute("objects");
  if (!objects) bad(source, "missing attribute objects (the object count)");
  const double n = parse_number(objects.value(), source, "objects");
  if (n != std::floor(n) || n < 1 || n > 1e6)
    bad(source, std::string("objects: '") + objects.value() + "' is not a count");
  p.objects = static_cast<int>(n);
  if (const auto a = root.attribute("interpolation"))
    p.options.interpolation = field(source, "interpolation", [&] { return parse_interpolation(a.value()); });
  if (const auto a = root.attribute("mode"))
    p.options.mode = field(source, "mode", [&] { return parse_blend_mode(a.value()); });
  if (const auto a = root.attribute("method"))
    p.options.method = field(source, "method", [&] { return parse_blend_method(a.value()); });
  if (const auto a = root.attribute("inbetween-path"))
    p.options.inbetween_path = field(source, "inbetween-path", [&] { return parse_inbetween_path(a.value()); });
  if (const auto a = root.attribute("coordinates"))
    p.options.coordinates = field(source, "coordinates", [&] { return parse_polygon_coordinates(a.value()); });
  if (const auto a = root.attribute("base")) {
    const double b = parse_number(a.value(), source, "base");
    if (b != std::floor(b) || b < 0 || b >= p.objects)
      bad(source, std::string("base: '") + a.value() + "' is not an object index");
    p.options.base = static_cast<int>(b);
  }
  for (const pugi::xml_node o : root.children("object")) p.options.names.emplace_back(o.attribute("name").value());
  for (const pugi::xml_node b : root.children("inbetween")) {
    const auto index = [&](const char* what) {
      const auto a = b.attribute(what);
      if (!a) bad(source, std::string("an <inbetween> without ") + what);
      const double i = parse_number(a.value(), source, std::string("inbetween ") + what);
      if (i != std::floor(i) || i < 0 || i >= p.objects)
        bad(source, std::string("inbetween ") + what + ": '" + a.value() + "' is not an object index");
      return static_cast<int>(i);
    };
    const auto w = b.attribute("weight");
    if (!w) bad(source, "an <inbetween> without weight");
    p.options.inbetweens.push_back({.target = index("target"),
                                    .object = index("object"),
                                    .weight = parse_number(w.value(), source, "inbetween weight")});
  }
  for (const pugi::xml_node k : root.children("key")) {
    const auto t = k.attribute("time");
    if (!t) bad(source, "a <key> without time");
    const double time = parse_number(t.value(), source, "key time");
    const auto w = k.attribute("weights");
    const auto pt = k.attribute("point");
    if (static_cast<bool>(w) == static_cast<bool>(pt))
      bad(source, std::string("key at t=") + t.value() + ": give weights or point");
    p.keys.push_back(
        {time, parse_list(w ? w.value() : pt.value(), source, w ? "weights" : "point"), static_cast<bool>(pt)});
  }
  return build(p, source);
}

Animation parse_json(std::string_view text, std::string_view source) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    bad(source, std::string("malformed JSON: ") + e.what());
  }
  try {
    if (!j.is_object() || !j.contains("multimorph_animation"))
      bad(source, "not a multimorph animation (no \"multimorph_animation\")");
    if (j.at("multimorph_animation") != 1)
      bad(source, "unsupported version " + j.at("multimorph_animation").dump() + " (this reads 1)");
    Parsed p;
    const auto& n = j.at("objects");
    if (!n.is_number_integer() || n.get<long long>() < 1 || n.get<long long>() > 1000000)
      bad(source, "objects: not a count");
    p.objects = n.get<int>();
    if (j.contains("interpolation"))
      p.options.interpolation =
          field(source, "interpolation", [&] { return parse_interpolation(j.at("interpolation").get<std::string>()); });
    if (j.contains("mode"))
      p.options.mode = field(source, "mode", [&] { return parse_blend_mode(j.at("mode").get<std::string>()); });
    if (j.contains("method"))
      p.options.method = field(source, "method", [&] { return parse_blend_method(j.at("method").get<std::string>()); });
    if (j.contains("inbetween_path"))
      p.options.inbetween_path = field(source, "inbetween_path",
                                       [&] { return parse_inbetween_path(j.at("inbetween_path").get<std::string>()); });
    if (j.contains("coordinates"))
      p.options.coordinates = field(source, "coordinates",
                                    [&] { return parse_polygon_coordinates(j.at("coordinates").get<std::string>()); });
    if (j.contains("base")) {
      const auto& b = j.at("base");
      if (!b.is_number_integer() || b.get<long long>() < 0 || b.get<long long>() >= p.objects)
        bad(source, "base: " + b.dump() + " is not an object index");
      p.options.base = b.get<int>();
    }
    if (j.contains("names")) p.options.names = j.at("names").get<std::vector<std::string>>();
    if (j.contains("inbetweens"))
      for (const auto& b : j.at("inbetweens")) {
        const auto index = [&](const char* what) {
          const auto& i = b.at(what);
          if (!i.is_number_integer() || i.get<long long>() < 0 || i.get<long long>() >= p.objects)
            bad(source, std::string("inbetween ") + what + ": " + i.dump() + " is not an object index");
          return i.get<int>();
        };
        p.options.inbetweens.push_back(
            {.target = index("target"), .object = index("object"), .weight = b.at("weight").get<double>()});
      }
    if (!j.contains("keys") || !j.at("keys").is_array()) bad(source, "missing \"keys\" (an array)");
    for (const auto& k : j.at("keys")) {
      if (!k.is_object() || !k.contains("time") || !k.at("time").is_number())
        bad(source, "a key without a numeric time");
      const bool w = k.contains("weights"), pt = k.contains("point");
      if (w == pt) bad(source, "key at t=" + k.at("time").dump() + ": give weights or point");
      p.keys.push_back({k.at("time").get<double>(), k.at(w ? "weights" : "point").get<std::vector<double>>(), pt});
    }
    return build(p, source);
  } catch (const nlohmann::json::exception& e) {
    bad(source, std::string("wrong type or missing field: ") + e.what());
  }
}

}  // namespace

std::string format_settings(const Animation& a, SettingsFormat format) {
  const AnimationOptions& o = a.options();
  if (format == SettingsFormat::json) {
    nlohmann::ordered_json j;
    j["multimorph_animation"] = 1;
    j["objects"] = a.object_count();
    j["interpolation"] = to_string(o.interpolation);
    j["mode"] = to_string(o.mode);
    if (o.method != BlendMethod::linear) j["method"] = to_string(o.method);  // absent: linear
    j["base"] = o.base;
    j["coordinates"] = to_string(o.coordinates);
    if (!o.names.empty()) j["names"] = o.names;
    for (const Inbetween& b : o.inbetweens)
      j["inbetweens"].push_back({{"object", b.object}, {"target", b.target}, {"weight", b.weight}});
    if (o.inbetween_path != InbetweenPath::linear) j["inbetween_path"] = to_string(o.inbetween_path);  // absent: linear
    j["keys"] = nlohmann::ordered_json::array();
    for (const Keyframe& k : a.keys()) {
      nlohmann::ordered_json key;
      key["time"] = k.time;
      if (k.point)
        key["point"] = {k.point->x(), k.point->y()};
      else
        key["weights"] = k.weights;
      j["keys"].push_back(std::move(key));
    }
    return j.dump(2) + "\n";
  }
  pugi::xml_document doc;
  pugi::xml_node root = doc.append_child("multimorph-animation");
  root.append_attribute("version") = "1";
  root.append_attribute("objects") = a.object_count();
  root.append_attribute("interpolation") = to_string(o.interpolation).c_str();
  root.append_attribute("mode") = to_string(o.mode).c_str();
  if (o.method != BlendMethod::linear) root.append_attribute("method") = to_string(o.method).c_str();
  root.append_attribute("base") = o.base;
  root.append_attribute("coordinates") = to_string(o.coordinates).c_str();
  if (o.inbetween_path != InbetweenPath::linear)
    root.append_attribute("inbetween-path") = to_string(o.inbetween_path).c_str();  // absent: linear
  for (const std::string& name : o.names) root.append_child("object").append_attribute("name") = name.c_str();
  for (const Inbetween& b : o.inbetweens) {
    pugi::xml_node node = root.append_child("inbetween");
    node.append_attribute("object") = b.object;
    node.append_attribute("target") = b.target;
    node.append_attribute("weight") = number(b.weight).c_str();
  }
  for (const Keyframe& k : a.keys()) {
    pugi::xml_node key = root.append_child("key");
    key.append_attribute("time") = number(k.time).c_str();
    if (k.point)
      key.append_attribute("point") = (number(k.point->x()) + "," + number(k.point->y())).c_str();
    else
      key.append_attribute("weights") = number_list(k.weights).c_str();
  }
  std::ostringstream s;
  doc.save(s, "  ");
  return s.str();
}

Animation parse_settings(std::string_view text, std::string_view source) {
  const std::size_t first = text.find_first_not_of(" \t\r\n\xEF\xBB\xBF");
  if (first == std::string_view::npos) bad(source, "empty settings file");
  if (text[first] == '<') return parse_xml(text, source);
  if (text[first] == '{') return parse_json(text, source);
  bad(source, "neither XML nor JSON settings");
}

void check_applies_to(const Animation& animation, const CompatibleSet& set) {
  if (animation.object_count() != set.num_objects())
    throw InvalidInput("settings for " + std::to_string(animation.object_count()) + " objects, the set has " +
                       std::to_string(set.num_objects()));
}

}  // namespace mm
