// The compatible set as glTF 2.0 morph targets, through tinygltf (Debian's compiled library).
#include "multimorph/io/set_gltf.h"

#include <tiny_gltf.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>

#include "multimorph/core/errors.h"
#include "multimorph/io/atomic_file.h"
#include "multimorph/io/detail/readers.h"

namespace mm {
namespace {

// ---- writing ----------------------------------------------------------------------------------

struct MinMax {
  std::vector<double> lo = std::vector<double>(3, std::numeric_limits<double>::infinity());
  std::vector<double> hi = std::vector<double>(3, -std::numeric_limits<double>::infinity());
  void add(const float* xyz) {
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], static_cast<double>(xyz[k]));
      hi[k] = std::max(hi[k], static_cast<double>(xyz[k]));
    }
  }
};

class BufferBuilder {
 public:
  explicit BufferBuilder(tinygltf::Model& model) : model_(model) {}
  //! Appends bytes (4-aligned) as a new buffer view; returns its index.
  int add_view(const void* data, std::size_t bytes, int target) {
    auto& buf = model_.buffers[0].data;
    const std::size_t offset = buf.size();
    buf.resize(offset + bytes);
    std::memcpy(buf.data() + offset, data, bytes);
    buf.resize((buf.size() + 3) & ~std::size_t{3}, 0);
    tinygltf::BufferView view;
    view.buffer = 0;
    view.byteOffset = offset;
    view.byteLength = bytes;
    view.target = target;
    model_.bufferViews.push_back(view);
    return static_cast<int>(model_.bufferViews.size()) - 1;
  }

 private:
  tinygltf::Model& model_;
};

int add_accessor(tinygltf::Model& model, tinygltf::Accessor accessor) {
  model.accessors.push_back(std::move(accessor));
  return static_cast<int>(model.accessors.size()) - 1;
}

tinygltf::Value string_array(const std::vector<std::string>& strings) {
  tinygltf::Value::Array a;
  for (const std::string& s : strings) a.emplace_back(s);
  return tinygltf::Value(std::move(a));
}

// ---- reading ----------------------------------------------------------------------------------

[[noreturn]] void bad(const std::filesystem::path& path, const std::string& what) {
  throw IoError(path.string() + ": " + what);
}

// Bytes of one accessor element from a buffer view, bounds-checked.
struct ViewReader {
  const unsigned char* data = nullptr;
  std::size_t stride = 0;
};

ViewReader view_reader(const std::filesystem::path& path, const tinygltf::Model& model, int view_index,
                       std::size_t byte_offset, std::size_t count, std::size_t element_bytes, bool allow_stride,
                       const std::string& what) {
  if (view_index < 0 || view_index >= static_cast<int>(model.bufferViews.size()))
    bad(path, what + ": buffer view " + std::to_string(view_index) + " does not exist");
  const tinygltf::BufferView& view = model.bufferViews[view_index];
  if (view.buffer < 0 || view.buffer >= static_cast<int>(model.buffers.size()))
    bad(path, what + ": buffer " + std::to_string(view.buffer) + " does not exist");
  const auto& buf = model.buffers[view.buffer].data;
  const std::size_t stride = (allow_stride && view.byteStride != 0) ? view.byteStride : element_bytes;
  if (stride < element_bytes)
    bad(path, what + ": byte stride " + std::to_string(stride) + " is smaller than an element");
  const std::size_t need = count == 0 ? 0 : byte_offset + (count - 1) * stride + element_bytes;
  if (view.byteOffset > buf.size() || view.byteLength > buf.size() - view.byteOffset || need > view.byteLength)
    bad(path, what + ": data runs past the end of its buffer");
  return {buf.data() + view.byteOffset + byte_offset, stride};
}

std::uint32_t read_index(const unsigned char* p, int component_type) {
  switch (component_type) {
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return *p;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
      std::uint16_t x;
      std::memcpy(&x, p, 2);
      return x;
    }
    default: {
      std::uint32_t x;
      std::memcpy(&x, p, 4);
      return x;
    }
  }
}

std::size_t index_size(const std::filesystem::path& path, int component_type, const std::string& what) {
  switch (component_type) {
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return 1;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
      return 2;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
      return 4;
    default:
      bad(path, what + ": indices must be unsigned byte, short or int");
  }
}

// A float VEC3 accessor, dense or sparse (sparse values replace the dense ones or zeros).
// `max_count` bounds the element count before anything is allocated (a corrupt count must give
// an IoError, not an allocation failure).
std::vector<Vec3> read_vec3(const std::filesystem::path& path, const tinygltf::Model& model, int accessor_index,
                            const std::string& what, std::size_t max_count) {
  if (accessor_index < 0 || accessor_index >= static_cast<int>(model.accessors.size()))
    bad(path, what + ": accessor " + std::to_string(accessor_index) + " does not exist");
  const tinygltf::Accessor& a = model.accessors[accessor_index];
  if (a.type != TINYGLTF_TYPE_VEC3 || a.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT || a.normalized)
    bad(path, what + ": positions must be float32 VEC3 (quantized positions are not supported)");
  if (a.count > max_count) bad(path, what + ": implausible vertex count " + std::to_string(a.count));
  std::vector<Vec3> out(a.count, Vec3::Zero());
  auto get = [](const unsigned char* p) {
    float xyz[3];
    std::memcpy(xyz, p, sizeof xyz);
    return Vec3(xyz[0], xyz[1], xyz[2]);
  };
  if (a.bufferView >= 0) {
    const ViewReader r = view_reader(path, model, a.bufferView, a.byteOffset, a.count, 12, true, what);
    for (std::size_t v = 0; v < a.count; ++v) out[v] = get(r.data + v * r.stride);
  }
  if (a.sparse.isSparse) {
    const std::size_t k = static_cast<std::size_t>(std::max(0, a.sparse.count));
    const std::size_t isize = index_size(path, a.sparse.indices.componentType, what + " (sparse)");
    const ViewReader ir = view_reader(path, model, a.sparse.indices.bufferView,
                                      static_cast<std::size_t>(std::max(0, a.sparse.indices.byteOffset)), k, isize,
                                      false, what + " (sparse indices)");
    const ViewReader vr = view_reader(path, model, a.sparse.values.bufferView,
                                      static_cast<std::size_t>(std::max(0, a.sparse.values.byteOffset)), k, 12, false,
                                      what + " (sparse values)");
    for (std::size_t e = 0; e < k; ++e) {
      const std::uint32_t v = read_index(ir.data + e * isize, a.sparse.indices.componentType);
      if (v >= a.count) bad(path, what + ": sparse index " + std::to_string(v) + " out of range");
      out[v] = get(vr.data + 12 * e);
    }
  }
  for (std::size_t v = 0; v < out.size(); ++v)
    if (!out[v].allFinite()) bad(path, what + ": vertex " + std::to_string(v) + " is not finite");
  return out;
}

// Value::Get asserts on the wrong type: look before.
const tinygltf::Value& member(const tinygltf::Value& v, const std::string& key) {
  static const tinygltf::Value null_value;
  return v.IsObject() && v.Has(key) ? v.Get(key) : null_value;
}

std::string string_or(const tinygltf::Value& v, const std::string& fallback) {
  return v.IsString() && !v.Get<std::string>().empty() ? v.Get<std::string>() : fallback;
}

// The set as glTF binary bytes; `name` (the file, or "encode_set_glb") starts every message.
std::string encode(const CompatibleSet& set, const SetGlbOptions& options, const std::string& name) {
  const int n = set.num_objects();
  if (n == 0) throw InvalidInput(name + ": a set needs at least one object");
  const std::size_t nv = static_cast<std::size_t>(set.num_vertices());
  if (nv == 0 || set.triangles.empty()) throw InvalidInput(name + ": glTF cannot hold an empty mesh");
  for (const auto& s : set.shapes)
    if (s.size() != nv) throw InvalidInput(name + ": the set's shapes have different vertex counts");
  for (const Tri& t : set.triangles)
    for (int v : t)
      if (v < 0 || static_cast<std::size_t>(v) >= nv) throw InvalidInput(name + ": triangle index out of range");

  tinygltf::Model model;
  model.asset.version = "2.0";
  model.asset.generator = "multimorph";
  std::vector<std::string> names = set.names;
  names.resize(n);
  for (int i = 0; i < n; ++i)
    if (names[i].empty()) names[i] = i == 0 ? "base" : "target" + std::to_string(i);
  tinygltf::Value::Object mm;
  mm["version"] = tinygltf::Value(1);
  mm["objects"] = string_array(names);
  tinygltf::Value::Object asset_extras;
  asset_extras["multimorph"] = tinygltf::Value(std::move(mm));
  model.asset.extras = tinygltf::Value(std::move(asset_extras));
  model.buffers.emplace_back();
  BufferBuilder buffers(model);

  const auto& B = set.shapes[0];
  std::vector<float> base(3 * nv);
  MinMax base_box;
  for (std::size_t v = 0; v < nv; ++v) {
    for (int k = 0; k < 3; ++k) {
      base[3 * v + k] = static_cast<float>(B[v][k]);
      if (!std::isfinite(base[3 * v + k]))
        throw IoError(name + ": vertex " + std::to_string(v) + " of " + names[0] + " is not finite in float32");
    }
    base_box.add(&base[3 * v]);
  }
  tinygltf::Accessor pos;
  pos.bufferView = buffers.add_view(base.data(), base.size() * sizeof(float), TINYGLTF_TARGET_ARRAY_BUFFER);
  pos.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
  pos.type = TINYGLTF_TYPE_VEC3;
  pos.count = nv;
  pos.minValues = base_box.lo;
  pos.maxValues = base_box.hi;

  std::vector<std::uint32_t> indices;
  indices.reserve(3 * set.triangles.size());
  for (const Tri& t : set.triangles)
    for (int v : t) indices.push_back(static_cast<std::uint32_t>(v));
  tinygltf::Accessor idx;
  idx.bufferView = buffers.add_view(indices.data(), indices.size() * 4, TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
  idx.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
  idx.type = TINYGLTF_TYPE_SCALAR;
  idx.count = indices.size();

  tinygltf::Primitive primitive;
  primitive.mode = TINYGLTF_MODE_TRIANGLES;
  primitive.attributes["POSITION"] = add_accessor(model, pos);
  primitive.indices = add_accessor(model, idx);

  std::vector<float> delta(3 * nv);
  for (int i = 1; i < n; ++i) {
    const auto& T = set.shapes[i];
    MinMax box;
    std::vector<std::uint32_t> moved;
    for (std::size_t v = 0; v < nv; ++v) {
      for (int k = 0; k < 3; ++k) {
        delta[3 * v + k] = static_cast<float>(T[v][k] - B[v][k]);  // in double, rounded once
        if (!std::isfinite(delta[3 * v + k]))
          throw IoError(name + ": vertex " + std::to_string(v) + " of " + names[i] + " is not finite in float32");
      }
      box.add(&delta[3 * v]);
      if (delta[3 * v] != 0.0f || delta[3 * v + 1] != 0.0f || delta[3 * v + 2] != 0.0f)
        moved.push_back(static_cast<std::uint32_t>(v));
    }
    tinygltf::Accessor target;
    target.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
    target.type = TINYGLTF_TYPE_VEC3;
    target.count = nv;
    target.minValues = box.lo;
    target.maxValues = box.hi;
    // Sparse costs 16 bytes per moved vertex, dense 12 per vertex.
    const bool sparse = options.sparse_targets && 16 * moved.size() < 12 * nv;
    if (!sparse) {
      target.bufferView = buffers.add_view(delta.data(), delta.size() * sizeof(float), TINYGLTF_TARGET_ARRAY_BUFFER);
    } else if (!moved.empty()) {  // no bufferView: zeros, overridden by the sparse entries
      std::vector<float> values;
      values.reserve(3 * moved.size());
      for (std::uint32_t v : moved) values.insert(values.end(), {delta[3 * v], delta[3 * v + 1], delta[3 * v + 2]});
      target.sparse.isSparse = true;
      target.sparse.count = static_cast<int>(moved.size());
      target.sparse.indices.bufferView = buffers.add_view(moved.data(), moved.size() * 4, 0);
      target.sparse.indices.byteOffset = 0;
      target.sparse.indices.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
      target.sparse.values.bufferView = buffers.add_view(values.data(), values.size() * sizeof(float), 0);
      target.sparse.values.byteOffset = 0;
    }  // else: a target equal to the base, all zeros (no bufferView, no sparse)
    primitive.targets.push_back({{"POSITION", add_accessor(model, target)}});
  }

  tinygltf::Mesh mesh;
  mesh.name = names[0];
  mesh.primitives.push_back(primitive);
  if (n > 1) {
    mesh.weights.assign(n - 1, 0.0);
    tinygltf::Value::Object extras;
    extras["targetNames"] = string_array(std::vector<std::string>(names.begin() + 1, names.end()));
    mesh.extras = tinygltf::Value(std::move(extras));
  }
  model.meshes.push_back(std::move(mesh));
  tinygltf::Node node;
  node.name = names[0];
  node.mesh = 0;
  model.nodes.push_back(node);
  tinygltf::Scene scene;
  scene.nodes.push_back(0);
  model.scenes.push_back(scene);
  model.defaultScene = 0;

  std::ostringstream stream;
  tinygltf::TinyGLTF writer;
  if (!writer.WriteGltfSceneToStream(&model, stream, /*prettyPrint=*/false, /*writeBinary=*/true) || !stream)
    throw IoError(name + ": tinygltf could not serialize the set");
  return std::move(stream).str();
}

}  // namespace

std::string encode_set_glb(const CompatibleSet& set, const SetGlbOptions& options) {
  return encode(set, options, "encode_set_glb");
}

void write_set_glb(const std::filesystem::path& path, const CompatibleSet& set, const SetGlbOptions& options) {
  write_file_atomically(path, encode(set, options, path.string()));
}

CompatibleSet read_set_glb(const std::filesystem::path& path, std::string* file_bytes) {
  const detail::FileBytes file = detail::read_file(path);  // one read, no copies
  CompatibleSet set = decode_set_glb(file.view(), path.string(), path.parent_path().string());
  if (file_bytes != nullptr) file_bytes->assign(file.view());
  return set;
}

CompatibleSet decode_set_glb(std::string_view bytes, std::string_view name_for_errors, const std::string& base_dir) {
  const std::filesystem::path path(name_for_errors);
  if (bytes.empty()) bad(path, "empty file");
  if (bytes.size() > std::numeric_limits<unsigned int>::max()) bad(path, "file too large for glTF");

  tinygltf::Model model;
  tinygltf::TinyGLTF loader;
  // A set needs no images: they are left undecoded (tinygltf's stb_image overreads the heap on
  // malformed ones; found by fuzz_parse_set_glb).
  loader.SetImageLoader([](tinygltf::Image*, int, std::string*, std::string*, int, int, const unsigned char*, int,
                           void*) { return true; },
                        nullptr);
  std::string err, warn;
  bool ok = false;
  const auto* data = reinterpret_cast<const unsigned char*>(bytes.data());
  if (bytes.compare(0, 4, "glTF") == 0) {
    ok = loader.LoadBinaryFromMemory(&model, &err, &warn, data, static_cast<unsigned int>(bytes.size()), base_dir);
  } else if (bytes.find_first_not_of(" \t\r\n") != std::string::npos &&
             bytes[bytes.find_first_not_of(" \t\r\n")] == '{') {
    ok = loader.LoadASCIIFromString(&model, &err, &warn, bytes.data(), static_cast<unsigned int>(bytes.size()),
                                    base_dir);
  } else {
    bad(path, "not a glTF file (neither a .glb binary nor .gltf JSON)");
  }
  if (!ok) {
    while (!err.empty() && (err.back() == '\n' || err.back() == '\r')) err.pop_back();
    for (char& c : err)
      if (c == '\n' || c == '\r') c = ' ';
    bad(path, "malformed glTF: " + (err.empty() ? std::string("tinygltf refused it") : err));
  }
  if (model.meshes.size() != 1)
    bad(path, "expected one mesh (a compatible set), found " + std::to_string(model.meshes.size()));
  const tinygltf::Mesh& mesh = model.meshes[0];
  if (mesh.primitives.size() != 1)
    bad(path, "expected one primitive in the mesh, found " + std::to_string(mesh.primitives.size()));
  const tinygltf::Primitive& prim = mesh.primitives[0];
  if (prim.mode != TINYGLTF_MODE_TRIANGLES && prim.mode != -1) bad(path, "the primitive is not a triangle list");
  const auto pos_it = prim.attributes.find("POSITION");
  if (pos_it == prim.attributes.end()) bad(path, "the primitive has no POSITION");

  CompatibleSet set;
  set.shapes.push_back(read_vec3(path, model, pos_it->second, "POSITION", bytes.size()));
  const std::size_t nv = set.shapes[0].size();
  if (nv == 0) bad(path, "the mesh has no vertices");

  if (prim.indices >= 0) {
    if (prim.indices >= static_cast<int>(model.accessors.size())) bad(path, "index accessor does not exist");
    const tinygltf::Accessor& a = model.accessors[prim.indices];
    if (a.type != TINYGLTF_TYPE_SCALAR || a.sparse.isSparse || a.bufferView < 0)
      bad(path, "indices must be a plain scalar accessor");
    const std::size_t isize = index_size(path, a.componentType, "indices");
    if (a.count % 3 != 0 || a.count == 0)
      bad(path, "index count " + std::to_string(a.count) + " is not a positive multiple of 3");
    const ViewReader r = view_reader(path, model, a.bufferView, a.byteOffset, a.count, isize, true, "indices");
    set.triangles.reserve(a.count / 3);
    for (std::size_t f = 0; f < a.count / 3; ++f) {
      Tri t;
      for (int k = 0; k < 3; ++k) {
        const std::uint32_t v = read_index(r.data + (3 * f + k) * r.stride, a.componentType);
        if (v >= nv) bad(path, "index " + std::to_string(v) + " out of range (" + std::to_string(nv) + " vertices)");
        t[k] = static_cast<int>(v);
      }
      set.triangles.push_back(t);
    }
  } else {
    if (nv % 3 != 0) bad(path, "a non-indexed triangle list needs a multiple of 3 vertices");
    for (std::size_t f = 0; f < nv / 3; ++f)
      set.triangles.push_back({static_cast<int>(3 * f), static_cast<int>(3 * f + 1), static_cast<int>(3 * f + 2)});
  }

  for (std::size_t i = 0; i < prim.targets.size(); ++i) {
    const std::string what = "morph target " + std::to_string(i);
    const auto it = prim.targets[i].find("POSITION");
    if (it == prim.targets[i].end()) bad(path, what + " has no POSITION");
    const int ai = it->second;
    if (ai >= 0 && ai < static_cast<int>(model.accessors.size()) && model.accessors[ai].count != nv)
      bad(path,
          what + " has " + std::to_string(model.accessors[ai].count) + " vertices, the base " + std::to_string(nv));
    std::vector<Vec3> shape = read_vec3(path, model, ai, what, nv);
    for (std::size_t v = 0; v < nv; ++v) shape[v] += set.shapes[0][v];
    set.shapes.push_back(std::move(shape));
  }

  // Names: our own list, else the glTF conventions, else defaults.
  const std::size_t n = set.shapes.size();
  std::vector<std::string> names(n);
  const tinygltf::Value& ours = member(member(model.asset.extras, "multimorph"), "objects");
  if (ours.IsArray() && ours.ArrayLen() == n) {
    for (std::size_t i = 0; i < n; ++i) names[i] = string_or(ours.Get(static_cast<int>(i)), "");
  }
  if (names[0].empty()) {
    for (const tinygltf::Node& node : model.nodes)
      if (node.mesh == 0 && !node.name.empty()) {
        names[0] = node.name;
        break;
      }
    if (names[0].empty()) names[0] = mesh.name.empty() ? "base" : mesh.name;
  }
  const tinygltf::Value& target_names = member(mesh.extras, "targetNames");
  for (std::size_t i = 1; i < n; ++i) {
    if (!names[i].empty()) continue;
    if (target_names.IsArray() && target_names.ArrayLen() == n - 1)
      names[i] = string_or(target_names.Get(static_cast<int>(i - 1)), "");
    if (names[i].empty()) names[i] = "target" + std::to_string(i);
  }
  set.names = std::move(names);
  return set;
}

}  // namespace mm
