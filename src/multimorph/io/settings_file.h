#pragma once
//! Animation settings files (anim/settings.h holds the schema): read, and written atomically.
#include <filesystem>

#include "multimorph/anim/settings.h"

namespace mm {

//! Writes atomically; the format from the extension (.xml or .json). \throw IoError for another
//! extension or a write failure.
void write_settings(const std::filesystem::path& path, const Animation& animation);
//! \throw IoError as parse_settings, or when the file cannot be read.
[[nodiscard]] Animation read_settings(const std::filesystem::path& path);

}  // namespace mm
