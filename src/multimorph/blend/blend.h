#pragma once
//! Weight interpretation (REFERENCE §5): relative to a base (eq. 5.2.1), weighted average
//! (eq. 8.2.1) and plain mean, exact in double (blend) and fast in float32 (Blender), with
//! optional per-target vertex masks.
//!
//! Every mode is an affine combination of the objects, so every mode is evaluated in the relative
//! form M = B + Σ_{i≠b} c_i (T_i − B) with coefficients c from relative_coefficients(); masks
//! scale a target's coefficient per vertex: M(v) = B(v) + Σ_{i≠b} c_i m_i(v) (T_i(v) − B(v)).
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "multimorph/core/compatible_set.h"
#include "multimorph/core/tri_mesh.h"

namespace mm {

enum class BlendMode {
  relative,  //!< eq. 5.2.1: M = B + Σ_{i≠b} w_i (T_i − B); the base's own weight is ignored
  average,   //!< eq. 8.2.1: M = Σ w_i T_i / Σ w_i; Σ w = 0 is an error
  mean,      //!< M = (1/n) Σ T_i; weights ignored
};
[[nodiscard]] std::string to_string(BlendMode mode);  //!< "relative", "average", "mean"
//! \throw InvalidInput for another name.
[[nodiscard]] BlendMode parse_blend_mode(std::string_view name);

struct BlendOptions {
  BlendMode mode = BlendMode::relative;
  int base = 0;  //!< index of the base object b (relative mode; the other modes need none, but
                 //!< masks are relative to it in every mode)
  //! Relative mode only — the thesis's checkbox "the base's weight counts": the base's weight
  //! w_b enters like the others and the weights are normalized over all objects,
  //! c_i = w_i / Σ_j w_j (i ≠ b). With weights summing to 1 (a point of a morphing space) this is
  //! plain relative mode; with independent weights the base's slider holds the shape back
  //! (base 1, target 1 → half way). It equals eq. 8.2.1; Σ w = 0 is an error.
  bool base_weight_counts = false;
  //! Empty (no masks), or #N entries: entry i empty (no mask) or #V values in [0, 1] that scale
  //! target i per vertex (see vertex_mask()). The base's entry must be empty.
  std::vector<std::vector<double>> masks;
};

//! #N coefficients c of the relative form (c_b = 0) for `weights` (#N, finite).
//! relative: c_i = w_i; base_weight_counts: c_i = w_i / Σ w; average: c_i = w_i / Σ w; mean: 1/N.
//! \throw InvalidInput for a wrong count, a non-finite weight, a base out of range, Σ w = 0
//! where the mode divides by it.
[[nodiscard]] std::vector<double> relative_coefficients(std::span<const double> weights, const BlendOptions& options = {});

//! The blended positions, in double: each vertex as Σ_i a_i T_i with a_b = 1 − Σ_{i≠b} a_i, so a
//! weight of 1 on one target (the others 0) reproduces it bit for bit and all weights 0 give the
//! base bit for bit. #V positions.
//! \throw InvalidInput as relative_coefficients, or for masks of the wrong size or on the base.
[[nodiscard]] std::vector<Vec3> blend_positions(const CompatibleSet& set, std::span<const double> weights,
                                                const BlendOptions& options = {});
//! blend_positions with the set's triangles.
[[nodiscard]] TriMesh blend(const CompatibleSet& set, std::span<const double> weights, const BlendOptions& options = {});

// ---------------------------------------------------------------------------------------------
// Vertex masks (Blender's vertex groups, 3ds Max's Use_Selection)

enum class Falloff { linear, smooth };

//! A selection of vertices with weights, widened by a falloff: vertices within `radius` (edge-path
//! distance on the base mesh, so the mask does not leak across a gap to a neighbouring finger)
//! of a selected vertex s get weight(s) · f(1 − distance/radius), f(t) = t (linear) or
//! t²(3 − 2t) (smooth); a vertex takes the largest value any selected vertex gives it.
struct MaskSpec {
  std::vector<std::pair<int, double>> selection;  //!< (vertex, weight in [0, 1])
  double radius = 0.0;                            //!< 0: no falloff
  Falloff falloff = Falloff::smooth;
};

//! #V mask values of `spec` on `base`. \throw InvalidInput for a vertex out of range, a weight
//! outside [0, 1], a negative or non-finite radius.
[[nodiscard]] std::vector<double> vertex_mask(const TriMesh& base, const MaskSpec& spec);

//! Parses a mask file. Format (text, '#' starts a comment, blank lines ignored):
//!   falloff RADIUS [linear|smooth]   optional, at most once
//!   INDEX [WEIGHT]                   a selected vertex (0-based), weight 1 when omitted
//! Vertices not selected (and beyond the falloff) get 0.
//! \throw IoError "<source>:<line>: <problem>" for a malformed line.
[[nodiscard]] MaskSpec parse_mask(std::string_view text, std::string_view source);
//! \throw IoError as parse_mask, or when the file cannot be read.
[[nodiscard]] MaskSpec read_mask(const std::filesystem::path& path);

// ---------------------------------------------------------------------------------------------
// The fast engine

struct BlenderOptions {
  BlendOptions blend;  //!< mode, base, masks (baked into the stored deltas)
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
    std::vector<float> dense;             // 3V, empty when sparse or for the base
    std::vector<std::uint32_t> indices;   // sparse: moved vertices, increasing
    std::vector<float> values;            // sparse: 3 per index
    std::vector<std::uint32_t> chunk_start;  // sparse: first entry of each chunk (+ end)
  };
  void full_pass();
  void sparse_pass();

  BlenderOptions options_;
  int num_objects_ = 0;
  int num_vertices_ = 0;
  std::vector<Tri> triangles_;
  std::vector<float> base_;     // 3V
  std::vector<Target> targets_;  // #N (the base's entry stays empty)
  std::vector<float> out_;      // 3V
  std::vector<double> current_;  // coefficients of out_ (NaN before the first set_*)
  // Vertices any sparse target touches (increasing) and the dense part of the blend there.
  std::vector<std::uint32_t> sparse_union_;
  std::vector<float> dense_at_union_;
  std::vector<std::uint32_t> union_chunk_start_;
};

}  // namespace mm
