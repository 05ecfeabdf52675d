// Helpers shared by the importers (io/import/importers.h): files and folders, strict
// number parsing, validated rotations, image headers, a minimal XML reader.
// Internal to io/.
#ifndef HANDEYE_IO_IMPORT_INTERNAL_IMPORT_UTIL_H_
#define HANDEYE_IO_IMPORT_INTERNAL_IMPORT_UTIL_H_

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "core/rigid3.h"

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
std::string ParentPath(const std::string& path);
// Names (not paths) of the regular files in `dir`, sorted.
std::vector<std::string> ListFiles(const std::string& dir);
// Lower-case extension without the dot ("png"), "" when there is none.
std::string Extension(const std::string& name);
// The file name without folder and extension.
std::string Stem(const std::string& name);
bool IsImageExtension(const std::string& extension);

// Width and height from the header of a PNG, JPEG, BMP or binary PNM file,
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

// ---- Rotations --------------------------------------------------------------

// Checks and re-orthonormalises a rotation matrix with io/formats/FORMATS.md's
// tolerances: refused past 1e-3 (||R^T R - I||_max) or with det < 0, snapped
// silently below 1e-9 and otherwise with `*deviation` > 1e-9 for the caller
// to report. Returns false with `why` set when refused.
bool CheckedRotation(const Eigen::Matrix3d& m,
                     Eigen::Matrix3d* rotation,
                     double* deviation,
                     std::string* why);
// A unit quaternion from (x, y, z, w) Hamilton coefficients; refuses a zero or
// non-finite quaternion. `norm` receives the input's norm.
bool CheckedQuaternion(double x,
                       double y,
                       double z,
                       double w,
                       Eigen::Quaterniond* q,
                       double* norm,
                       std::string* why);

// Summarises and records the largest deviations seen while importing, for
// one note at the end ("re-orthonormalised 3 rotations, max deviation ...").
struct RotationTolerance {
  int snapped = 0;
  double max_deviation = 0.0;
  int renormalised = 0;
  double max_norm_error = 0.0;
  void AddMatrix(double deviation);
  void AddQuaternion(double norm);
  // Appends the notes, if anything was adjusted, naming `what`.
  void Report(const std::string& what, std::vector<std::string>* notes) const;
};

// ---- Minimal XML
// --------------------------------------------------------------

// Enough XML for ViSP's camera files: elements, text, comments, the XML
// declaration, attributes (skipped) and the five predefined entities. No
// DTDs, CDATA or namespaces.
struct XmlElement {
  std::string name;
  std::string text;  // concatenated character data, trimmed
  int line = 0;
  std::vector<XmlElement> children;

  // First child with the name, or nullptr.
  const XmlElement* Child(const std::string& child_name) const;
  std::vector<const XmlElement*> Children(const std::string& child_name) const;
};
// Parses `text` into its root element. On failure `error` gives the line.
bool ParseXml(const std::string& text, XmlElement* root, std::string* error);

}  // namespace internal
}  // namespace handeye

#endif  // HANDEYE_IO_IMPORT_INTERNAL_IMPORT_UTIL_H_
