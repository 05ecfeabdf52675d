#include "tools/cli/stage.h"

#include <atomic>

namespace handeye {
namespace {
std::atomic<const char*> g_stage{"starting"};
}  // namespace

void SetStage(const char* stage) { g_stage.store(stage); }
const char* CurrentStage() { return g_stage.load(); }

}  // namespace handeye
