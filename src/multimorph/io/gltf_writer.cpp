// glTF 2.0 static mesh through tinygltf (the Debian shared library: no TINYGLTF_IMPLEMENTATION).
#include <tiny_gltf.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>

#include "multimorph/core/errors.h"
#include "multimorph/io/atomic_file.h"
#include "multimorph/io/detail/writers.h"

namespace mm::detail {

void write_gltf(const std::filesystem::path& path, const TriMesh& mesh, bool binary) {
  if (mesh.positions.empty() || mesh.triangles.empty()) {
    throw IoError(path.string() + ": glTF cannot hold an empty mesh (accessor counts must be at least 1)");
  }
  const std::size_t nv = mesh.positions.size();
  const std::size_t ni = 3 * mesh.triangles.size();

  // Positions first (12 bytes each keeps the indices 4-aligned), then indices.
  std::vector<float> xyz(3 * nv);
  std::vector<double> lo(3, std::numeric_limits<double>::infinity());
  std::vector<double> hi(3, -std::numeric_limits<double>::infinity());
  for (std::size_t v = 0; v < nv; ++v) {
    for (int k = 0; k < 3; ++k) {
      const float x = static_cast<float>(mesh.positions[v][k]);
      if (!std::isfinite(x)) {
        throw IoError(path.string() + ": vertex " + std::to_string(v) + " is not finite in float32; glTF needs finite positions");
      }
      xyz[3 * v + k] = x;
      lo[k] = std::min(lo[k], static_cast<double>(x));  // min/max of the stored float values
      hi[k] = std::max(hi[k], static_cast<double>(x));
    }
  }
  const std::size_t position_bytes = xyz.size() * sizeof(float);
  const std::size_t index_bytes = ni * sizeof(std::uint32_t);

  tinygltf::Model model;
  model.asset.version = "2.0";
  model.asset.generator = "multimorph";

  tinygltf::Buffer buffer;
  buffer.data.resize(position_bytes + index_bytes);
  std::memcpy(buffer.data.data(), xyz.data(), position_bytes);
  std::uint32_t* indices = reinterpret_cast<std::uint32_t*>(buffer.data.data() + position_bytes);
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
    for (int k = 0; k < 3; ++k) indices[3 * f + k] = static_cast<std::uint32_t>(mesh.triangles[f][k]);
  }
  model.buffers.push_back(std::move(buffer));

  tinygltf::BufferView positions_view;
  positions_view.buffer = 0;
  positions_view.byteOffset = 0;
  positions_view.byteLength = position_bytes;
  positions_view.target = TINYGLTF_TARGET_ARRAY_BUFFER;
  tinygltf::BufferView indices_view;
  indices_view.buffer = 0;
  indices_view.byteOffset = position_bytes;
  indices_view.byteLength = index_bytes;
  indices_view.target = TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER;
  model.bufferViews = {positions_view, indices_view};

  tinygltf::Accessor positions;
  positions.bufferView = 0;
  positions.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
  positions.type = TINYGLTF_TYPE_VEC3;
  positions.count = nv;
  positions.minValues = lo;
  positions.maxValues = hi;
  tinygltf::Accessor index_accessor;
  index_accessor.bufferView = 1;
  index_accessor.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
  index_accessor.type = TINYGLTF_TYPE_SCALAR;
  index_accessor.count = ni;
  model.accessors = {positions, index_accessor};

  tinygltf::Primitive primitive;
  primitive.attributes["POSITION"] = 0;
  primitive.indices = 1;
  primitive.mode = TINYGLTF_MODE_TRIANGLES;
  tinygltf::Mesh gltf_mesh;
  gltf_mesh.name = path.stem().string();
  gltf_mesh.primitives.push_back(primitive);
  model.meshes.push_back(std::move(gltf_mesh));

  tinygltf::Node node;
  node.mesh = 0;
  model.nodes.push_back(node);
  tinygltf::Scene scene;
  scene.nodes.push_back(0);
  model.scenes.push_back(scene);
  model.defaultScene = 0;

  std::ostringstream stream;
  tinygltf::TinyGLTF writer;
  if (!writer.WriteGltfSceneToStream(&model, stream, /*prettyPrint=*/!binary, binary) || !stream) {
    throw IoError(path.string() + ": tinygltf could not serialize the mesh");
  }
  write_file_atomically(path, stream.view());
}

}  // namespace mm::detail
