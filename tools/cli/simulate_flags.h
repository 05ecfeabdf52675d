// The simulator's flags as SceneOptions: shared by `handeye simulate` and the
// built-in dataset of `handeye calibrate`.
#ifndef HANDEYE_TOOLS_CLI_SIMULATE_FLAGS_H_
#define HANDEYE_TOOLS_CLI_SIMULATE_FLAGS_H_

#include <string>

#include "core/sim/synthetic_scene.h"

namespace handeye {

// Fills `options` from the simulate flags; false with `error` naming the
// flag when one is unusable.
bool SceneOptionsFromFlags(SceneOptions* options, std::string* error);

}  // namespace handeye

#endif  // HANDEYE_TOOLS_CLI_SIMULATE_FLAGS_H_
