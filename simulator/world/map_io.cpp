#include "simulator/world/map_io.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "common/input_error.h"
#include "common/text.h"

namespace rendezvous {
namespace {

namespace fs = std::filesystem;

// The map_saver pixel values, chosen so each lands clearly inside its class
// under the thresholds SaveRosMap writes (unknown 205 is p = 0.19608 > 0.196).
constexpr std::uint8_t kSavedFree = 254;
constexpr std::uint8_t kSavedOccupied = 0;
constexpr std::uint8_t kSavedUnknown = 205;
constexpr double kSavedOccupiedThreshold = 0.65;
constexpr double kSavedFreeThreshold = 0.196;

[[noreturn]] void Fail(const std::string& file, const std::string& detail) {
  throw InputError(file + ": " + detail);
}

// Diagnostics must stay on one line and readable even when the input is
// binary garbage.
std::string Printable(const std::string& text, std::size_t max_length = 40) {
  std::string result;
  for (const char c : text.substr(0, max_length)) {
    result += std::isprint(static_cast<unsigned char>(c)) ? c : '?';
  }
  if (text.size() > max_length) result += "...";
  return result;
}

std::string FirstLine(const std::string& text) { return text.substr(0, text.find('\n')); }

// Map files larger than this are refused before reading (the largest real
// floor plans are tens of MB).
constexpr off_t kMaxMapFileBytes = off_t{1} << 30;

// ReadWholeFile's failure, in words.
std::string ReadError(int error) {
  if (error == EINVAL) return "is not a regular file";
  if (error == EFBIG) return "is larger than " + std::to_string(kMaxMapFileBytes >> 20) + " MiB";
  return std::string("cannot be read: ") + std::strerror(error);
}

// Reads the whole file; returns 0 or the errno of the failure: EISDIR for a
// directory comes from read(), EINVAL for anything else that is not a
// regular file (a device such as /dev/zero, a pipe), EFBIG for a file over
// kMaxMapFileBytes.
int ReadWholeFile(const std::string& path, std::string* contents) {
  const int fd = open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) return errno;
  struct stat status {};
  if (fstat(fd, &status) == 0 && !S_ISREG(status.st_mode) && !S_ISDIR(status.st_mode)) {
    close(fd);
    return EINVAL;
  }
  if (status.st_size > kMaxMapFileBytes) {
    close(fd);
    return EFBIG;
  }
  contents->clear();
  char buffer[1 << 16];
  while (true) {
    const ssize_t count = read(fd, buffer, sizeof buffer);
    if (count < 0 && errno == EINTR) continue;
    if (count < 0) {
      const int error = errno;
      close(fd);
      return error;
    }
    if (count == 0) break;
    contents->append(buffer, static_cast<std::size_t>(count));
  }
  close(fd);
  return 0;
}

// ---------------------------------------------------------------------------
// YAML metadata

struct MapMetadata {
  std::string image_name;  // As written in the YAML, for diagnostics.
  std::string image_path;  // Resolved against the YAML file's directory.
  double resolution = 0.0;
  Point2 origin = Point2::Zero();
  bool negate = false;
  double occupied_threshold = 0.0;
  double free_threshold = 0.0;
  bool raw_mode = false;  // Trinary and scale classify identically here.
};

std::string Describe(const YAML::Node& node) {
  if (node.IsNull()) return "null";
  if (node.IsScalar()) return node.Scalar().empty() ? "''" : Printable(node.Scalar(), 80);
  YAML::Emitter emitter;
  emitter << YAML::Flow << node;
  return Printable(emitter.c_str(), 80);
}

// Reads the keys of one map YAML file, failing with messages that name it.
class MetadataReader {
 public:
  MetadataReader(const std::string& yaml_path, const YAML::Node& root)
      : yaml_path_(yaml_path), root_(root) {}

  MapMetadata Read() const {
    MapMetadata metadata;
    const YAML::Node image = Required("image");
    if (!image.IsScalar() || image.Scalar().empty()) {
      FailValue("image", image, "must be an image file name");
    }
    metadata.image_name = image.Scalar();
    fs::path image_path(metadata.image_name);
    if (image_path.is_relative()) image_path = fs::path(yaml_path_).parent_path() / image_path;
    metadata.image_path = image_path.string();

    const YAML::Node resolution = Required("resolution");
    metadata.resolution = FiniteNumber("resolution", resolution);
    // Finer than a millimetre or coarser than 10 m is no building map; the
    // footprint and sensor code would spend forever or see nothing.
    if (!(metadata.resolution >= 0.001 && metadata.resolution <= 10.0)) {
      FailValue("resolution", resolution, "must be in 0.001 .. 10 m");
    }

    metadata.origin = Origin();

    const YAML::Node occupied = Required("occupied_thresh");
    const YAML::Node free = Required("free_thresh");
    metadata.occupied_threshold = Threshold("occupied_thresh", occupied);
    metadata.free_threshold = Threshold("free_thresh", free);
    if (metadata.free_threshold >= metadata.occupied_threshold) {
      FailValue("free_thresh", free, "must be < occupied_thresh " + Describe(occupied));
    }

    metadata.negate = Negate();
    metadata.raw_mode = RawMode();
    return metadata;
  }

 private:
  [[noreturn]] void FailValue(const std::string& key, const YAML::Node& value,
                              const std::string& requirement) const {
    Fail(yaml_path_, "key '" + key + "': value " + Describe(value) + " " + requirement);
  }

  YAML::Node Required(const std::string& key) const {
    const YAML::Node node = root_[key];
    if (!node) Fail(yaml_path_, "missing key '" + key + "'");
    return node;
  }

  double FiniteNumber(const std::string& key, const YAML::Node& node) const {
    double value = 0.0;
    if (!node.IsScalar() || !YAML::convert<double>::decode(node, value)) {
      FailValue(key, node, "must be a number");
    }
    if (!std::isfinite(value)) FailValue(key, node, "must be a finite number");
    return value;
  }

  double Threshold(const std::string& key, const YAML::Node& node) const {
    const double value = FiniteNumber(key, node);
    if (value < 0.0 || value > 1.0) FailValue(key, node, "must be in [0, 1]");
    return value;
  }

  Point2 Origin() const {
    const YAML::Node origin = Required("origin");
    const std::string requirement = "must be a list of 3 finite numbers [x, y, yaw]";
    if (!origin.IsSequence() || origin.size() != 3) FailValue("origin", origin, requirement);
    double values[3];
    for (std::size_t i = 0; i < 3; ++i) {
      if (!origin[i].IsScalar() || !YAML::convert<double>::decode(origin[i], values[i]) ||
          !std::isfinite(values[i])) {
        FailValue("origin", origin, requirement);
      }
    }
    // Ignoring a yaw would silently misplace every cell, so refuse instead.
    if (values[2] != 0.0) {
      FailValue("origin", origin, "has a nonzero yaw; rotated origins are unsupported");
    }
    return {values[0], values[1]};
  }

  bool Negate() const {
    const YAML::Node node = root_["negate"];
    if (!node) return false;
    if (node.IsScalar()) {
      int number = 0;
      if (YAML::convert<int>::decode(node, number) && (number == 0 || number == 1)) {
        return number == 1;
      }
      bool flag = false;
      if (YAML::convert<bool>::decode(node, flag)) return flag;
    }
    FailValue("negate", node, "must be 0 or 1 (or false/true)");
  }

  bool RawMode() const {
    const YAML::Node node = root_["mode"];
    if (!node) return false;
    if (node.IsScalar()) {
      if (node.Scalar() == "trinary" || node.Scalar() == "scale") return false;
      if (node.Scalar() == "raw") return true;
    }
    FailValue("mode", node, "must be one of trinary, scale, raw");
  }

  const std::string& yaml_path_;
  const YAML::Node root_;
};

MapMetadata ReadMetadata(const std::string& yaml_path) {
  std::string text;
  const int error = ReadWholeFile(yaml_path, &text);
  if (error == ENOENT) Fail(yaml_path, "file not found");
  if (error == EINVAL || error == EFBIG) Fail(yaml_path, "file " + ReadError(error));
  if (error != 0) Fail(yaml_path, std::string("cannot read file: ") + std::strerror(error));
  // The map's picture given instead of its YAML: say so, not "bad escape".
  const bool pnm = text.size() >= 3 && text[0] == 'P' && text[1] >= '1' && text[1] <= '6' &&
                   std::isspace(static_cast<unsigned char>(text[2]));
  const bool png = text.compare(0, 4, "\x89PNG") == 0;
  const bool jpeg = text.compare(0, 3, "\xff\xd8\xff") == 0;
  if (pnm || png || jpeg) {
    Fail(yaml_path, "this is an image, not a map description: give the map's YAML (ROS map_server: image, "
                    "resolution, origin, thresholds), which names this image");
  }
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& exception) {
    // The position and reason are enough; the "yaml-cpp: " prefix is noise.
    std::string reason = FirstLine(exception.what());
    const std::string prefix = "yaml-cpp: ";
    if (reason.compare(0, prefix.size(), prefix) == 0) reason.erase(0, prefix.size());
    Fail(yaml_path, "not valid YAML: " + reason);
  }
  if (!root.IsMap()) {
    Fail(yaml_path, "top level must be a mapping of keys (image, resolution, origin, ...)");
  }
  return MetadataReader(yaml_path, root).Read();
}

// ---------------------------------------------------------------------------
// Images

// Pixels in image order (row 0 on top), reduced to what classification needs.
struct DecodedImage {
  int width = 0;
  int height = 0;
  int color_channels = 1;
  // Per pixel, the sum of its colour channels, each scaled to 0..255; the
  // sum rather than the mean keeps the averaging exact.
  std::vector<std::uint16_t> channel_sums;
  // Per pixel, whether alpha is 0; empty for images without alpha.
  std::vector<bool> transparent;

  double Shade(std::size_t pixel) const {
    return static_cast<double>(channel_sums[pixel]) / color_channels;
  }
};

// Grid cell indices are ints, so the pixel count must fit one.
void CheckImageSize(const std::string& file, long long width, long long height) {
  if (width <= 0 || height <= 0) {
    Fail(file,
         "image has zero size (" + std::to_string(width) + " x " + std::to_string(height) + ")");
  }
  if (width * height > INT_MAX) {
    Fail(file, "image is too large (" + std::to_string(width) + " x " + std::to_string(height) +
                   " pixels)");
  }
}

std::uint16_t ScaleToByte(std::uint32_t sample, std::uint32_t maxval) {
  if (maxval == 255) return static_cast<std::uint16_t>(sample);
  return static_cast<std::uint16_t>((sample * 255 + maxval / 2) / maxval);
}

// Netpbm P1..P6 (bitmap, graymap, pixmap; plain and raw), detected by magic
// number since PBM bitmaps are often saved with a .pgm extension.
class PnmParser {
 public:
  PnmParser(const std::string& file, const std::string& bytes)
      : file_(file), bytes_(bytes), format_(bytes.substr(0, 2)) {}

  DecodedImage Parse() {
    const char kind = format_[1];
    const bool bitmap = kind == '1' || kind == '4';
    const bool plain = kind <= '3';
    DecodedImage image;
    image.color_channels = (kind == '3' || kind == '6') ? 3 : 1;
    const long long width = HeaderNumber("width");
    const long long height = HeaderNumber("height");
    CheckImageSize(file_, width, height);
    long long maxval = 1;
    if (!bitmap) {
      maxval = HeaderNumber("maxval");
      if (maxval < 1 || maxval > 65535) {
        Fail(file_,
             "bad " + format_ + " header: maxval " + std::to_string(maxval) + " must be in 1..65535");
      }
    }
    // Before allocating for the header's size: the data must be there (raw:
    // every byte; plain: at least one character per sample), with the
    // messages the readers below give.
    const long long samples = width * height * image.color_channels;
    const long long available =
        position_ + 1 < bytes_.size() ? static_cast<long long>(bytes_.size() - position_ - 1) : 0;
    const long long raw_bytes = bitmap ? (width + 7) / 8 * height : samples * (maxval > 255 ? 2 : 1);
    if (!plain && raw_bytes > available) {
      Fail(file_, "truncated " + format_ + " data (expected " + std::to_string(raw_bytes) + " bytes, got " +
                      std::to_string(available) + ")");
    }
    if (plain && samples > available) {
      Fail(file_, "truncated " + format_ + " data (expected " + std::to_string(samples) + " " +
                      (bitmap ? "pixels" : "samples") + ", the file has " + std::to_string(available) +
                      " bytes after its header)");
    }
    image.width = static_cast<int>(width);
    image.height = static_cast<int>(height);
    image.channel_sums.assign(static_cast<std::size_t>(width * height), 0);
    if (bitmap) {
      if (plain) {
        ReadPlainBitmap(&image);
      } else {
        ReadRawBitmap(&image);
      }
      return image;
    }
    maxval_ = static_cast<std::uint32_t>(maxval);
    if (plain) {
      ReadPlainSamples(&image);
    } else {
      ReadRawSamples(&image);
    }
    return image;
  }

 private:
  static bool IsSpace(char c) { return std::isspace(static_cast<unsigned char>(c)) != 0; }

  void SkipSpaceAndComments() {
    while (position_ < bytes_.size()) {
      if (IsSpace(bytes_[position_])) {
        ++position_;
      } else if (bytes_[position_] == '#') {
        while (position_ < bytes_.size() && bytes_[position_] != '\n') ++position_;
      } else {
        break;
      }
    }
  }

  // The next whitespace-delimited token; empty at end of file.
  std::string Token() {
    SkipSpaceAndComments();
    const std::size_t start = position_;
    while (position_ < bytes_.size() && !IsSpace(bytes_[position_]) && bytes_[position_] != '#') {
      ++position_;
    }
    return bytes_.substr(start, position_ - start);
  }

  // A decimal number, or -1 if `token` is not one; caps at a value larger
  // than any legal header field or sample so overflow cannot occur.
  static long long ParseNumber(const std::string& token) {
    if (token.empty() || token.size() > 10) return -1;
    long long value = 0;
    for (const char c : token) {
      if (!std::isdigit(static_cast<unsigned char>(c))) return -1;
      value = value * 10 + (c - '0');
    }
    return value;
  }

  long long HeaderNumber(const std::string& field) {
    const std::string token = Token();
    if (token.empty()) Fail(file_, "truncated " + format_ + " header: missing " + field);
    const long long value = ParseNumber(token);
    if (value < 0) {
      Fail(file_,
           "bad " + format_ + " header: " + field + " '" + Printable(token) + "' is not a number");
    }
    return value;
  }

  // Raw rasters start after exactly one whitespace byte following the header.
  void SkipToRawData(std::size_t expected) {
    ++position_;
    const std::size_t available = position_ < bytes_.size() ? bytes_.size() - position_ : 0;
    if (available < expected) {
      Fail(file_, "truncated " + format_ + " data (expected " + std::to_string(expected) +
                      " bytes, got " + std::to_string(available) + ")");
    }
  }

  void ReadRawBitmap(DecodedImage* image) {
    const std::size_t row_bytes = (static_cast<std::size_t>(image->width) + 7) / 8;
    SkipToRawData(row_bytes * image->height);
    std::size_t pixel = 0;
    for (int row = 0; row < image->height; ++row) {
      const std::size_t row_start = position_ + row * row_bytes;
      for (int column = 0; column < image->width; ++column) {
        const auto byte = static_cast<unsigned char>(bytes_[row_start + column / 8]);
        const bool black = (byte >> (7 - column % 8)) & 1;
        image->channel_sums[pixel++] = black ? 0 : 255;
      }
    }
  }

  void ReadPlainBitmap(DecodedImage* image) {
    // Plain PBM pixels are single digits that need no separating whitespace.
    for (std::size_t pixel = 0; pixel < image->channel_sums.size(); ++pixel) {
      SkipSpaceAndComments();
      if (position_ >= bytes_.size()) {
        Fail(file_, "truncated P1 data (expected " + std::to_string(image->channel_sums.size()) +
                        " pixels, got " + std::to_string(pixel) + ")");
      }
      const char c = bytes_[position_++];
      if (c != '0' && c != '1') {
        Fail(file_, "bad P1 data: pixel " + std::to_string(pixel) + " is '" +
                        Printable(std::string(1, c)) + "', expected 0 or 1");
      }
      image->channel_sums[pixel] = c == '1' ? 0 : 255;
    }
  }

  void CheckSample(long long sample) const {
    if (sample > maxval_) {
      Fail(file_, "bad " + format_ + " data: sample " + std::to_string(sample) +
                      " exceeds maxval " + std::to_string(maxval_));
    }
  }

  void ReadRawSamples(DecodedImage* image) {
    const std::size_t bytes_per_sample = maxval_ > 255 ? 2 : 1;
    const std::size_t samples = image->channel_sums.size() * image->color_channels;
    SkipToRawData(samples * bytes_per_sample);
    const auto* data = reinterpret_cast<const unsigned char*>(bytes_.data() + position_);
    for (std::size_t i = 0; i < samples; ++i) {
      // 16-bit samples are big-endian.
      const std::uint32_t sample =
          bytes_per_sample == 2 ? (std::uint32_t{data[2 * i]} << 8) | data[2 * i + 1] : data[i];
      CheckSample(sample);
      image->channel_sums[i / image->color_channels] += ScaleToByte(sample, maxval_);
    }
  }

  void ReadPlainSamples(DecodedImage* image) {
    const std::size_t samples = image->channel_sums.size() * image->color_channels;
    for (std::size_t i = 0; i < samples; ++i) {
      const std::string token = Token();
      if (token.empty()) {
        Fail(file_, "truncated " + format_ + " data (expected " + std::to_string(samples) +
                        " samples, got " + std::to_string(i) + ")");
      }
      const long long sample = ParseNumber(token);
      if (sample < 0) {
        Fail(file_, "bad " + format_ + " data: sample " + std::to_string(i) + " '" +
                        Printable(token) + "' is not a number");
      }
      CheckSample(sample);
      image->channel_sums[i / image->color_channels] +=
          ScaleToByte(static_cast<std::uint32_t>(sample), maxval_);
    }
  }

  const std::string& file_;
  const std::string& bytes_;
  const std::string format_;  // "P1".."P6", for diagnostics.
  std::size_t position_ = 2;
  std::uint32_t maxval_ = 255;
};

template <typename Sample>
void CopyPixels(const cv::Mat& mat, int color_channels, std::uint32_t maxval, DecodedImage* image) {
  const int channels = mat.channels();
  const bool has_alpha = channels > color_channels;
  if (has_alpha) image->transparent.assign(image->channel_sums.size(), false);
  std::size_t pixel = 0;
  for (int row = 0; row < mat.rows; ++row) {
    const Sample* samples = mat.ptr<Sample>(row);
    for (int column = 0; column < mat.cols; ++column, ++pixel, samples += channels) {
      for (int channel = 0; channel < color_channels; ++channel) {
        image->channel_sums[pixel] += ScaleToByte(samples[channel], maxval);
      }
      if (has_alpha) image->transparent[pixel] = samples[channels - 1] == 0;
    }
  }
}

// PNG and whatever else OpenCV reads; channels are gray, gray + alpha, BGR or
// BGRA.
DecodedImage DecodeWithOpenCv(const std::string& file, const std::string& bytes) {
  if (bytes.size() > static_cast<std::size_t>(INT_MAX)) Fail(file, "image file is too large");
  // libpng reports a truncated file on stderr before OpenCV gives up; a PNG
  // must end with its IEND chunk, so check that first and keep one line.
  static const std::string kPngSignature("\x89PNG\r\n\x1a\n", 8);
  static const std::string kPngEnd("IEND\xae\x42\x60\x82", 8);
  if (bytes.compare(0, kPngSignature.size(), kPngSignature) == 0 &&
      (bytes.size() < kPngSignature.size() + kPngEnd.size() ||
       bytes.compare(bytes.size() - kPngEnd.size(), kPngEnd.size(), kPngEnd) != 0)) {
    Fail(file, "truncated PNG (no IEND chunk at the end)");
  }
  cv::Mat mat;
  try {
    mat = cv::imdecode(cv::_InputArray(reinterpret_cast<const uchar*>(bytes.data()),
                                       static_cast<int>(bytes.size())),
                       cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& exception) {
    Fail(file, "cannot decode image: " + FirstLine(exception.what()));
  }
  if (mat.empty()) Fail(file, "unrecognised image format or corrupt image data");
  if (mat.depth() != CV_8U && mat.depth() != CV_16U) {
    Fail(file, "unsupported pixel depth (only 8- and 16-bit images are supported)");
  }
  CheckImageSize(file, mat.cols, mat.rows);
  DecodedImage image;
  image.width = mat.cols;
  image.height = mat.rows;
  image.color_channels = mat.channels() >= 3 ? 3 : 1;
  image.channel_sums.assign(static_cast<std::size_t>(mat.cols) * mat.rows, 0);
  if (mat.depth() == CV_8U) {
    CopyPixels<std::uint8_t>(mat, image.color_channels, 255, &image);
  } else {
    CopyPixels<std::uint16_t>(mat, image.color_channels, 65535, &image);
  }
  return image;
}

DecodedImage ReadImage(const std::string& yaml_path, const MapMetadata& metadata) {
  const std::string& file = metadata.image_path;
  std::string bytes;
  const int error = ReadWholeFile(file, &bytes);
  if (error != 0) {
    // Name the file as written and, if different, where it was looked for.
    std::string detail = "key 'image': file '" + metadata.image_name + "'";
    if (file != metadata.image_name) detail += " (at '" + file + "')";
    Fail(yaml_path, detail + (error == ENOENT ? " not found" : " " + ReadError(error)));
  }
  if (bytes.empty()) Fail(file, "empty image file");
  if (bytes.size() >= 2 && bytes[0] == 'P' && bytes[1] >= '1' && bytes[1] <= '6') {
    return PnmParser(file, bytes).Parse();
  }
  return DecodeWithOpenCv(file, bytes);
}

TerrainCell Classify(const MapMetadata& metadata, const DecodedImage& image, std::size_t pixel) {
  const double shade = image.Shade(pixel);
  double occupancy = 0.0;
  if (metadata.raw_mode) {
    const double percent = std::round(shade);
    if (percent > 100.0) return TerrainCell::kUnknown;
    occupancy = percent / 100.0;
  } else {
    if (!image.transparent.empty() && image.transparent[pixel]) return TerrainCell::kUnknown;
    occupancy = metadata.negate ? shade / 255.0 : (255.0 - shade) / 255.0;
  }
  if (occupancy > metadata.occupied_threshold) return TerrainCell::kOccupied;
  if (occupancy < metadata.free_threshold) return TerrainCell::kFree;
  return TerrainCell::kUnknown;
}

// ---------------------------------------------------------------------------
// Saving

// Shortest text that reads back as exactly `value`; fixed notation because
// some YAML readers take exponent forms like 1e-05 for strings.
std::string YamlNumber(double value) {
  char buffer[400];
  const auto result =
      std::to_chars(buffer, buffer + sizeof buffer, value, std::chars_format::fixed);
  std::string text(buffer, result.ptr);
  if (text.find('.') == std::string::npos) text += ".0";
  return text;
}

// A file written under a temporary name in its target's directory and renamed
// over the target by Commit; the temporary is removed if never committed.
class PendingFile {
 public:
  PendingFile(const fs::path& target, const std::string& contents) : target_(target.string()) {
    static std::atomic<unsigned> counter{0};
    int fd = -1;
    // O_EXCL makes the name ours; another saver may hold the previous one.
    for (int attempt = 0; attempt < 100 && fd < 0; ++attempt) {
      temporary_ =
          (target.parent_path() / ("." + target.filename().string() + ".tmp." +
                                   std::to_string(getpid()) + "." + std::to_string(counter++)))
              .string();
      fd = open(temporary_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
      if (fd < 0 && errno != EEXIST) break;
    }
    if (fd < 0) {
      const int error = errno;
      temporary_.clear();
      FailWith(error);
    }
    std::size_t written = 0;
    while (written < contents.size()) {
      const ssize_t count = write(fd, contents.data() + written, contents.size() - written);
      if (count < 0 && errno == EINTR) continue;
      if (count < 0) {
        const int error = errno;
        close(fd);
        FailWith(error);
      }
      written += static_cast<std::size_t>(count);
    }
    // Without fsync a crash after the rename could leave an empty target.
    if (fsync(fd) != 0) {
      const int error = errno;
      close(fd);
      FailWith(error);
    }
    if (close(fd) != 0) FailWith(errno);
  }
  PendingFile(const PendingFile&) = delete;
  PendingFile& operator=(const PendingFile&) = delete;
  ~PendingFile() {
    if (!temporary_.empty()) unlink(temporary_.c_str());
  }

  void Commit() {
    if (rename(temporary_.c_str(), target_.c_str()) != 0) FailWith(errno);
    temporary_.clear();
  }

 private:
  // Throwing from the constructor skips the destructor, so clean up here.
  [[noreturn]] void FailWith(int error) {
    if (!temporary_.empty()) unlink(temporary_.c_str());
    temporary_.clear();
    Fail(target_, std::string("cannot write file: ") + std::strerror(error));
  }

  const std::string target_;
  std::string temporary_;
};

void CheckSavable(const GroundTruthMap& map, const std::string& yaml_path) {
  const GridLimits& limits = map.limits();
  const std::string prefix = "cannot save map: ";
  if (limits.width <= 0 || limits.height <= 0) {
    Fail(yaml_path, prefix + "it has zero size (" + std::to_string(limits.width) + " x " +
                        std::to_string(limits.height) + ")");
  }
  if (!std::isfinite(limits.resolution) || limits.resolution <= 0.0) {
    Fail(yaml_path, prefix + "resolution " + FormatNumber(limits.resolution) +
                        " must be a finite number > 0");
  }
  if (!std::isfinite(limits.origin.x()) || !std::isfinite(limits.origin.y())) {
    Fail(yaml_path, prefix + "origin (" + FormatNumber(limits.origin.x()) + ", " +
                        FormatNumber(limits.origin.y()) + ") must be finite");
  }
  const std::vector<TerrainCell>& cells = map.cells.cells();
  if (std::find(cells.begin(), cells.end(), TerrainCell::kFree) == cells.end()) {
    Fail(yaml_path, prefix + "it has no free cells, so it could not be loaded back");
  }
}

}  // namespace

GroundTruthMap LoadRosMap(const std::string& yaml_path) {
  const MapMetadata metadata = ReadMetadata(yaml_path);
  const DecodedImage image = ReadImage(yaml_path, metadata);
  GridLimits limits;
  limits.resolution = metadata.resolution;
  limits.origin = metadata.origin;
  limits.width = image.width;
  limits.height = image.height;
  GroundTruthMap map;
  map.cells = Grid<TerrainCell>(limits, TerrainCell::kUnknown);
  map.name = fs::path(yaml_path).stem().string();
  bool any_free = false;
  std::size_t pixel = 0;
  for (int row = 0; row < image.height; ++row) {
    for (int column = 0; column < image.width; ++column, ++pixel) {
      const TerrainCell cell = Classify(metadata, image, pixel);
      any_free = any_free || cell == TerrainCell::kFree;
      // Image row 0 is the top of the map, grid row 0 the bottom.
      map.cells.at(column, image.height - 1 - row) = cell;
    }
  }
  if (!any_free) Fail(yaml_path, "map has no free cells");
  return map;
}

void SaveRosMap(const GroundTruthMap& map, const std::string& yaml_path) {
  const fs::path yaml_file(yaml_path);
  if (!yaml_file.has_filename()) Fail(yaml_path, "cannot save map: not a file name");
  const std::string image_name = yaml_file.stem().string() + ".pgm";
  const fs::path image_file = yaml_file.parent_path() / image_name;
  if (image_file == yaml_file) {
    Fail(yaml_path, "cannot save map: the image '" + image_name + "' would replace the YAML file");
  }
  CheckSavable(map, yaml_path);

  const GridLimits& limits = map.limits();
  std::string pgm =
      "P5\n" + std::to_string(limits.width) + " " + std::to_string(limits.height) + "\n255\n";
  pgm.reserve(pgm.size() + static_cast<std::size_t>(limits.CellCount()));
  for (int y = limits.height - 1; y >= 0; --y) {
    for (int x = 0; x < limits.width; ++x) {
      switch (map.cells.at(x, y)) {
        case TerrainCell::kFree:
          pgm += static_cast<char>(kSavedFree);
          break;
        case TerrainCell::kOccupied:
          pgm += static_cast<char>(kSavedOccupied);
          break;
        case TerrainCell::kUnknown:
          pgm += static_cast<char>(kSavedUnknown);
          break;
      }
    }
  }

  YAML::Emitter image_scalar;  // Quotes the name only if YAML needs it.
  image_scalar << image_name;
  const std::string yaml =
      std::string("image: ") + image_scalar.c_str() + "\n" +
      "resolution: " + YamlNumber(limits.resolution) + "\n" + "origin: [" +
      YamlNumber(limits.origin.x()) + ", " + YamlNumber(limits.origin.y()) + ", 0.0]\n" +
      "negate: 0\n" + "occupied_thresh: " + YamlNumber(kSavedOccupiedThreshold) + "\n" +
      "free_thresh: " + YamlNumber(kSavedFreeThreshold) + "\n" + "mode: trinary\n";

  PendingFile pending_image(image_file, pgm);
  PendingFile pending_yaml(yaml_file, yaml);
  // Image first: the YAML must never name an image that is not there yet.
  pending_image.Commit();
  pending_yaml.Commit();
}

}  // namespace rendezvous
