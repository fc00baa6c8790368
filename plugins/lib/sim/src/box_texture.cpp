#include <sim/box_texture.h>

#include <sim/seeded_random.h>

#include <opencv2/imgproc.hpp>

#include <string>

namespace pushflow::sim {
namespace {

// Colours in BGR.
const cv::Scalar kBoard(98, 150, 196);
const cv::Scalar kInk(38, 36, 44);
const cv::Scalar kRedInk(40, 40, 170);
const cv::Scalar kTape(60, 128, 170);
const cv::Scalar kLabel(232, 236, 238);

enum Face { kMinusY = 0, kPlusX, kPlusY, kMinusX, kPlusZ, kMinusZ };

// Smooth random field in [-1, 1]: coarse noise upsampled, like the uneven tone of board.
cv::Mat smooth_noise(cv::Size size, int cell_px, SeededRandom& random) {
  cv::Mat coarse(size.height / cell_px + 2, size.width / cell_px + 2, CV_32FC1);
  for (int r = 0; r < coarse.rows; ++r)
    for (int c = 0; c < coarse.cols; ++c) coarse.at<float>(r, c) = static_cast<float>(random.uniform(-1, 1));
  cv::Mat fine;
  cv::resize(coarse, fine, cv::Size(coarse.cols * cell_px, coarse.rows * cell_px), 0, 0, cv::INTER_CUBIC);
  return fine(cv::Rect(0, 0, size.width, size.height)).clone();
}

void text(cv::Mat& img, const std::string& s, cv::Point at, double scale, const cv::Scalar& colour, int thickness) {
  cv::putText(img, s, at, cv::FONT_HERSHEY_DUPLEX, scale, colour, thickness, cv::LINE_AA);
}

void up_arrow(cv::Mat& img, cv::Point base, int length, const cv::Scalar& colour) {
  cv::arrowedLine(img, base, base - cv::Point(0, length), colour, 6, cv::LINE_AA, 0, 0.35);
}

void handle_hole(cv::Mat& face) {
  const cv::Point centre(face.cols / 2, face.rows * 3 / 10);
  const cv::Size half(face.cols / 7, face.rows / 22);
  cv::ellipse(face, centre, half, 0, 0, 360, cv::Scalar(20, 24, 30), cv::FILLED, cv::LINE_AA);
  cv::ellipse(face, centre, half + cv::Size(3, 3), 0, 0, 360, cv::Scalar(70, 110, 150), 2, cv::LINE_AA);
}

void barcode(cv::Mat& img, cv::Rect area, SeededRandom& random) {
  cv::rectangle(img, area, kLabel, cv::FILLED);
  int x = area.x + 6;
  while (x < area.x + area.width - 8) {
    const int w = 1 + static_cast<int>(random.uniform(0, 3.99));
    cv::rectangle(img, cv::Rect(x, area.y + 5, w, area.height - 18), kInk, cv::FILLED);
    x += w + 1 + static_cast<int>(random.uniform(0, 2.99));
  }
}

void shipping_label(cv::Mat& img, cv::Rect area) {
  cv::rectangle(img, area, kLabel, cv::FILLED);
  cv::rectangle(img, area, cv::Scalar(150, 150, 150), 1);
  for (int i = 0; i < 4; ++i) {
    const int y = area.y + 14 + i * (area.height - 20) / 4;
    cv::line(img, cv::Point(area.x + 8, y), cv::Point(area.x + area.width - 8 - 14 * i, y), kInk, 2, cv::LINE_AA);
  }
}

// A band of packing tape: darker, slightly glossy, with ragged ends.
void tape(cv::Mat& img, cv::Rect band) {
  cv::Mat roi = img(band & cv::Rect(0, 0, img.cols, img.rows));
  cv::Mat colour(roi.size(), roi.type(), kTape);
  cv::addWeighted(roi, 0.35, colour, 0.65, 0, roi);
  for (int i = 0; i < roi.cols; i += 23) cv::line(roi, cv::Point(i, 0), cv::Point(i + 9, roi.rows), kTape + cv::Scalar(18, 18, 18), 1);
}

}  // namespace

cv::Mat draw_box_texture(const BoxTextureLayout& layout, uint64_t seed) {
  SeededRandom random(seed);
  cv::Mat img(layout.height_px, layout.width_px, CV_8UC3, cv::Scalar(30, 30, 30));

  // Board tone with blotches and the faint vertical ribs of the corrugation.
  const cv::Mat tone = smooth_noise(img.size(), 24, random);
  for (int r = 0; r < img.rows; ++r) {
    for (int c = 0; c < img.cols; ++c) {
      const double shade = 1.0 + 0.07 * tone.at<float>(r, c) + ((c % 9) < 2 ? -0.025 : 0.0);
      cv::Vec3b& px = img.at<cv::Vec3b>(r, c);
      for (int k = 0; k < 3; ++k) px[k] = cv::saturate_cast<uchar>(kBoard[k] * shade);
    }
  }
  // Keep the gutter between faces dark so that bleeding at face edges reads as a cut edge.
  cv::Mat board = img.clone();
  img.setTo(cv::Scalar(60, 90, 120));
  for (const cv::Rect& r : layout.face_rects) board(r).copyTo(img(r));

  auto face = [&](Face f) { return img(layout.face_rects[f]); };

  // -y (long side, usually against the bumper): brand print and orientation arrows.
  {
    cv::Mat m = face(kMinusY);
    text(m, "PUSHFLOW", cv::Point(14, m.rows / 2), 1.0, kInk, 3);
    text(m, "MOVING BOX L", cv::Point(16, m.rows / 2 + 30), 0.55, kInk, 1);
    up_arrow(m, cv::Point(m.cols - 48, m.rows - 24), 60, kInk);
    up_arrow(m, cv::Point(m.cols - 22, m.rows - 24), 60, kInk);
  }
  // +x (short side): handle, big numeral, tape wrapping down from the top.
  {
    cv::Mat m = face(kPlusX);
    handle_hole(m);
    text(m, "1", cv::Point(m.cols / 5, m.rows - 40), 3.0, kInk, 6);
    text(m, "KEEP DRY", cv::Point(m.cols / 2 - 10, m.rows - 30), 0.55, kInk, 1);
    tape(m, cv::Rect(m.cols / 2 - 24, 0, 48, m.rows / 8));
  }
  // +y (long side, far from the robot): fragile warning and barcode.
  {
    cv::Mat m = face(kPlusY);
    cv::rectangle(m, cv::Rect(20, 22, 150, 50), kRedInk, 3);
    text(m, "FRAGILE", cv::Point(30, 60), 1.0, kRedInk, 2);
    barcode(m, cv::Rect(m.cols - 150, m.rows - 70, 130, 55), random);
    cv::circle(m, cv::Point(56, m.rows - 56), 28, kInk, 3, cv::LINE_AA);
    cv::line(m, cv::Point(36, m.rows - 36), cv::Point(76, m.rows - 76), kInk, 3);
  }
  // -x (short side): handle, a different numeral, recycling-style ring, tape.
  {
    cv::Mat m = face(kMinusX);
    handle_hole(m);
    text(m, "2", cv::Point(m.cols - 70, m.rows - 40), 3.0, kInk, 6);
    cv::circle(m, cv::Point(m.cols / 4, m.rows * 2 / 3), 26, kInk, 4, cv::LINE_AA);
    cv::arrowedLine(m, cv::Point(m.cols / 4 - 26, m.rows * 2 / 3), cv::Point(m.cols / 4 - 26, m.rows * 2 / 3 - 14),
                    kInk, 4, cv::LINE_AA, 0, 0.8);
    tape(m, cv::Rect(m.cols / 2 - 24, 0, 48, m.rows / 8));
  }
  // +z (top): flap seam along x under a tape band, shipping label in one corner, print.
  {
    cv::Mat m = face(kPlusZ);
    cv::line(m, cv::Point(0, m.rows / 2), cv::Point(m.cols, m.rows / 2), cv::Scalar(40, 70, 100), 2);
    shipping_label(m, cv::Rect(m.cols - 130, 10, 115, 52));
    text(m, "TOP", cv::Point(24, m.rows - 22), 1.2, kInk, 3);
    up_arrow(m, cv::Point(130, m.rows - 14), 46, kInk);
    tape(m, cv::Rect(0, m.rows / 2 - 24, m.cols, 48));
  }
  // -z (bottom): tape band and a stamp.
  {
    cv::Mat m = face(kMinusZ);
    tape(m, cv::Rect(0, m.rows / 2 - 24, m.cols, 48));
    cv::circle(m, cv::Point(70, 60), 34, kRedInk, 2, cv::LINE_AA);
    text(m, "QC", cv::Point(50, 70), 0.9, kRedInk, 2);
    text(m, "BOTTOM", cv::Point(m.cols - 160, m.rows - 20), 0.9, kInk, 2);
  }
  // Slightly darker cut edges all round each face.
  for (const cv::Rect& r : layout.face_rects) cv::rectangle(img, r, cv::Scalar(62, 100, 140), 2);
  return img;
}

}  // namespace pushflow::sim
