// Every format Assimp imports: the scene is triangulated, transformed into world space and
// merged into one mesh; Assimp splits vertices by normal / UV, so exact duplicates are welded.
#include <assimp/Importer.hpp>
#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <cctype>

#include "multimorph/core/weld.h"
#include "multimorph/io/detail/readers.h"

namespace mm::detail {
namespace {

constexpr unsigned kSteps = aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_PreTransformVertices;

void configure(Assimp::Importer& importer) {
  // Formats with a skeleton but no mesh would otherwise get a made-up bone mesh.
  importer.SetPropertyBool(AI_CONFIG_IMPORT_NO_SKELETON_MESHES, true);
}

std::string one_line(std::string s) {
  std::replace_if(s.begin(), s.end(), [](char c) { return c == '\n' || c == '\r'; }, ' ');
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s.empty() ? "Assimp could not read it" : s;
}

TriMesh scene_to_mesh(const aiScene* scene, ReadInfo& info) {
  TriMesh mesh;
  int merged = 0;
  std::size_t skipped = 0;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* part = scene->mMeshes[m];
    if (part == nullptr || part->mVertices == nullptr || part->mFaces == nullptr) continue;
    const std::size_t base = mesh.positions.size();
    const unsigned nv = part->mNumVertices;
    bool any = false;
    for (unsigned f = 0; f < part->mNumFaces; ++f) {
      const aiFace& face = part->mFaces[f];
      if (face.mNumIndices != 3 || face.mIndices == nullptr) {
        ++skipped;  // points and lines
        continue;
      }
      for (int k = 0; k < 3; ++k) {
        if (face.mIndices[k] >= nv) {
          fail("mesh " + std::to_string(m + 1) + " face " + std::to_string(f + 1) + " references vertex " +
               std::to_string(face.mIndices[k]) + " of " + std::to_string(nv));
        }
      }
      mesh.triangles.push_back({static_cast<int>(base + face.mIndices[0]), static_cast<int>(base + face.mIndices[1]),
                                static_cast<int>(base + face.mIndices[2])});
      any = true;
    }
    if (!any) continue;
    ++merged;
    mesh.positions.reserve(base + nv);
    for (unsigned v = 0; v < nv; ++v) {
      const aiVector3D& x = part->mVertices[v];
      mesh.positions.emplace_back(x.x, x.y, x.z);
    }
  }
  info.meshes_merged = merged;
  if (merged > 1) info.notes.push_back("merged " + std::to_string(merged) + " meshes");
  if (skipped > 0) info.notes.push_back("skipped " + std::to_string(skipped) + " point and line primitives");
  info.notes.push_back("read by Assimp");
  info.welded_vertices += weld_vertices(mesh, 0.0).merged_vertices;
  return mesh;
}

std::string extension_of(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  if (!ext.empty()) ext.erase(0, 1);
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

}  // namespace

TriMesh read_assimp_file(const std::filesystem::path& path, ReadInfo& info) {
  Assimp::Importer importer;
  configure(importer);
  const aiScene* scene = importer.ReadFile(path.string(), kSteps);
  if (scene == nullptr) fail(one_line(importer.GetErrorString()));
  info.format = extension_of(path);
  return scene_to_mesh(scene, info);
}

TriMesh read_assimp_memory(std::span<const std::byte> bytes, std::string_view hint, ReadInfo& info) {
  if (bytes.empty()) fail("no data");
  Assimp::Importer importer;
  configure(importer);
  const aiScene* scene = importer.ReadFileFromMemory(bytes.data(), bytes.size(), kSteps, std::string(hint).c_str());
  if (scene == nullptr) fail(one_line(importer.GetErrorString()));
  info.format = hint.empty() ? "unknown" : std::string(hint);
  return scene_to_mesh(scene, info);
}

std::vector<std::string> assimp_extensions() {
  static const std::vector<std::string> extensions = [] {
  Assimp::Importer importer;
  std::string list;  // "*.3ds;*.obj;..."
  importer.GetExtensionList(list);
  std::vector<std::string> out;
  std::size_t pos = 0;
  while (pos < list.size()) {
    std::size_t end = list.find(';', pos);
    if (end == std::string::npos) end = list.size();
    std::string ext = list.substr(pos, end - pos);
    if (ext.rfind("*.", 0) == 0) ext.erase(0, 2);
    for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (!ext.empty()) out.push_back(ext);
    pos = end + 1;
  }
  return out;
  }();
  return extensions;
}

}  // namespace mm::detail
