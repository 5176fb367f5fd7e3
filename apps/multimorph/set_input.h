#pragma once
// Pieces shared by the commands that read a compatible set and weights (blend, render).
#include <filesystem>
#include <string>
#include <vector>

#include "multimorph/core/compatible_set.h"

namespace mm::cli {

//! `dims` comma-separated finite numbers. \throw InvalidInput "<option>: ..." otherwise.
std::vector<double> parse_point(const std::string& text, int dims, const std::string& option);

//! Whether the path has a glTF extension (.glb, .gltf; any case).
bool is_gltf(const std::filesystem::path& p);

//! One set file, or mesh files that must share one connectivity (names: file stems, made unique).
//! \throw IoError for a file problem, TopologyError when the meshes are not compatible.
CompatibleSet load_set(const std::vector<std::string>& inputs);

//! %.6g
std::string fmt(double x);
//! "(x, y, ...)" with fmt.
std::string point_text(const std::vector<double>& p);

}  // namespace mm::cli
