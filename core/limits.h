// The toolkit's stated input bounds, in one place. Every reader and flag
// that refuses a value beyond one of them names the bound in its message;
// README "Bad input: every refusal" lists them. They are far above any real
// calibration (a 48-megapixel camera, a few thousand views) and low enough
// that what they admit fits in memory and time.
#ifndef HANDEYE_CORE_LIMITS_H_
#define HANDEYE_CORE_LIMITS_H_

#include <cstdint>

namespace handeye {

// A board's cols and rows (inner corners, squares or dots), each.
inline constexpr int kMaxTargetSide = 1000;
// Points of a `points` target.
inline constexpr int kMaxTargetPoints = 100000;
// A camera's (or an image's) width and height, pixels each.
inline constexpr int kMaxImageSidePx = 65536;
// |cx - width / 2| and |cy - height / 2| beyond this many image sizes: the
// principal point cannot be that of the image (a sign or a unit error).
inline constexpr double kMaxPrincipalPointOffset = 1.0;
// Any translation in a file, metres (a cell is a few metres; 1e300 is a
// corrupt number, not a pose).
inline constexpr double kMaxTranslationM = 1e5;
// |time_offset.value_s| and time_offset.std_s, seconds.
inline constexpr double kMaxTimeOffsetS = 1e6;
// A dataset, result, candidates or plan file, bytes, and the YAML nodes it
// may hold (each checked before the node tree is built).
inline constexpr std::int64_t kMaxInputFileBytes = std::int64_t{16} << 20;
inline constexpr std::int64_t kMaxYamlNodes = 2'000'000;
// Views of a simulated scene, candidates `plan` samples, samples an
// importer keeps.
inline constexpr int kMaxViews = 100000;
// Image memory: what decoding and detecting one grey image may take, bytes
// per pixel (the decoded image, the detector's working copies), and the
// budget detection keeps its images within at once (one image larger than
// the budget runs alone).
inline constexpr std::int64_t kImageBytesPerPixel = 24;
inline constexpr std::int64_t kImageMemoryBudgetBytes = std::int64_t{5} << 29;  // 2.5 GiB

}  // namespace handeye

#endif  // HANDEYE_CORE_LIMITS_H_
