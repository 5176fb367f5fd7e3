// glTF 2.0 static mesh through tinygltf (the Debian shared library: no TINYGLTF_IMPLEMENTATION).
#include <tiny_gltf.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <span>
#include <sstream>
#include <vector>

#include "multimorph/core/errors.h"
#include "multimorph/io/atomic_file.h"
#include "multimorph/io/detail/writers.h"

namespace mm::detail {

namespace {

// The mesh glTF stores when it has normals: vertex v keeps its number with the normal of its
// first corner; each other normal met at v gets a copy of v, appended. `normal_of` is filled
// with the normal index of every vertex written.
TriMesh split_by_normal(const TriMesh& mesh, const IndexedNormals& normals, std::vector<int>& normal_of) {
  TriMesh split = mesh;
  normal_of.assign(mesh.positions.size(), -1);
  std::vector<int> next_copy(mesh.positions.size(), -1);
  for (std::size_t c = 0; c < normals.corner.size(); ++c) {
    int& corner = split.triangles[c / 3][c % 3];
    const int n = normals.corner[c];
    int w = corner;
    while (normal_of[w] != -1 && normal_of[w] != n) {
      if (next_copy[w] == -1) {
        next_copy[w] = split.num_vertices();
        split.positions.push_back(mesh.positions[corner]);
        normal_of.push_back(-1);
        next_copy.push_back(-1);
      }
      w = next_copy[w];
    }
    normal_of[w] = n;
    corner = w;
  }
  for (int& n : normal_of)
    if (n == -1) n = 0;  // an unused vertex: any unit normal will do
  return split;
}

// `bytes` bytes of buffer 0 from `offset`.
tinygltf::BufferView buffer_view(std::size_t offset, std::size_t bytes, int target) {
  tinygltf::BufferView view;
  view.buffer = 0;
  view.byteOffset = offset;
  view.byteLength = bytes;
  view.target = target;
  return view;
}

tinygltf::Accessor accessor(int view, int component_type, int type, std::size_t count) {
  tinygltf::Accessor a;
  a.bufferView = view;
  a.componentType = component_type;
  a.type = type;
  a.count = count;
  return a;
}

}  // namespace

void encode_gltf(ByteSink& out, const std::string& name, std::span<const GltfMesh> entries, bool binary) {
  tinygltf::Model model;
  model.asset.version = "2.0";
  model.asset.generator = "multimorph";
  model.buffers.emplace_back();
  std::vector<unsigned char>& data = model.buffers[0].data;
  tinygltf::Scene scene;

  for (const GltfMesh& entry : entries) {
    const TriMesh& input = entry.mesh;
    const IndexedNormals* normals = entry.normals;
    if (input.positions.empty() || input.triangles.empty()) {
      throw IoError(name + ": glTF cannot hold an empty mesh (accessor counts must be at least 1)");
    }
    std::vector<int> normal_of;
    const TriMesh split = normals != nullptr ? split_by_normal(input, *normals, normal_of) : TriMesh{};
    const TriMesh& mesh = normals != nullptr ? split : input;
    const std::size_t nv = mesh.positions.size();
    const std::size_t ni = 3 * mesh.triangles.size();

    // Per mesh: positions first (12 bytes each keeps everything 4-aligned), normals, then indices.
    std::vector<float> xyz(3 * nv);
    std::vector<double> lo(3, std::numeric_limits<double>::infinity());
    std::vector<double> hi(3, -std::numeric_limits<double>::infinity());
    for (std::size_t v = 0; v < nv; ++v) {
      for (int k = 0; k < 3; ++k) {
        const float x = static_cast<float>(mesh.positions[v][k]);
        if (!std::isfinite(x)) {
          throw IoError(name + ": vertex " + std::to_string(v) +
                        " is not finite in float32; glTF needs finite positions");
        }
        xyz[3 * v + k] = x;
        lo[k] = std::min(lo[k], static_cast<double>(x));  // min/max of the stored float values
        hi[k] = std::max(hi[k], static_cast<double>(x));
      }
    }
    std::vector<float> nxyz(normals != nullptr ? 3 * nv : 0);
    for (std::size_t v = 0; v < nxyz.size() / 3; ++v)
      for (int k = 0; k < 3; ++k) nxyz[3 * v + k] = static_cast<float>(normals->normals[normal_of[v]][k]);
    const std::size_t position_bytes = xyz.size() * sizeof(float);
    const std::size_t normal_bytes = nxyz.size() * sizeof(float);
    const std::size_t index_bytes = ni * sizeof(std::uint32_t);

    const std::size_t at = data.size();
    data.resize(at + position_bytes + normal_bytes + index_bytes);
    std::memcpy(data.data() + at, xyz.data(), position_bytes);
    if (normal_bytes > 0) std::memcpy(data.data() + at + position_bytes, nxyz.data(), normal_bytes);
    std::uint32_t* indices = reinterpret_cast<std::uint32_t*>(data.data() + at + position_bytes + normal_bytes);
    for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
      for (int k = 0; k < 3; ++k) indices[3 * f + k] = static_cast<std::uint32_t>(mesh.triangles[f][k]);
    }

    const int view = static_cast<int>(model.bufferViews.size());
    const int first = static_cast<int>(model.accessors.size());
    model.bufferViews.push_back(buffer_view(at, position_bytes, TINYGLTF_TARGET_ARRAY_BUFFER));
    model.bufferViews.push_back(
        buffer_view(at + position_bytes + normal_bytes, index_bytes, TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER));
    tinygltf::Accessor positions = accessor(view, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, nv);
    positions.minValues = lo;
    positions.maxValues = hi;
    model.accessors.push_back(positions);
    model.accessors.push_back(accessor(view + 1, TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, TINYGLTF_TYPE_SCALAR, ni));

    tinygltf::Primitive primitive;
    primitive.attributes["POSITION"] = first;
    primitive.indices = first + 1;
    if (normal_bytes > 0) {
      model.bufferViews.push_back(buffer_view(at + position_bytes, normal_bytes, TINYGLTF_TARGET_ARRAY_BUFFER));
      model.accessors.push_back(accessor(view + 2, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, nv));
      primitive.attributes["NORMAL"] = first + 2;
    }
    primitive.mode = TINYGLTF_MODE_TRIANGLES;
    tinygltf::Mesh gltf_mesh;
    gltf_mesh.name = entry.mesh_name;
    gltf_mesh.primitives.push_back(primitive);
    model.meshes.push_back(std::move(gltf_mesh));

    tinygltf::Node node;
    node.name = entry.node_name;
    node.mesh = static_cast<int>(model.meshes.size()) - 1;
    scene.nodes.push_back(static_cast<int>(model.nodes.size()));
    model.nodes.push_back(node);
  }
  model.scenes.push_back(scene);
  model.defaultScene = 0;

  std::ostringstream stream;
  tinygltf::TinyGLTF writer;
  if (!writer.WriteGltfSceneToStream(&model, stream, /*prettyPrint=*/!binary, binary) || !stream) {
    throw IoError(name + ": tinygltf could not serialize the mesh");
  }
  out.write(stream.view());
}

}  // namespace mm::detail
