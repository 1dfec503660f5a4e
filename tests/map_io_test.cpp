// Tests for loading and saving ROS map_server maps: every image format, the
// classification rules, placement in the metric frame, the round trip, and
// the one-line diagnostics for each kind of bad input.
#include "simulator/world/map_io.h"

#include <doctest/doctest.h>
#include <stdlib.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <system_error>
#include <vector>

#include "common/input_error.h"

#ifndef RENDEZVOUS_SOURCE_DIR
#error "RENDEZVOUS_SOURCE_DIR must name the repository root, where maps/intel/intel.yaml lives"
#endif

#include "tests/temp_dir.h"

namespace rendezvous {
namespace {

namespace fs = std::filesystem;

using testing::TempDir;

using YamlKeys = std::map<std::string, std::string>;

// The keys of a valid map YAML; tests override or erase single keys.
YamlKeys ValidKeys(const std::string& image) {
  return {{"image", image}, {"resolution", "0.1"},       {"origin", "[0.0, 0.0, 0.0]"},
          {"negate", "0"},  {"occupied_thresh", "0.65"}, {"free_thresh", "0.196"}};
}

std::string YamlText(const YamlKeys& keys) {
  std::string text;
  for (const auto& [key, value] : keys) text += key + ": " + value + "\n";
  return text;
}

std::string P5(int width, int height, const std::vector<std::uint8_t>& pixels) {
  return "P5\n" + std::to_string(width) + " " + std::to_string(height) + "\n255\n" +
         std::string(pixels.begin(), pixels.end());
}

// The map as text, top row first: '.' free, '#' occupied, '?' unknown, rows
// separated by '/'.
std::string Picture(const GroundTruthMap& map) {
  std::string picture;
  for (int y = map.limits().height - 1; y >= 0; --y) {
    for (int x = 0; x < map.limits().width; ++x) {
      switch (map.cells.at(x, y)) {
        case TerrainCell::kFree:
          picture += '.';
          break;
        case TerrainCell::kOccupied:
          picture += '#';
          break;
        case TerrainCell::kUnknown:
          picture += '?';
          break;
      }
    }
    if (y > 0) picture += '/';
  }
  return picture;
}

// Writes `image_bytes` as `image_name` and a YAML naming it, and loads them.
GroundTruthMap LoadWith(const TempDir& dir, const std::string& image_name,
                        const std::string& image_bytes, const YamlKeys& keys) {
  dir.Write(image_name, image_bytes);
  return LoadRosMap(dir.Write("map.yaml", YamlText(keys)));
}

// Loads `yaml_path` expecting an InputError whose message is one line holding
// every fragment.
void CheckLoadFails(const std::string& yaml_path, const std::vector<std::string>& fragments) {
  std::string message;
  try {
    LoadRosMap(yaml_path);
    FAIL_CHECK("LoadRosMap did not throw for " << yaml_path);
    return;
  } catch (const InputError& error) {
    message = error.what();
  }
  INFO("message: " << message);
  CHECK(message.find('\n') == std::string::npos);
  for (const std::string& fragment : fragments) {
    INFO("fragment: " << fragment);
    CHECK(message.find(fragment) != std::string::npos);
  }
}

// A YAML with one key replaced (or erased, for an empty value) must fail
// naming the YAML file and each fragment.
void CheckKeyFails(const std::string& key, const std::string& value,
                   const std::vector<std::string>& fragments) {
  TempDir dir;
  dir.Write("map.pgm", P5(2, 1, {254, 0}));
  YamlKeys keys = ValidKeys("map.pgm");
  if (value.empty()) {
    keys.erase(key);
  } else {
    keys[key] = value;
  }
  const std::string yaml = dir.Write("map.yaml", YamlText(keys));
  std::vector<std::string> expected = fragments;
  expected.push_back(yaml + ": ");
  CheckLoadFails(yaml, expected);
}

// A valid YAML whose image holds `image_bytes` must fail with the image file
// and each fragment in the message.
void CheckImageFails(const std::string& image_bytes, const std::vector<std::string>& fragments) {
  TempDir dir;
  const std::string image = dir.Write("map.pgm", image_bytes);
  std::vector<std::string> expected = fragments;
  expected.push_back(image + ": ");
  CheckLoadFails(dir.Write("map.yaml", YamlText(ValidKeys("map.pgm"))), expected);
}

TEST_CASE("map io: P5 graymap pixels are classified by map_server's thresholds") {
  TempDir dir;
  // With occupied 0.65 and free 0.196, p = (255 - v) / 255 puts 89 just
  // above occupied, 90 just below, 205 just above free and 206 just below.
  const GroundTruthMap map =
      LoadWith(dir, "map.pgm", P5(7, 1, {0, 89, 90, 205, 206, 254, 255}), ValidKeys("map.pgm"));
  CHECK(Picture(map) == "##??...");
  CHECK(map.name == "map");
  CHECK(map.limits().resolution == 0.1);
}

TEST_CASE("map io: the top image row becomes the highest grid row") {
  TempDir dir;
  // 2 x 3 image; only the top-left pixel is free.
  const GroundTruthMap map =
      LoadWith(dir, "map.pgm", P5(2, 3, {254, 0, 0, 0, 0, 0}), ValidKeys("map.pgm"));
  CHECK(map.limits().width == 2);
  CHECK(map.limits().height == 3);
  CHECK(map.cells.at(0, 2) == TerrainCell::kFree);
  CHECK(map.cells.at(0, 0) == TerrainCell::kOccupied);
  CHECK(Picture(map) == ".#/##/##");
}

TEST_CASE("map io: origin is the lower-left corner of cell (0, 0)") {
  TempDir dir;
  YamlKeys keys = ValidKeys("map.pgm");
  keys["origin"] = "[1.5, -2.0, 0.0]";
  keys["resolution"] = "0.25";
  const GroundTruthMap map = LoadWith(dir, "map.pgm", P5(2, 3, {254, 0, 0, 0, 0, 0}), keys);
  CHECK(map.limits().origin.x() == doctest::Approx(1.5));
  CHECK(map.limits().origin.y() == doctest::Approx(-2.0));
  const Point2 first_center = map.limits().CenterOf({0, 0});
  CHECK(first_center.x() == doctest::Approx(1.625));
  CHECK(first_center.y() == doctest::Approx(-1.875));
  // The free top-left pixel is cell (0, 2), centred at (1.625, -1.375).
  CHECK(map.IsFree(Point2(1.625, -1.375)));
  CHECK(map.IsFree(Point2(1.51, -1.26)));
  CHECK_FALSE(map.IsFree(Point2(1.625, -1.875)));
  CHECK_FALSE(map.IsFree(Point2(1.49, -1.375)));  // Just outside the map.
}

TEST_CASE("map io: P2 graymap with comments and a small maxval is scaled to 8 bits") {
  TempDir dir;
  // 7 of 15 scales to 119, p = 0.53: unknown.
  const std::string image =
      "P2\n# drawn by hand\n3 # width\n  2\n# maxval follows\n15\n0 15 7\n# second row\n15 15 0\n";
  const GroundTruthMap map = LoadWith(dir, "map.pgm", image, ValidKeys("map.pgm"));
  CHECK(Picture(map) == "#.?/..#");
}

TEST_CASE("map io: P4 bitmap saved as .pgm loads with 1 = occupied") {
  TempDir dir;
  // 10 pixels per row, padded to 2 bytes: row 0 = 1000000001, row 1 = 0110000000.
  const std::string image = std::string("P4\n10 2\n") + "\x80\x40" + std::string("\x60\x00", 2);
  const GroundTruthMap map =
      LoadWith(dir, "bitmap.pgm", std::string(image.data(), image.size()), ValidKeys("bitmap.pgm"));
  CHECK(Picture(map) == "#........#/.##.......");
}

TEST_CASE("map io: P1 plain bitmap accepts digits without separators") {
  TempDir dir;
  const GroundTruthMap map =
      LoadWith(dir, "map.pbm", "P1\n# comment\n4 2\n1001\n0 1 1 0\n", ValidKeys("map.pbm"));
  CHECK(Picture(map) == "#..#/.##.");
}

TEST_CASE("map io: colour PNM pixels are the mean of their channels") {
  TempDir dir;
  // Means 255 (free), 85 (p = 0.67, occupied) and 170 (p = 0.33, unknown).
  const std::string raw = std::string("P6\n3 1\n255\n") + "\xff\xff\xff" +
                          std::string("\x00\x00\xff", 3) + std::string("\xff\xff\x00", 3);
  CHECK(Picture(LoadWith(dir, "raw.ppm", raw, ValidKeys("raw.ppm"))) == ".#?");
  const std::string plain = "P3\n3 1\n255\n255 255 255  0 0 255  255 255 0\n";
  CHECK(Picture(LoadWith(dir, "plain.ppm", plain, ValidKeys("plain.ppm"))) == ".#?");
}

TEST_CASE("map io: 16-bit P5 is big-endian and scaled to 8 bits") {
  TempDir dir;
  // 65535 -> 255 free, 0 -> occupied, 205 * 257 = 52685 -> 205 unknown.
  const std::string image =
      std::string("P5\n3 1\n65535\n") + std::string("\xff\xff\x00\x00", 4) + "\xcd\xcd";
  CHECK(Picture(LoadWith(dir, "map.pgm", image, ValidKeys("map.pgm"))) == ".#?");
}

TEST_CASE("map io: PNG images load through OpenCV") {
  TempDir dir;
  const YamlKeys keys = ValidKeys("map.png");

  SUBCASE("8-bit grey") {
    const cv::Mat gray = (cv::Mat_<std::uint8_t>(2, 2) << 254, 0, 205, 254);
    REQUIRE(cv::imwrite(dir.File("map.png"), gray));
    CHECK(Picture(LoadRosMap(dir.Write("map.yaml", YamlText(keys)))) == ".#/?.");
  }
  SUBCASE("16-bit grey") {
    const cv::Mat gray = (cv::Mat_<std::uint16_t>(1, 3) << 65535, 0, 52685);
    REQUIRE(cv::imwrite(dir.File("map.png"), gray));
    CHECK(Picture(LoadRosMap(dir.Write("map.yaml", YamlText(keys)))) == ".#?");
  }
  SUBCASE("colour with alpha: channels averaged, alpha 0 unknown") {
    cv::Mat bgra(1, 4, CV_8UC4);
    bgra.at<cv::Vec4b>(0, 0) = {255, 255, 255, 255};
    bgra.at<cv::Vec4b>(0, 1) = {0, 0, 255, 255};    // Mean 85: occupied.
    bgra.at<cv::Vec4b>(0, 2) = {255, 255, 0, 255};  // Mean 170: unknown.
    bgra.at<cv::Vec4b>(0, 3) = {255, 255, 255, 0};  // White but transparent.
    REQUIRE(cv::imwrite(dir.File("map.png"), bgra));
    CHECK(Picture(LoadRosMap(dir.Write("map.yaml", YamlText(keys)))) == ".#??");
  }
}

TEST_CASE("map io: negate swaps black and white") {
  TempDir dir;
  YamlKeys keys = ValidKeys("map.pgm");
  const std::string image = P5(3, 1, {0, 255, 128});

  SUBCASE("as 1") { keys["negate"] = "1"; }
  SUBCASE("as true") { keys["negate"] = "true"; }
  CHECK(Picture(LoadWith(dir, "map.pgm", image, keys)) == ".#?");
}

TEST_CASE("map io: negate defaults to 0 and mode to trinary") {
  TempDir dir;
  YamlKeys keys = ValidKeys("map.pgm");
  keys.erase("negate");
  CHECK(Picture(LoadWith(dir, "map.pgm", P5(3, 1, {0, 255, 205}), keys)) == "#.?");
}

TEST_CASE("map io: scale mode classifies like trinary") {
  TempDir dir;
  YamlKeys keys = ValidKeys("map.pgm");
  keys["mode"] = "scale";
  CHECK(Picture(LoadWith(dir, "map.pgm", P5(7, 1, {0, 89, 90, 205, 206, 254, 255}), keys)) ==
        "##??...");
}

TEST_CASE("map io: raw mode reads pixels as occupancy percent") {
  TempDir dir;
  YamlKeys keys = ValidKeys("map.pgm");
  keys["mode"] = "raw";
  // 19% < 19.6% is free, 20% and 65% are in between, 66% and 100% are
  // occupied, anything over 100 (255 is ROS's unknown) is unknown.
  const std::string image = P5(8, 1, {0, 19, 20, 65, 66, 100, 101, 255});

  SUBCASE("negate 0") {}
  SUBCASE("negate is ignored") { keys["negate"] = "1"; }
  CHECK(Picture(LoadWith(dir, "map.pgm", image, keys)) == "..??##??");
}

TEST_CASE("map io: unknown extra keys are ignored") {
  TempDir dir;
  YamlKeys keys = ValidKeys("map.pgm");
  keys["mode"] = "trinary";
  keys["custom_metadata"] = "{floor: 2, notes: [a, b]}";
  keys["free_thresh_comment"] = "anything";
  CHECK(Picture(LoadWith(dir, "map.pgm", P5(2, 1, {254, 0}), keys)) == ".#");
}

TEST_CASE("map io: image paths are relative to the YAML's directory unless absolute") {
  TempDir dir;
  fs::create_directory(dir.File("images"));
  dir.Write("images/map.pgm", P5(2, 1, {254, 0}));
  CHECK(Picture(LoadRosMap(dir.Write("map.yaml", YamlText(ValidKeys("images/map.pgm"))))) == ".#");
  fs::create_directory(dir.File("elsewhere"));
  const std::string yaml =
      dir.Write("elsewhere/absolute.yaml", YamlText(ValidKeys(dir.File("images/map.pgm"))));
  const GroundTruthMap map = LoadRosMap(yaml);
  CHECK(Picture(map) == ".#");
  CHECK(map.name == "absolute");
}

GroundTruthMap PatternMap(const GridLimits& limits, int seed) {
  GroundTruthMap map;
  map.cells = Grid<TerrainCell>(limits, TerrainCell::kFree);
  for (int y = 0; y < limits.height; ++y) {
    for (int x = 0; x < limits.width; ++x) {
      const int kind = (x * 7 + y * 13 + seed) % 5;
      if (kind == 0) map.cells.at(x, y) = TerrainCell::kOccupied;
      if (kind == 1) map.cells.at(x, y) = TerrainCell::kUnknown;
    }
  }
  return map;
}

std::string ReadText(const std::string& path) {
  std::ifstream stream(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(stream), {});
}

TEST_CASE("map io: SaveRosMap output loads back identically") {
  TempDir dir;
  GridLimits limits;
  limits.resolution = 0.05;
  limits.origin = Point2(-12.35, 7.1);
  limits.width = 37;
  limits.height = 23;
  const GroundTruthMap original = PatternMap(limits, 0);
  const std::string yaml = dir.File("saved.yaml");
  SaveRosMap(original, yaml);

  const GroundTruthMap loaded = LoadRosMap(yaml);
  CHECK(loaded.name == "saved");
  CHECK(loaded.limits().width == limits.width);
  CHECK(loaded.limits().height == limits.height);
  CHECK(loaded.limits().resolution == limits.resolution);
  CHECK(loaded.limits().origin.x() == limits.origin.x());
  CHECK(loaded.limits().origin.y() == limits.origin.y());
  CHECK(Picture(loaded) == Picture(original));
  CHECK(dir.Entries() == std::vector<std::string>{"saved.pgm", "saved.yaml"});

  const std::string text = ReadText(yaml);
  INFO("yaml: " << text);
  CHECK(text.find("image: saved.pgm\n") != std::string::npos);
  CHECK(text.find("resolution: 0.05\n") != std::string::npos);
  CHECK(text.find("origin: [-12.35, 7.1, 0.0]\n") != std::string::npos);
  CHECK(text.find("negate: 0\n") != std::string::npos);
  CHECK(text.find("occupied_thresh: 0.65\n") != std::string::npos);
  CHECK(text.find("free_thresh: 0.196\n") != std::string::npos);
  CHECK(text.find("mode: trinary\n") != std::string::npos);

  // map_saver's pixel values, top row first.
  const std::string pgm = ReadText(dir.File("saved.pgm"));
  const std::string header = "P5\n37 23\n255\n";
  REQUIRE(pgm.size() == header.size() + 37 * 23);
  CHECK(pgm.substr(0, header.size()) == header);
  const auto pixel = [&](int x, int y) {
    return static_cast<std::uint8_t>(pgm[header.size() + (22 - y) * 37 + x]);
  };
  CHECK(pixel(0, 0) == 0);     // (0 + 0) % 5 == 0: occupied.
  CHECK(pixel(0, 22) == 205);  // (22 * 13) % 5 == 1: unknown.
  CHECK(pixel(1, 0) == 254);   // 7 % 5 == 2: free.
}

TEST_CASE("map io: SaveRosMap replaces existing files") {
  TempDir dir;
  GridLimits limits;
  limits.width = 5;
  limits.height = 4;
  const std::string yaml = dir.File("map.yaml");
  SaveRosMap(PatternMap(limits, 0), yaml);
  limits.width = 6;
  const GroundTruthMap second = PatternMap(limits, 3);
  SaveRosMap(second, yaml);
  CHECK(Picture(LoadRosMap(yaml)) == Picture(second));
  CHECK(dir.Entries() == std::vector<std::string>{"map.pgm", "map.yaml"});
}

TEST_CASE("map io: SaveRosMap failures throw and leave no temporary files") {
  TempDir dir;
  GridLimits limits;
  limits.width = 3;
  limits.height = 3;
  const GroundTruthMap map = PatternMap(limits, 0);

  SUBCASE("missing directory") {
    const std::string yaml = dir.File("missing/map.yaml");
    CHECK_THROWS_WITH_AS(SaveRosMap(map, yaml),
                         doctest::Contains(dir.File("missing/map.pgm").c_str()), InputError);
  }
  SUBCASE("YAML target is a directory") {
    fs::create_directory(dir.File("map.yaml"));
    CHECK_THROWS_WITH_AS(SaveRosMap(map, dir.File("map.yaml")),
                         doctest::Contains((dir.File("map.yaml") + ": cannot write file").c_str()),
                         InputError);
    // The image was already in place; only the YAML rename failed.
    CHECK(dir.Entries() == std::vector<std::string>{"map.pgm", "map.yaml"});
  }
  SUBCASE("map without free cells") {
    GroundTruthMap walls;
    walls.cells = Grid<TerrainCell>(limits, TerrainCell::kOccupied);
    CHECK_THROWS_WITH_AS(SaveRosMap(walls, dir.File("map.yaml")),
                         doctest::Contains("no free cells"), InputError);
    CHECK(dir.Entries().empty());
  }
  SUBCASE("empty map") {
    CHECK_THROWS_WITH_AS(SaveRosMap(GroundTruthMap{}, dir.File("map.yaml")),
                         doctest::Contains("zero size"), InputError);
    CHECK(dir.Entries().empty());
  }
}

TEST_CASE("map io: missing, unreadable and garbled YAML files are reported") {
  TempDir dir;
  SUBCASE("missing") {
    CheckLoadFails(dir.File("nope.yaml"), {dir.File("nope.yaml") + ": file not found"});
  }
  SUBCASE("directory") {
    fs::create_directory(dir.File("dir.yaml"));
    CheckLoadFails(dir.File("dir.yaml"), {dir.File("dir.yaml") + ": cannot read file"});
  }
  SUBCASE("not YAML") {
    const std::string yaml = dir.Write("map.yaml", "image: [unclosed\nresolution: 0.05\n");
    CheckLoadFails(yaml, {yaml + ": not valid YAML: ", "line 2"});
  }
  SUBCASE("not a mapping") {
    const std::string yaml = dir.Write("map.yaml", "- image\n- resolution\n");
    CheckLoadFails(yaml, {yaml + ": top level must be a mapping"});
  }
  SUBCASE("empty") {
    const std::string yaml = dir.Write("map.yaml", "");
    CheckLoadFails(yaml, {yaml + ": top level must be a mapping"});
  }
}

TEST_CASE("map io: each required key is reported when missing") {
  for (const std::string key :
       {"image", "resolution", "origin", "occupied_thresh", "free_thresh"}) {
    CAPTURE(key);
    CheckKeyFails(key, "", {"missing key '" + key + "'"});
  }
}

TEST_CASE("map io: bad resolutions are reported with key and value") {
  CheckKeyFails("resolution", "0", {"key 'resolution': value 0 must be in 0.001 .. 10 m"});
  CheckKeyFails("resolution", "-0.05", {"key 'resolution': value -0.05 must be in 0.001 .. 10 m"});
  // 1e-9 once hung the footprint code; 1e9 gave a free area of 3.8e22 m^2.
  CheckKeyFails("resolution", "1e-9", {"key 'resolution': value 1e-9 must be in 0.001 .. 10 m"});
  CheckKeyFails("resolution", "1e9", {"key 'resolution': value 1e9 must be in 0.001 .. 10 m"});
  CheckKeyFails("resolution", ".nan", {"key 'resolution': value .nan must be a finite number"});
  CheckKeyFails("resolution", ".inf", {"key 'resolution': value .inf must be a finite number"});
  CheckKeyFails("resolution", "nan", {"key 'resolution': value nan must be a number"});
  CheckKeyFails("resolution", "fine", {"key 'resolution': value fine must be a number"});
  CheckKeyFails("resolution", "0.05m", {"key 'resolution': value 0.05m must be a number"});
  CheckKeyFails("resolution", "[0.05]", {"key 'resolution': value [0.05] must be a number"});
  CheckKeyFails("resolution", "~", {"key 'resolution': value null must be a number"});
}

TEST_CASE("map io: bad thresholds are reported with key and value") {
  CheckKeyFails("occupied_thresh", "1.5", {"key 'occupied_thresh': value 1.5 must be in [0, 1]"});
  CheckKeyFails("free_thresh", "-0.1", {"key 'free_thresh': value -0.1 must be in [0, 1]"});
  CheckKeyFails("free_thresh", "high", {"key 'free_thresh': value high must be a number"});
  CheckKeyFails("free_thresh", "0.7",
                {"key 'free_thresh': value 0.7 must be < occupied_thresh 0.65"});
  CheckKeyFails("free_thresh", "0.65",
                {"key 'free_thresh': value 0.65 must be < occupied_thresh 0.65"});
}

TEST_CASE("map io: bad origin, negate and mode are reported with key and value") {
  CheckKeyFails("origin", "[a, 0.0, 0.0]",
                {"key 'origin': value [a, 0.0, 0.0] must be a list of 3 finite numbers"});
  CheckKeyFails("origin", "[0.0, 0.0]", {"key 'origin': value [0.0, 0.0] must be a list of 3"});
  CheckKeyFails("origin", "5", {"key 'origin': value 5 must be a list of 3"});
  CheckKeyFails("origin", "[0.0, .nan, 0.0]", {"key 'origin': value [0.0, .nan, 0.0] must be"});
  CheckKeyFails("origin", "[1.0, 2.0, 0.5]",
                {"key 'origin': value [1.0, 2.0, 0.5]", "rotated origins are unsupported"});
  CheckKeyFails("negate", "2", {"key 'negate': value 2 must be 0 or 1"});
  CheckKeyFails("negate", "maybe", {"key 'negate': value maybe must be 0 or 1"});
  CheckKeyFails("mode", "fancy", {"key 'mode': value fancy must be one of trinary, scale, raw"});
  CheckKeyFails("image", "[a.pgm]", {"key 'image': value [a.pgm] must be an image file name"});
  CheckKeyFails("image", "\"\"", {"key 'image': value '' must be an image file name"});
}

TEST_CASE("map io: a missing or unreadable image file is reported under key 'image'") {
  TempDir dir;
  const std::string yaml = dir.Write("map.yaml", YamlText(ValidKeys("x.pgm")));
  CheckLoadFails(yaml, {yaml + ": key 'image': file 'x.pgm'", dir.File("x.pgm"), "not found"});
  fs::create_directory(dir.File("x.pgm"));
  CheckLoadFails(yaml, {yaml + ": key 'image': file 'x.pgm'", "cannot be read"});
}

TEST_CASE("map io: garbled and truncated images are reported with the image file") {
  CheckImageFails("", {"empty image file"});
  CheckImageFails("GARBAGE, not an image at all", {"unrecognised image format"});
  CheckImageFails(std::string("\x89PNG\r\n\x1a\n", 8) + "truncated",
                  {"truncated PNG (no IEND chunk at the end)"});
  CheckImageFails("P5\n4 4\n255\nabc", {"truncated P5 data (expected 16 bytes, got 3)"});
  CheckImageFails("P5\n4 4\n255", {"truncated P5 data (expected 16 bytes, got 0)"});
  CheckImageFails("P5\n4 4\n65535\n" + std::string(20, '\xff'),
                  {"truncated P5 data (expected 32 bytes, got 20)"});
  CheckImageFails("P4\n10 2\n\xff", {"truncated P4 data (expected 4 bytes, got 1)"});
  CheckImageFails("P2\n3 2\n255\n1 2 3 4\n", {"truncated P2 data (expected 6 samples, got 4)"});
  CheckImageFails("P1\n3 2\n1 0 1\n", {"truncated P1 data (expected 6 pixels, got 3)"});
  CheckImageFails("P5\n4", {"truncated P5 header: missing height"});
  CheckImageFails("P5\nfour 4\n255\n", {"bad P5 header: width 'four' is not a number"});
  CheckImageFails("P5\n0 4\n255\n", {"image has zero size (0 x 4)"});
  CheckImageFails("P5\n2 1\n0\n\0\0", {"maxval 0 must be in 1..65535"});
  CheckImageFails("P5\n2 1\n100\n\x20\x80", {"bad P5 data: sample 128 exceeds maxval 100"});
  CheckImageFails("P2\n2 1\n255\n12 x\n", {"bad P2 data: sample 1 'x' is not a number"});
  CheckImageFails("P2\n2 1\n255\n12 300\n", {"bad P2 data: sample 300 exceeds maxval 255"});
  CheckImageFails("P1\n2 1\n12\n", {"bad P1 data: pixel 1 is '2', expected 0 or 1"});
  CheckImageFails("P5\n100000 100000\n255\n", {"image is too large (100000 x 100000 pixels)"});
  // A header claiming 30000 x 30000 in a 1 KB file once allocated 1.86 GB first.
  CheckImageFails("P5\n30000 30000\n255\n" + std::string(1000, '\x80'),
                  {"truncated P5 data (expected 900000000 bytes, got 1000)"});
  CheckImageFails("P2\n30000 30000\n255\n1 2 3\n",
                  {"truncated P2 data (expected 900000000 samples, the file has 6 bytes after its header)"});
}

TEST_CASE("map io: an image that is not a regular file is refused before reading") {
  // /dev/zero never ends: reading it once ended in bad_alloc.
  TempDir dir;
  const std::string yaml = dir.Write("map.yaml", YamlText(ValidKeys("/dev/zero")));
  CheckLoadFails(yaml, {yaml + ": key 'image': file '/dev/zero' is not a regular file"});
}

TEST_CASE("map io: a map without free cells is rejected") {
  TempDir dir;
  dir.Write("map.pgm", P5(3, 1, {0, 205, 0}));
  const std::string yaml = dir.Write("map.yaml", YamlText(ValidKeys("map.pgm")));
  CheckLoadFails(yaml, {yaml + ": map has no free cells"});
}

TEST_CASE("map io: the shipped Intel map loads with its size and a plausible free area") {
  const GroundTruthMap map = LoadRosMap(RENDEZVOUS_SOURCE_DIR "/maps/intel/intel.yaml");
  CHECK(map.name == "intel");
  CHECK(map.limits().width == 586);
  CHECK(map.limits().height == 587);
  CHECK(map.limits().resolution == 0.05);
  int free_cells = 0;
  for (const TerrainCell cell : map.cells.cells()) free_cells += cell == TerrainCell::kFree;
  const double free_area = free_cells * map.limits().CellArea();
  MESSAGE("Intel free area: " << free_area << " m^2 (" << free_cells << " cells)");
  // Measured 484 m^2; the band catches threshold or row-order regressions.
  CHECK(free_area > 420.0);
  CHECK(free_area < 550.0);
}

}  // namespace
}  // namespace rendezvous
