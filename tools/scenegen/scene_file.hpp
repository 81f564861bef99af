// Scene description files (TOML): any SceneParams value may be given; anything left out keeps the
// crop's built-in default. Keys are checked, so a misspelt key is an error rather than silently
// ignored. tools/scenegen/scenes/<crop>.toml lists every key with its default.
#pragma once

#include <optional>
#include <string>

#include "algorithms/core/error.hpp"
#include "tools/scenegen/scene_params.hpp"

namespace pickline::scenegen {

// Crop and sensor come from the arguments when given, else from the file's [scene] table; then the
// defaults for that pair are overridden by the file. The result is validated.
// The view likewise (argument, else [scene] view, else canopy) picks the view's defaults.
Expected<SceneParams> parseSceneText(const std::string& text, const std::string& sourceName,
                                     std::optional<Crop> crop, std::optional<SensorKind> sensor,
                                     std::optional<View> view = std::nullopt);
// As parseSceneText on the file's contents; an empty path gives the validated defaults.
Expected<SceneParams> loadSceneParams(const std::string& path, std::optional<Crop> crop,
                                      std::optional<SensorKind> sensor, std::optional<View> view = std::nullopt);

}  // namespace pickline::scenegen
