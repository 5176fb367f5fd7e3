#pragma once
//! Animation settings files (REFERENCE §6): the keys and options of an Animation, in XML (the
//! thesis's idea) or JSON with the same content. A file applies to any compatible set with the
//! same object count.
//!
//! XML schema (attributes; `names`, `coordinates` and `point` optional):
//!   <multimorph-animation version="1" objects="N" interpolation="linear|step|cubic"
//!                         mode="relative|average|mean" method="linear|rigid" base="B"
//!                         coordinates="wachspress|mean-value|discrete-harmonic"
//!                         inbetween-path="linear|smooth">
//!     <object name="..."/>                       zero or N times, in object order
//!     <inbetween object="I" target="T" weight="W"/>   zero or more (blend.h's Inbetween)
//!     <key time="SECONDS" weights="w0,w1,...,wN-1"/>   or   <key time="SECONDS" point="X,Y"/>
//!   </multimorph-animation>
//! JSON schema (the same fields):
//!   {"multimorph_animation": 1, "objects": N, "interpolation": "...", "mode": "...", "method": "...", "base": B,
//!    "coordinates": "...", "names": ["...", ...], "inbetween_path": "linear|smooth",
//!    "inbetweens": [{"object": I, "target": T, "weight": W}, ...],
//!    "keys": [{"time": SECONDS, "weights": [w0, ...]}, {"time": SECONDS, "point": [X, Y]}]}
//! Defaults when absent: interpolation linear, mode relative, method linear (written only when
//! rigid), base 0, coordinates wachspress, no names, no in-betweens, in-between path linear (written only
//! when smooth). A key with a point gets the weights of that point of the 2D
//! morphing space of N objects. Numbers are written as shortest round-trip decimals, so write → read reproduces the
//! animation. Settings files are read and written by io/settings_file.h.
#include <string>
#include <string_view>

#include "multimorph/anim/keyframes.h"
#include "multimorph/core/compatible_set.h"

namespace mm {

enum class SettingsFormat { xml, json };

//! The settings as text.
[[nodiscard]] std::string format_settings(const Animation& animation, SettingsFormat format);
//! Parses settings text; the format is told by its first non-blank character ('<' or '{').
//! \throw IoError "<source>: <problem>" for malformed text, a missing or wrong field, an invalid
//! key (duplicate time, wrong weight count, point outside the space).
[[nodiscard]] Animation parse_settings(std::string_view text, std::string_view source);

//! Checks that settings for animation.object_count() objects apply to `set`.
//! \throw InvalidInput "settings for N objects, the set has M" otherwise.
void check_applies_to(const Animation& animation, const CompatibleSet& set);

}  // namespace mm
