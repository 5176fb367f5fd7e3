#pragma once
//! The fast blend engine: a set's targets stored once as float32 deltas (sparse where a target
//! moves few vertices), blended into a float32 buffer in parallel cache-sized chunks; equal to
//! blend() within float32 (the tests hold it to that).
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "multimorph/blend/blend.h"

namespace mm {

class RigidBlender;

struct BlenderOptions {
  //! mode, base, masks (baked into the stored deltas); method rigid: each set_* is a rigid blend
  //! (rigid_blend.h) written into the float32 buffer, and nothing else is stored.
  BlendOptions blend;
  //! A target that moves at most this fraction of the vertices is stored sparse (indices +
  //! values, like glTF sparse accessors); 0: always dense, 1: always sparse.
  double sparse_fraction = 0.25;
};

//! Precomputed blending of one compatible set, in float32: the base and each target's delta
//! T_i − B (computed in double, rounded once) with its mask applied, dense or sparse. Stateful:
//! it keeps the current blend and the coefficients it was made with; set_weights() costs one
//! multi-threaded, vectorized pass over the dense data when a dense target's coefficient changed,
//! and only the vertices sparse targets touch when just sparse coefficients changed. The result
//! of a sparse-only update is bit-identical to a full pass. Not thread-safe (one caller at a time).
class Blender {
 public:
  //! \throw InvalidInput for an empty set, a bad base or masks.
  explicit Blender(const CompatibleSet& set, const BlenderOptions& options = {});

  //! Blends with `weights` (#N) interpreted by options().blend. \throw InvalidInput as
  //! relative_coefficients.
  void set_weights(std::span<const double> weights);
  //! Blends with relative-form coefficients directly (#N; the base's entry is ignored).
  void set_coefficients(std::span<const double> coefficients);

  //! #V × 3 floats, x y z per vertex: the current blend (the base before any set_*).
  [[nodiscard]] std::span<const float> positions() const { return out_; }
  //! The current blend as a mesh (positions widened to double, the set's triangles).
  [[nodiscard]] TriMesh mesh() const;

  [[nodiscard]] int num_objects() const { return num_objects_; }
  [[nodiscard]] int num_vertices() const { return num_vertices_; }
  [[nodiscard]] const BlenderOptions& options() const { return options_; }
  //! Whether object i is stored sparse, and how many vertices it moves (the base: false, 0).
  [[nodiscard]] bool is_sparse(int object) const { return targets_.at(object).sparse; }
  [[nodiscard]] int moved_vertices(int object) const { return targets_.at(object).moved; }
  //! Bytes of precomputed data (base and deltas).
  [[nodiscard]] std::size_t storage_bytes() const;

 private:
  struct Target {
    bool sparse = false;
    int moved = 0;
    std::vector<float> dense;                // 3V, empty when sparse or for the base
    std::vector<std::uint32_t> indices;      // sparse: moved vertices, increasing
    std::vector<float> values;               // sparse: 3 per index
    std::vector<std::uint32_t> chunk_start;  // sparse: first entry of each chunk (+ end)
  };
  void full_pass();
  void sparse_pass();

  BlenderOptions options_;
  int num_objects_ = 0;
  int num_vertices_ = 0;
  std::vector<Tri> triangles_;
  std::vector<float> base_;      // 3V
  std::vector<Target> targets_;  // #N (the base's entry stays empty)
  std::vector<float> out_;       // 3V
  std::vector<double> current_;  // coefficients of out_ (NaN before the first set_*)
  // Vertices any sparse target touches (increasing) and the dense part of the blend there.
  std::vector<std::uint32_t> sparse_union_;
  std::vector<float> dense_at_union_;
  std::vector<std::uint32_t> union_chunk_start_;
  std::shared_ptr<const RigidBlender> rigid_;  // method rigid only
};

}  // namespace mm
