// Synthetic tag images for the detector and tracking tests: a tag36h11 bitmap (AprilTag's
// own family image) warped with OpenCV onto a quadrilateral known exactly in the OpenCV
// pixel convention (pixel centres at integers), antialiased by 8x8 supersampling so that
// the edges sit where the geometry puts them, not on the pixel grid.
#pragma once

#include <array>
#include <opencv2/imgproc.hpp>

#include "mvpc_testbed/localisation/tag_family.h"

namespace mvpc::localisation::test {

// Corners of the black square in the order of TagDetection::corners: the bitmap's
// bottom-left, bottom-right, top-right, top-left (row 0 of the bitmap at the top).
using Quad = std::array<cv::Point2d, 4>;

class Tag36h11Bitmaps {
 public:
  Tag36h11Bitmaps() : family_("tag36h11") {}
  // CV_8UC1, total_width^2 cells (10x10 for tag36h11: a white ring, the black border, data).
  cv::Mat bitmap(int id) const { return family_.bitmap(id); }
  // The black square's outer edge in bitmap cell coordinates (cell centres at integers).
  double blackFirst() const { return borderCells() - 0.5; }
  double blackLast() const { return family_.totalWidth() - borderCells() - 0.5; }

 private:
  int borderCells() const { return (family_.totalWidth() - family_.widthAtBorder()) / 2; }
  localisation::TagFamily family_;
};

// Draws tag `id` onto `image` (CV_8UC1) with its black square at `quad`.
inline void drawTag(cv::Mat& image, const Tag36h11Bitmaps& bitmaps, int id, const Quad& quad) {
  constexpr int kSuper = 8;
  const cv::Mat bitmap = bitmaps.bitmap(id);
  const double a = bitmaps.blackFirst(), b = bitmaps.blackLast();
  const std::array<cv::Point2f, 4> cells = {cv::Point2f(a, b), cv::Point2f(b, b), cv::Point2f(b, a),
                                            cv::Point2f(a, a)};
  // Patch around the whole bitmap (white ring included) in image pixels.
  cv::Mat cell_to_image = cv::getPerspectiveTransform(
      cells.data(), std::array<cv::Point2f, 4>{cv::Point2f(quad[0]), cv::Point2f(quad[1]),
                                               cv::Point2f(quad[2]), cv::Point2f(quad[3])}
                        .data());
  const double w = bitmap.cols - 0.5;
  std::vector<cv::Point2d> outline = {{-0.5, -0.5}, {w, -0.5}, {w, w}, {-0.5, w}}, projected;
  cv::perspectiveTransform(outline, projected, cell_to_image);
  cv::Rect patch = cv::boundingRect(std::vector<cv::Point2f>(projected.begin(), projected.end()));
  patch = (patch + cv::Point(-2, -2) + cv::Size(4, 4)) & cv::Rect(0, 0, image.cols, image.rows);
  // Image pixel x <-> supersampled pixel u of the patch: u = S (x - x0) + (S - 1) / 2, so that
  // averaging each SxS block (INTER_AREA) gives the pixel centred at the integer x.
  const double offset = (kSuper - 1) / 2.0;
  cv::Mat image_to_super = (cv::Mat_<double>(3, 3) << kSuper, 0, offset - kSuper * patch.x, 0,
                            kSuper, offset - kSuper * patch.y, 0, 0, 1);
  const cv::Mat cell_to_super = image_to_super * cell_to_image;
  const cv::Size super_size(patch.width * kSuper, patch.height * kSuper);
  cv::Mat value, coverage;
  cv::warpPerspective(bitmap, value, cell_to_super, super_size, cv::INTER_NEAREST,
                      cv::BORDER_CONSTANT, 0);
  cv::warpPerspective(cv::Mat(bitmap.size(), CV_8UC1, cv::Scalar(255)), coverage, cell_to_super,
                      super_size, cv::INTER_NEAREST, cv::BORDER_CONSTANT, 0);
  cv::Mat value_f, coverage_f;
  value.convertTo(value_f, CV_32F);
  coverage.convertTo(coverage_f, CV_32F, 1.0 / 255.0);
  cv::resize(value_f, value_f, patch.size(), 0, 0, cv::INTER_AREA);
  cv::resize(coverage_f, coverage_f, patch.size(), 0, 0, cv::INTER_AREA);
  cv::Mat target = image(patch);
  for (int r = 0; r < patch.height; ++r) {
    for (int c = 0; c < patch.width; ++c) {
      const float alpha = coverage_f.at<float>(r, c);
      const float mixed = target.at<uint8_t>(r, c) * (1.0f - alpha) + value_f.at<float>(r, c);
      target.at<uint8_t>(r, c) = cv::saturate_cast<uint8_t>(mixed);
    }
  }
}

// A square tag of edge `size` px centred at `centre`, its bitmap x axis at `angle` (rad) from
// the image x axis (counter-clockwise as seen on screen, i.e. towards -y).
inline Quad squareQuad(const cv::Point2d& centre, double size, double angle) {
  const cv::Point2d x_axis(std::cos(angle), -std::sin(angle));
  const cv::Point2d up(-std::sin(angle), -std::cos(angle));  // bitmap bottom -> top
  const double h = size / 2;
  return {centre - h * x_axis - h * up, centre + h * x_axis - h * up, centre + h * x_axis + h * up,
          centre - h * x_axis + h * up};
}

}  // namespace mvpc::localisation::test
