#include "multimorph/io/read_set.h"

#include <cctype>

#include "multimorph/core/errors.h"
#include "multimorph/io/set_gltf.h"

namespace mm {

namespace fs = std::filesystem;

bool is_set_file(const fs::path& path) {
  std::string ext = path.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext == ".glb" || ext == ".gltf";
}

CompatibleSet read_set(const std::vector<fs::path>& inputs, const ReadOptions& options,
                       std::vector<std::string>* notes) {
  if (inputs.empty()) throw InvalidInput("read_set: no input files");
  if (inputs.size() == 1 && is_set_file(inputs[0])) return read_set_glb(inputs[0]);
  std::vector<TriMesh> meshes;
  std::vector<std::string> labels, stems;
  for (const fs::path& file : inputs) {
    ReadInfo info;
    meshes.push_back(read_mesh(file, &info, options));
    if (notes)
      for (const std::string& note : info.notes) notes->push_back(file.string() + ": " + note);
    labels.push_back(file.string());
    stems.push_back(file.stem().string());
  }
  CompatibleSet set;
  try {
    set = make_compatible_set(meshes, labels);  // labels: the files as given, for the message
  } catch (const InvalidInput& e) {
    throw TopologyError(e.what());  // not the caller's syntax: the meshes do not suit blending
  }
  set.names = unique_names(stems);
  return set;
}

}  // namespace mm
