#pragma once
//! Landmark files (`compat --landmarks`): JSON, either {"name": [landmark, ...], ...} by object name
//! or [[landmark, ...], ...] in input order; a landmark is a vertex index or a point [x, y, z].
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "multimorph/compat/make_compatible.h"

namespace mm {

//! One landmark list per name, in the order of `names`.
//! \throw IoError "<file>: <why>" for a file that cannot be read, is not JSON, lacks a list for a
//! name, or holds something that is not an index or a point.
[[nodiscard]] std::vector<std::vector<Landmark>> read_landmarks(const std::filesystem::path& file,
                                                                const std::vector<std::string>& names);
//! read_landmarks of text in memory; `source` starts each message. \throw IoError as read_landmarks.
[[nodiscard]] std::vector<std::vector<Landmark>> parse_landmarks(std::string_view text, std::string_view source,
                                                                 const std::vector<std::string>& names);

}  // namespace mm
