// Helpers shared by the importers (io/import/importers.h): files and
// folders, image headers, text and strict number parsing. Rotations are in
// import_rotation.h, XML in import_xml.h. Internal to io/import.
#ifndef HANDEYE_IO_IMPORT_INTERNAL_IMPORT_UTIL_H_
#define HANDEYE_IO_IMPORT_INTERNAL_IMPORT_UTIL_H_

#include <map>
#include <string>
#include <vector>

#include "io/import/importers.h"

namespace handeye {
namespace internal {

// ---- Files ----------------------------------------------------------------

bool ReadTextFile(const std::string& path,
                  std::string* text,
                  std::string* error);
bool IsRegularFile(const std::string& path);
bool IsDirectory(const std::string& path);
// `path` made absolute and lexically normal (no "." or "..").
std::string AbsolutePath(const std::string& path);
// `dir`/`name`, or `name` when it is already absolute.
std::string JoinPath(const std::string& dir, const std::string& name);

// a < b in natural order ("image2" < "image10"): runs of digits compare
// by value, ties by the text; a strict weak order.
bool NaturalLess(const std::string& a, const std::string& b);
std::string ParentPath(const std::string& path);
// Names (not paths) of the regular files in `dir`, sorted.
std::vector<std::string> ListFiles(const std::string& dir);
// Lower-case extension without the dot ("png"), "" when there is none.
std::string Extension(const std::string& name);
// The file name without folder and extension.
std::string Stem(const std::string& name);
bool IsImageExtension(const std::string& extension);

// Width and height from the header of a PNG, JPEG, BMP, binary PNM, TIFF
// (the first image) or WebP file,
// without decoding it. False for other formats or a truncated header.
bool ReadImageSize(const std::string& path, int* width, int* height);

// ---- Text -----------------------------------------------------------------

std::vector<std::string> SplitLines(const std::string& text);
std::string Trim(const std::string& text);
std::string ToLower(std::string text);
// Splits on any character of `delimiters`, dropping empty fields when
// `skip_empty`.
std::vector<std::string> Split(const std::string& text,
                               const std::string& delimiters,
                               bool skip_empty);
// The whole (trimmed) token must be a finite number.
bool ParseDouble(const std::string& token, double* value);
bool ParseInt(const std::string& token, int* value);
// "file:line: message" (line >= 1), or "file: message" for line 0.
std::string Where(const std::string& file, int line);
// `message` without a leading "file:line: " or "file: " naming `file`.
std::string WithoutLocation(const std::string& message,
                            const std::string& file);

// ---- Setup ----------------------------------------------------------------

// ImportOptions::setup, else eye_in_hand, for a layout that does not
// record it; noted as "setup: eye_in_hand (given)" or, when assumed,
// "setup: eye_in_hand (<why_assumed>)".
Setup SetupOrEyeInHand(const ImportOptions& options,
                       const std::string& why_assumed,
                       std::vector<std::string>* notes);

// ---- Sample ids -----------------------------------------------------------

// When two samples' ids repeat, every sample is numbered by its position
// ("0", "1", ...) instead; true when it did.
bool NumberSamplesIfIdsRepeat(Dataset* dataset);

// ---- Origins --------------------------------------------------------------

// Sample id -> "file:line" of the input row it came from, for the messages of
// the validation in WriteImportedDataset (importers that know their lines
// fill it: csv).
using SampleOrigins = std::map<std::string, std::string>;
// ImportCsv, recording each sample's row.
bool ImportCsvRows(const std::string& in_path, const ImportOptions& options,
                   Dataset* dataset, std::vector<std::string>* notes,
                   SampleOrigins* origins, std::string* error);

// industrial_calibration's kinematic-calibration layout: `file` is its
// measurements.yaml (import_industrial_kinematic.cc).
bool ImportIndustrialKinematic(const std::string& file,
                               const ImportOptions& options, Dataset* dataset,
                               std::vector<std::string>* notes,
                               std::string* error);

}  // namespace internal
}  // namespace handeye

#endif  // HANDEYE_IO_IMPORT_INTERNAL_IMPORT_UTIL_H_
