// The short self-contained HTML page of `handeye verify` (DIR/verify.html):
// the verdict, the displacement of each unknown, the views and the working
// points, from verify.yaml's contents alone. Inline CSS, no script.
#ifndef HANDEYE_IO_REPORT_VERIFY_HTML_H_
#define HANDEYE_IO_REPORT_VERIFY_HTML_H_

#include <string>

#include "io/formats/verify_io.h"

namespace handeye {

std::string RenderVerifyHtml(const VerifyFile& file);
// Atomic (io/formats/atomic_file.h).
bool WriteVerifyHtml(const VerifyFile& file, const std::string& path,
                     std::string* error);

}  // namespace handeye

#endif  // HANDEYE_IO_REPORT_VERIFY_HTML_H_
