// `handeye import --from=folder --in=DIR [--poses=FILE] [--images=GLOB]`: a
// folder of images and the robot poses as plain numbers, the layout papers'
// datasets use.
//
// Images: those matching `ImportOptions::images` (a glob relative to DIR,
// e.g. "cam0/*.bmp"), else the image files in DIR, else in DIR/images;
// extensions png, jpg, jpeg, bmp, tif, tiff, pgm, ppm, pnm, webp (any case).
// They are taken in natural order (img2 before img10: digit runs compare as
// numbers); sample ids are the file stems.
//
// Poses (internal/pose_layout.h): `ImportOptions::poses` (a file, relative to
// DIR, with one pose per line; or a folder of one file per image), else one
// file per image with the image's stem and extension txt, csv, dat or pose
// beside the image or in DIR/poses, else the one text file (txt, csv, dat)
// in DIR. Numbers are separated by blanks, commas or semicolons; '#', '%'
// and '//' lines are comments; a first line of words is a header. The
// number of numbers per pose tells the layout:
//   16  a 4x4 matrix, row-major (column-major when the 0 0 0 1 is the last
//       column instead of the last row); in a file of lines of 4 numbers,
//       four consecutive lines;
//   12  a 3x4 [R | t], row-major;
//    7  position + quaternion: [x y z qx qy qz qw] when the last four have
//       unit norm, [qw qx qy qz x y z] when the first four have;
//    6  position + three angles: a rotation vector or Euler angles.
// What the numbers cannot state is decided where the data allow and
// printed once as a "choice:" note with the flag that overrides it:
//  * length unit: millimetres when a translation exceeds 10 (a robot's
//    reach is metres), else metres (--metres_per_unit);
//  * direction: base_from_flange when the translations spread less than
//    those of the inverses (a calibration turns the flange within a small
//    region), flange_from_base in the opposite case, as given when the two
//    are within 1.5x (--robot_pose);
//  * quaternion order: x y z w after the position (ROS), w x y z before it
//    (--quaternion_order);
//  * angles: degrees when one exceeds 2 pi (--angle_unit); degrees, or a
//    triple longer than pi, are Euler angles (euler_xyz: roll, pitch, yaw
//    about the fixed axes), else a rotation vector (--rotation).
// `handeye diagnose` checks these choices against the camera once the
// target is detected. Refused, naming file and line: another count, a
// mixture of counts, a field that is not a number, a matrix that is not a
// rotation, and a number of poses other than the number of images.
#include <glob.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <map>
#include <set>

#include "io/import/importers.h"
#include "io/import/internal/import_util.h"
#include "io/import/internal/pose_layout.h"

namespace handeye {

namespace {

using internal::JoinPath;
using internal::PoseNumbers;


std::vector<std::string> ImagesIn(const std::string& dir) {
  std::vector<std::string> images;
  for (const std::string& name : internal::ListFiles(dir)) {
    if (internal::IsImageExtension(internal::Extension(name))) {
      images.push_back(JoinPath(dir, name));
    }
  }
  return images;
}

bool FindImages(const std::string& dir, const ImportOptions& options,
                std::vector<std::string>* images, std::string* where,
                std::string* error) {
  if (!options.images.empty()) {
    const std::string pattern = JoinPath(dir, options.images);
    glob_t g;
    const int rc = glob(pattern.c_str(), 0, nullptr, &g);
    if (rc == 0) {
      for (size_t k = 0; k < g.gl_pathc; ++k) {
        if (internal::IsRegularFile(g.gl_pathv[k])) {
          images->push_back(g.gl_pathv[k]);
        }
      }
    }
    globfree(&g);
    if (images->empty()) {
      *error = pattern + ": --images matches no file";
      return false;
    }
    *where = "matching " + options.images;
  } else {
    *images = ImagesIn(dir);
    *where = "in " + dir;
    if (images->empty() && internal::IsDirectory(JoinPath(dir, "images"))) {
      *images = ImagesIn(JoinPath(dir, "images"));
      *where = "in " + JoinPath(dir, "images");
    }
    if (images->empty()) {
      *error = dir + ": no images (png, jpg, bmp, tif, pgm, ppm, webp) in "
                     "this folder or in images/; give --images=GLOB";
      return false;
    }
  }
  std::sort(images->begin(), images->end(),
            [](const std::string& a, const std::string& b) {
              return internal::NaturalLess(a, b);
            });
  return true;
}

bool IsPoseExtension(const std::string& ext) {
  return ext == "txt" || ext == "csv" || ext == "dat" || ext == "pose";
}

// The pose file of each image: its stem with a pose extension in one of
// `dirs`; empty strings for images without one.
std::vector<std::string> PerImageFiles(const std::vector<std::string>& images,
                                       const std::vector<std::string>& dirs) {
  std::vector<std::string> files;
  for (const std::string& image : images) {
    std::string found;
    for (std::string dir : dirs) {
      if (dir.empty()) dir = internal::ParentPath(image);
      for (const char* ext : {"txt", "csv", "dat", "pose"}) {
        const std::string f =
            JoinPath(dir, internal::Stem(image) + "." + ext);
        if (found.empty() && internal::IsRegularFile(f)) found = f;
      }
    }
    files.push_back(found);
  }
  return files;
}

bool ReadFileNumbers(const std::string& file, std::vector<PoseNumbers>* lines,
                     std::string* header, std::string* error) {
  std::string text;
  if (!internal::ReadTextFile(file, &text, error)) return false;
  return internal::ReadNumberLines(text, file, lines, header, error);
}

// Lines of 4 numbers grouped into 4x4 (last line 0 0 0 1) or 3x4 blocks.
void GroupRowsOfFour(std::vector<PoseNumbers>* lines) {
  if (lines->empty()) return;
  for (const PoseNumbers& l : *lines) {
    if (l.values.size() != 4) return;
  }
  int rows = 0;
  if (lines->size() % 4 == 0) {
    bool rigid = true;
    for (size_t k = 3; k < lines->size(); k += 4) {
      const std::vector<double>& v = (*lines)[k].values;
      rigid &= v[0] == 0.0 && v[1] == 0.0 && v[2] == 0.0 && v[3] == 1.0;
    }
    if (rigid) rows = 4;
  }
  if (rows == 0 && lines->size() % 3 == 0) rows = 3;
  if (rows == 0) return;
  std::vector<PoseNumbers> grouped;
  for (size_t k = 0; k < lines->size(); k += rows) {
    PoseNumbers block = (*lines)[k];
    for (int r = 1; r < rows; ++r) {
      const std::vector<double>& v = (*lines)[k + r].values;
      block.values.insert(block.values.end(), v.begin(), v.end());
    }
    grouped.push_back(block);
  }
  *lines = grouped;
}

// The poses, one per image, from the file(s) the options or the folder
// name.
bool ReadPoses(const std::string& dir, const ImportOptions& options,
               const std::vector<std::string>& images,
               std::vector<PoseNumbers>* poses, std::vector<std::string>* notes,
               std::string* error) {
  std::string single;
  std::vector<std::string> per_image;
  if (!options.poses.empty()) {
    const std::string given = JoinPath(dir, options.poses);
    if (internal::IsDirectory(given)) {
      per_image = PerImageFiles(images, {given});
    } else if (internal::IsRegularFile(given)) {
      single = given;
    } else {
      *error = given + ": --poses names no file or folder";
      return false;
    }
  } else {
    per_image = PerImageFiles(images, {"", JoinPath(dir, "poses")});
    const bool all = std::none_of(per_image.begin(), per_image.end(),
                                  [](const std::string& f) { return f.empty(); });
    const bool any = std::any_of(per_image.begin(), per_image.end(),
                                 [](const std::string& f) { return !f.empty(); });
    if (!all) {
      const std::set<std::string> used(per_image.begin(), per_image.end());
      std::vector<std::string> candidates;
      for (const std::string& name : internal::ListFiles(dir)) {
        const std::string ext = internal::Extension(name);
        if (ext != "pose" && IsPoseExtension(ext) &&
            !used.count(JoinPath(dir, name))) {
          candidates.push_back(name);
        }
      }
      if (candidates.size() != 1 || any) {
        std::string list;
        for (const std::string& c : candidates) list += " " + c;
        size_t missing = 0;
        while (missing < per_image.size() && !per_image[missing].empty())
          ++missing;
        *error = dir + ": " +
                 (any ? "no pose file for image " + images[missing] +
                            " (other images have one)"
                      : candidates.empty()
                            ? std::string("no pose file (one text file of "
                                          "poses, or one per image with its "
                                          "name)")
                            : std::to_string(candidates.size()) +
                                  " candidate pose files:" + list) +
                 "; give --poses=FILE";
        return false;
      }
      single = JoinPath(dir, candidates.front());
      per_image.clear();
    }
  }
  if (!single.empty()) {
    std::string header;
    if (!ReadFileNumbers(single, poses, &header, error)) return false;
    GroupRowsOfFour(poses);
    notes->push_back("robot poses: one per line of " + single +
                     (header.empty() ? "" : " (header skipped: " + header + ")"));
    if (poses->size() != images.size()) {
      *error = single + ": " + std::to_string(poses->size()) +
               " poses but " + std::to_string(images.size()) +
               " images; each image needs one pose, in the same order";
      return false;
    }
    return true;
  }
  for (size_t k = 0; k < images.size(); ++k) {
    if (per_image[k].empty()) {
      *error = images[k] + ": no pose file with its name (" +
               internal::Stem(images[k]) + ".txt) in " + options.poses;
      return false;
    }
    std::vector<PoseNumbers> lines;
    if (!ReadFileNumbers(per_image[k], &lines, nullptr, error)) return false;
    if (lines.empty()) {
      *error = per_image[k] + ": no numbers";
      return false;
    }
    PoseNumbers all = lines.front();
    for (size_t l = 1; l < lines.size(); ++l) {
      all.values.insert(all.values.end(), lines[l].values.begin(),
                        lines[l].values.end());
    }
    poses->push_back(all);
  }
  notes->push_back("robot poses: one file per image, named as the image (" +
                   internal::Stem(per_image.front()) + "." +
                   internal::Extension(per_image.front()) + ", ...)");
  return true;
}

}  // namespace

bool ImportFolder(const std::string& in_path, const ImportOptions& options,
                  Dataset* dataset, std::vector<std::string>* notes,
                  std::string* error) {
  if (!internal::IsDirectory(in_path)) {
    *error = in_path + ": not a folder (--from=folder reads a folder of "
                       "images and robot poses)";
    return false;
  }
  const std::string dir = internal::AbsolutePath(in_path);
  std::vector<std::string> images;
  std::string where;
  if (!FindImages(dir, options, &images, &where, error)) return false;
  notes->push_back("images: " + std::to_string(images.size()) + " " + where +
                   ", in natural order (" + internal::Stem(images.front()) +
                   (images.size() > 1 ? ", " + internal::Stem(images[1]) : "") +
                   ", ...)");
  std::vector<PoseNumbers> numbers;
  if (!ReadPoses(dir, options, images, &numbers, notes, error)) return false;
  internal::PoseConventions given;
  given.metres_per_unit = options.metres_per_unit;
  given.robot_pose = options.robot_pose;
  given.quaternion_order = options.quaternion_order;
  given.rotation = options.rotation;
  given.angle_unit = options.angle_unit;
  std::vector<Rigid3d> poses;
  if (!internal::PosesFromNumbers(numbers, given, &poses, notes, error)) {
    return false;
  }
  notes->push_back("the choices above can be checked against the camera "
                   "with `handeye diagnose` once the target is detected");

  Dataset& d = *dataset;
  std::map<std::string, int> stems;
  for (const std::string& image : images) ++stems[internal::Stem(image)];
  int width = 0, height = 0;
  for (size_t k = 0; k < images.size(); ++k) {
    Sample sample;
    const std::string stem = internal::Stem(images[k]);
    // Two images of one stem (img1.png, img1.bmp) keep their file names.
    const std::string relative =
        std::filesystem::path(images[k]).lexically_relative(dir).generic_string();
    sample.id = stems[stem] == 1 ? stem
                : relative.empty() ? images[k]
                                   : relative;
    sample.image = images[k];
    sample.base_from_flange = poses[k];
    if (width == 0) internal::ReadImageSize(images[k], &width, &height);
    d.samples.push_back(sample);
  }
  d.setup = internal::SetupOrEyeInHand(
      options, "a folder does not say; assumed, override with --setup",
      notes);
  if (width > 0) {
    CameraModel camera;
    camera.model = CameraModelType::kOpenCv;
    camera.width = width;
    camera.height = height;
    d.camera = camera;
    notes->push_back("camera: " + std::to_string(width) + " x " +
                     std::to_string(height) +
                     " from the images; no intrinsics (calibrated from the "
                     "views, or give --intrinsics)");
  }
  if (!options.target) {
    notes->push_back("target: a folder does not say; give --board, "
                     "--board_cols, --board_rows and --square_mm");
  }
  return true;
}

}  // namespace handeye
