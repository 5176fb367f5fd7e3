#include "multimorph/io/settings_file.h"

#include <cctype>
#include <string>

#include "multimorph/core/errors.h"
#include "multimorph/io/atomic_file.h"
#include "multimorph/io/detail/readers.h"

namespace mm {

void write_settings(const std::filesystem::path& path, const Animation& animation) {
  std::string ext = path.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (ext != ".xml" && ext != ".json") throw IoError(path.string() + ": settings are .xml or .json");
  write_file_atomically(path, format_settings(animation, ext == ".xml" ? SettingsFormat::xml : SettingsFormat::json));
}

Animation read_settings(const std::filesystem::path& path) {
  const detail::FileBytes file = detail::read_file(path);
  return parse_settings(file.view(), path.string());
}

}  // namespace mm
