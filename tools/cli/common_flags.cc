// Flags shared by several subcommands.
#include <gflags/gflags.h>

DEFINE_string(out, "", "output directory");
DEFINE_string(dataset, "", "path of a dataset.yaml (or .json)");
DEFINE_uint64(seed, 1, "seed of every random choice (deterministic output)");
