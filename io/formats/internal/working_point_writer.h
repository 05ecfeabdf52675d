// The `points:` key of result.yaml and verify.yaml (io/formats/
// working_point_io.h). Internal to io/formats.
#ifndef HANDEYE_IO_FORMATS_INTERNAL_WORKING_POINT_WRITER_H_
#define HANDEYE_IO_FORMATS_INTERNAL_WORKING_POINT_WRITER_H_

#include <vector>

#include "io/formats/internal/yaml_writer.h"
#include "io/formats/working_point_io.h"

namespace handeye {
namespace internal {

// Nothing when `points` is empty.
void WriteWorkingPoints(const std::vector<WorkingPoint>& points,
                        YamlWriter* writer);

}  // namespace internal
}  // namespace handeye

#endif  // HANDEYE_IO_FORMATS_INTERNAL_WORKING_POINT_WRITER_H_
