#pragma once
// A scene from JSON text written in the test itself (errors name the file "test.json").
#include <string>

#include "world/scene_file.h"

namespace gp {

inline SceneDescription sceneFrom(const std::string& json) { return parseSceneText(json, "test.json"); }

}  // namespace gp
