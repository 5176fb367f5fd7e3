// Pieces shared by the commands that read a compatible set and weights (moved from cmd_blend.cpp).
#include "set_input.h"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

#include "cli.h"
#include "multimorph/core/errors.h"
#include "multimorph/io/set_gltf.h"

namespace mm::cli {

namespace fs = std::filesystem;

std::vector<double> parse_point(const std::string& text, int dims, const std::string& option) {
  std::vector<double> xs;
  std::stringstream s(text);
  for (std::string part; std::getline(s, part, ',');) {
    try {
      size_t used = 0;
      const double x = std::stod(part, &used);
      while (used < part.size() && std::isspace(static_cast<unsigned char>(part[used]))) ++used;
      if (used != part.size() || !std::isfinite(x)) throw std::invalid_argument(part);
      xs.push_back(x);
    } catch (const std::exception&) {
      throw InvalidInput(option + ": '" + part + "' is not a finite number");
    }
  }
  if (static_cast<int>(xs.size()) != dims)
    throw InvalidInput(option + " expects " + std::to_string(dims) + " comma-separated numbers, got '" + text + "'");
  return xs;
}

bool is_gltf(const fs::path& p) {
  std::string ext = p.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext == ".glb" || ext == ".gltf";
}

// One set file, or mesh files that must share one connectivity (names: file stems, made unique).
CompatibleSet load_set(const std::vector<std::string>& inputs) {
  if (inputs.size() == 1 && is_gltf(inputs[0])) return read_set_glb(inputs[0]);
  std::vector<TriMesh> meshes;
  for (const std::string& file : inputs) meshes.push_back(load_mesh(file));
  CompatibleSet set;
  try {
    set = make_compatible_set(meshes, inputs);  // labels: the files as given, for the message
  } catch (const InvalidInput& e) {
    throw TopologyError(e.what());  // not the caller's syntax: the meshes do not suit blending
  }
  std::map<std::string, int> used;
  for (size_t i = 0; i < inputs.size(); ++i) {
    std::string name = fs::path(inputs[i]).stem().string();
    if (const int k = ++used[name]; k > 1) name += "_" + std::to_string(k);
    set.names[i] = name;
  }
  return set;
}

std::string fmt(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", x);
  return buf;
}

std::string point_text(const std::vector<double>& p) {
  std::string s = "(";
  for (size_t i = 0; i < p.size(); ++i) s += (i ? ", " : "") + fmt(p[i]);
  return s + ")";
}

}  // namespace mm::cli
