// `handeye bench --json` writes with the project's one JSON writer,
// io/formats/json_writer.h; this header only forwards to it.
#ifndef HANDEYE_TOOLS_BENCH_BENCH_JSON_H_
#define HANDEYE_TOOLS_BENCH_BENCH_JSON_H_

#include "io/formats/json_writer.h"

#endif  // HANDEYE_TOOLS_BENCH_BENCH_JSON_H_
