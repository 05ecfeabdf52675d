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

// --cameras (tools/cli/simulate_rig.cc): > 1 simulates a camera rig.
int RigCamerasFlag();
// The rig simulator's options from the flags; false naming a flag the rig
// does not model (set on the command line) or an unusable value.
bool RigSceneOptionsFromFlags(RigSceneOptions* options, std::string* error);
// Renders every view of every camera into DIR/images/<id>_<camera>.png and
// points the views at them (their corners are dropped).
bool RenderRigImages(const std::string& out_dir, Dataset* dataset,
                     std::string* error);

}  // namespace handeye

#endif  // HANDEYE_TOOLS_CLI_SIMULATE_FLAGS_H_
