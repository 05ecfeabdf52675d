// The simulator's flags as SceneOptions: shared by `handeye simulate` and the
// built-in dataset of `handeye calibrate`.
#ifndef HANDEYE_TOOLS_CLI_SIMULATE_FLAGS_H_
#define HANDEYE_TOOLS_CLI_SIMULATE_FLAGS_H_

#include <string>

#include "core/dataset.h"
#include "core/sim/synthetic_rig.h"
#include "core/sim/synthetic_scene.h"

namespace handeye {

// Fills `options` from the simulate flags; false with `error` naming the
// flag when one is unusable.
bool SceneOptionsFromFlags(SceneOptions* options, std::string* error);

// --cameras and --baseline_mm (tools/cli/simulate_rig.cc, metres): the
// rig of SceneOptionsFromFlags' scene when > 1.
int RigCamerasFlag();
double RigBaselineFlag();
// The built-in rig preset of `handeye calibrate --cameras=N` from the
// flags; false naming a scene flag the preset does not take (set on the
// command line) or an unusable value.
bool RigSceneOptionsFromFlags(RigSceneOptions* options, std::string* error);

}  // namespace handeye

#endif  // HANDEYE_TOOLS_CLI_SIMULATE_FLAGS_H_
