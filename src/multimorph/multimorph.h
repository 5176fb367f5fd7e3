#pragma once
//! All of multimorph's public API in one include. The stages in pipeline order (README "Pipeline
//! and source tree"); each header says what its functions need and throw. Headers under a
//! `detail/` folder are internal and not installed.

// core: meshes, sets, topology, validation
#include "multimorph/core/compatible_set.h"
#include "multimorph/core/data_table.h"
#include "multimorph/core/errors.h"
#include "multimorph/core/normals.h"
#include "multimorph/core/progress.h"
#include "multimorph/core/rotation.h"
#include "multimorph/core/sphere_predicates.h"
#include "multimorph/core/stopwatch.h"
#include "multimorph/core/topology.h"
#include "multimorph/core/tri_mesh.h"
#include "multimorph/core/validate.h"
#include "multimorph/core/weld.h"
// io: files in and out (or bytes: encode_*)
#include "multimorph/io/anim_gltf.h"
#include "multimorph/io/atomic_file.h"
#include "multimorph/io/byte_sink.h"
#include "multimorph/io/csv.h"
#include "multimorph/io/landmarks.h"
#include "multimorph/io/read_mesh.h"
#include "multimorph/io/read_set.h"
#include "multimorph/io/set_gltf.h"
#include "multimorph/io/settings_file.h"
#include "multimorph/io/write_mesh.h"
// shapes: the thesis's test objects
#include "multimorph/shapes/generators.h"
#include "multimorph/shapes/shapes.h"
// param: sphere maps
#include "multimorph/param/distortion.h"
#include "multimorph/param/laplacian.h"
#include "multimorph/param/sphere_map.h"
// correspond: registration on the sphere
#include "multimorph/correspond/registration.h"
#include "multimorph/correspond/similarity.h"
#include "multimorph/correspond/surface_fit.h"
// compat: make_compatible and its parts
#include "multimorph/compat/adaptive_grid.h"
#include "multimorph/compat/align.h"
#include "multimorph/compat/creases.h"
#include "multimorph/compat/fold_repair.h"
#include "multimorph/compat/make_compatible.h"
#include "multimorph/compat/overlay.h"
#include "multimorph/compat/point_location.h"
#include "multimorph/compat/remesh.h"
#include "multimorph/compat/simplify.h"
#include "multimorph/compat/sphere_grid.h"
// measure: surface distance
#include "multimorph/measure/distance.h"
// blend: weights and their interpretation
#include "multimorph/blend/blend.h"
#include "multimorph/blend/blender.h"
#include "multimorph/blend/masks.h"
#include "multimorph/blend/polygon_space.h"
#include "multimorph/blend/polyhedron_space.h"
#include "multimorph/blend/weight_source.h"
#include "multimorph/blend/weights.h"
// anim: keyframes, settings, the glTF weight track and the bake of what it cannot play
#include "multimorph/anim/bake.h"
#include "multimorph/anim/keyframes.h"
#include "multimorph/anim/settings.h"
#include "multimorph/anim/weight_track.h"
// render: images, contact sheets, video
#include "multimorph/render/contact_sheet.h"
#include "multimorph/render/image.h"
#include "multimorph/render/render.h"
#include "multimorph/render/video.h"
