// An AprilTag family by name (tag36h11, ...), owned for its lifetime, and its tags'
// bitmaps: the one place that maps names to the library's create/destroy functions, for
// the detector, the simulator's renderer and the tests that draw tags.
#pragma once

#include <opencv2/core.hpp>
#include <string>

struct apriltag_family;

namespace mvpc::localisation {

class TagFamily {
 public:
  // Throws std::invalid_argument naming the unknown family and the known ones.
  explicit TagFamily(const std::string& name);
  ~TagFamily();
  TagFamily(const TagFamily&) = delete;
  TagFamily& operator=(const TagFamily&) = delete;

  apriltag_family* get() const { return family_; }
  const std::string& name() const { return name_; }
  int codes() const;          // ids 0 .. codes() - 1
  int widthAtBorder() const;  // cells across the black square's outer edge
  int totalWidth() const;     // cells across the whole bitmap (white ring included)
  // Tag `id`'s bitmap, CV_8UC1 totalWidth() x totalWidth(), 0 black, 255 white, row 0 at
  // the top. Throws std::invalid_argument for an id outside the family.
  cv::Mat bitmap(int id) const;

 private:
  std::string name_;
  apriltag_family* family_ = nullptr;
  void (*destroy_)(apriltag_family*) = nullptr;
};

}  // namespace mvpc::localisation
