#pragma once
//! Headless, deterministic rendering of triangle meshes by Embree ray casting: no display, no
//! GPU. Shading is Lambert plus ambient and a little Blinn–Phong specular from a light above the
//! camera's left shoulder, with crease-angle corner normals (core/normals.h) interpolated
//! barycentrically; faces seen from behind are shaded with the flipped normal.
//!
//! Camera: perspective, looking at the centre of the framed box from azimuth/elevation (degrees;
//! +y up as the built-in shapes; azimuth 0 looks from +z towards −z, positive azimuth turns the
//! camera towards +x; elevation lifts it towards +y), at the distance where the box's bounding
//! sphere fits the smaller field of view with a margin.
//!
//! Determinism: one fixed sample pattern per pixel, pixels computed independently (rows in
//! parallel with TBB, each pixel written by one task), integer rounding only at the end, so the
//! same input gives the same bytes on every run and any thread count.
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "multimorph/core/tri_mesh.h"
#include "multimorph/render/image.h"

namespace mm {

struct RenderOptions {
  int width = 800;
  int height = 600;
  double azimuth_deg = 30.0;    //!< rotation about +y; 0 looks along −z
  double elevation_deg = 20.0;  //!< in (−90, 90)
  double fov_deg = 30.0;        //!< vertical field of view
  double margin = 0.05;         //!< fraction of the half-size left free around the bounding sphere
  //! The box to frame; empty: the mesh's bounding box. Give one box to several renders (the tiles
  //! of a contact sheet) so that they share one scale.
  std::optional<BoundingBox> frame{};
  Color color{205, 170, 125};     //!< the mesh
  Color overlay_color{70, 130, 220};  //!< the overlay mesh
  Color background{255, 255, 255};
  bool wireframe = false;
  Color wire_color{25, 25, 25};
  double wire_width_px = 1.0;   //!< edges are drawn where the hit is within half this of an edge
  double crease_angle_deg = 30.0;
  //! s × s samples per pixel on a regular grid, 1..4; 0: 2 up to one megapixel, 1 above (a
  //! 1920×1080 frame of a million triangles stays within a second)
  int supersample = 0;
  int threads = 0;              //!< at most this many threads; 0: all (the bytes do not depend on it)
};

//! The box around two boxes: the frame of several renders that share one camera (a sheet's tiles,
//! a video's frames, a page of glyphs).
[[nodiscard]] BoundingBox union_box(const BoundingBox& a, const BoundingBox& b);

//! A pinhole camera: eye position, unit axes (right, up, forward) and the focal length in pixels.
struct Camera {
  Vec3 eye, right, up, forward;
  double focal_px = 1.0;  //!< pixels per unit of tan(angle) from the optical axis
  int width = 0, height = 0;
  //! Image coordinates (x right, y down, pixel centres at +0.5) of a point in front of the camera.
  [[nodiscard]] Eigen::Vector2d project(const Vec3& p) const;
};

//! The camera render() uses for `box` and `options` (framing, view, size).
//! \throw InvalidInput for a size outside 1..32768, an elevation outside (−90, 90), a field of
//! view outside (0, 170), a negative margin.
[[nodiscard]] Camera fit_camera(const BoundingBox& box, const RenderOptions& options);

//! A mesh (and optionally a second one drawn over it in another colour, e.g. an original over its
//! remesh: each pixel shows the one hit first) with its ray-tracing structure and corner normals
//! built once; render() can then be called with several option sets (views, sizes).
//! \throw TopologyError for a mesh without triangles, a non-finite position or an index out of
//! range; SolverError when Embree cannot be initialized.
class MeshRenderer {
 public:
  explicit MeshRenderer(const TriMesh& mesh, const TriMesh* overlay = nullptr, double crease_angle_deg = 30.0);
  ~MeshRenderer();
  MeshRenderer(MeshRenderer&&) noexcept;
  MeshRenderer& operator=(MeshRenderer&&) noexcept;

  //! Bounding box of the mesh and the overlay together.
  [[nodiscard]] BoundingBox bounds() const;
  //! Wall-clock seconds of the construction's stages ("corner normals", "ray-tracing structure").
  [[nodiscard]] const std::vector<std::pair<std::string, double>>& stage_seconds() const;
  //! \throw InvalidInput as fit_camera, or for supersample outside 0..4. options.crease_angle_deg
  //! is ignored here (it was fixed at construction).
  [[nodiscard]] Image render(const RenderOptions& options) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

//! One-off: MeshRenderer(mesh, overlay, options.crease_angle_deg).render(options).
[[nodiscard]] Image render(const TriMesh& mesh, const RenderOptions& options = {}, const TriMesh* overlay = nullptr);

}  // namespace mm
