#include "mvpc_testbed/localisation/tag_family.h"

#include <apriltag/apriltag.h>
#include <apriltag/tag16h5.h>
#include <apriltag/tag25h9.h>
#include <apriltag/tag36h10.h>
#include <apriltag/tag36h11.h>
#include <apriltag/tagCircle21h7.h>
#include <apriltag/tagCircle49h12.h>
#include <apriltag/tagCustom48h12.h>
#include <apriltag/tagStandard41h12.h>
#include <apriltag/tagStandard52h13.h>

#include <cstdlib>
#include <stdexcept>

namespace mvpc::localisation {
namespace {

struct FamilyFactory {
  const char* name;
  apriltag_family_t* (*create)();
  void (*destroy)(apriltag_family_t*);
};

constexpr FamilyFactory kFamilies[] = {
    {"tag36h11", tag36h11_create, tag36h11_destroy},
    {"tag36h10", tag36h10_create, tag36h10_destroy},
    {"tag25h9", tag25h9_create, tag25h9_destroy},
    {"tag16h5", tag16h5_create, tag16h5_destroy},
    {"tagCircle21h7", tagCircle21h7_create, tagCircle21h7_destroy},
    {"tagCircle49h12", tagCircle49h12_create, tagCircle49h12_destroy},
    {"tagCustom48h12", tagCustom48h12_create, tagCustom48h12_destroy},
    {"tagStandard41h12", tagStandard41h12_create, tagStandard41h12_destroy},
    {"tagStandard52h13", tagStandard52h13_create, tagStandard52h13_destroy},
};

}  // namespace

TagFamily::TagFamily(const std::string& name) : name_(name) {
  for (const FamilyFactory& factory : kFamilies) {
    if (name == factory.name) {
      family_ = factory.create();
      destroy_ = factory.destroy;
      return;
    }
  }
  std::string known;
  for (const FamilyFactory& factory : kFamilies) known += std::string(" ") + factory.name;
  throw std::invalid_argument("family: unknown AprilTag family '" + name + "' (known:" + known +
                              ")");
}

TagFamily::~TagFamily() { destroy_(family_); }

int TagFamily::codes() const { return static_cast<int>(family_->ncodes); }
int TagFamily::widthAtBorder() const { return family_->width_at_border; }
int TagFamily::totalWidth() const { return family_->total_width; }

cv::Mat TagFamily::bitmap(int id) const {
  if (id < 0 || id >= codes())
    throw std::invalid_argument("tag id " + std::to_string(id) + " is not in " + name_ + " (0.." +
                                std::to_string(codes() - 1) + ")");
  image_u8_t* image = apriltag_to_image(family_, id);
  const cv::Mat copy =
      cv::Mat(image->height, image->width, CV_8UC1, image->buf, image->stride).clone();
  // Debian's libapriltag does not export image_u8_destroy; it frees exactly these two.
  std::free(image->buf);
  std::free(image);
  return copy;
}

}  // namespace mvpc::localisation
