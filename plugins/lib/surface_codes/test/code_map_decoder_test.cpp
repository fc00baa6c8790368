#include "surface_codes/code_map_decoder.h"

#include "surface_codes/code_map.h"

#include <gtest/gtest.h>

namespace pushflow::surface_codes {
namespace {

// A 4-level book whose class c sits at (c, 2c, 3c) mm; class 5 is empty.
CodeBook make_book() {
  std::vector<Eigen::Vector3f> points;
  std::vector<uint32_t> classes;
  for (uint32_t c = 0; c < 16; ++c) {
    if (c == 5) continue;
    points.emplace_back(0.001f * c, 0.002f * c, 0.003f * c);
    classes.push_back(c);
  }
  return CodeBook::from_assignment(4, points, classes, 0);
}

TEST(CodeMapDecoder, SyntheticCodeMapDecodesToExactPointsAndPixels) {
  const CodeBook book = make_book();
  cv::Mat class_map(8, 8, CV_32SC1, cv::Scalar(kNoClass));
  class_map.at<int>(0, 0) = 3;
  class_map.at<int>(2, 7) = 15;   // row 2, col 7
  class_map.at<int>(7, 1) = 5;    // the empty class: skipped
  class_map.at<int>(4, 4) = 8;
  // A 16-pixel RoI over the image square [99.5, 131.5) x [199.5, 231.5): scale 2, stride 2 RoI pixels per cell.
  const RoiGeometry roi = RoiGeometry::from_square(99.5, 199.5, 32.0, 16);

  pushflow::msg::Correspondences out;
  CodeMapDecodeStats stats;
  const pushflow::Status status = decode_code_map(class_map_to_channels(class_map, 4), roi, book, {}, &out, &stats);
  ASSERT_TRUE(status.ok()) << status.message();
  EXPECT_EQ(stats.mask_cells, 4);
  EXPECT_EQ(stats.empty_class_cells, 1);
  ASSERT_EQ(out.pair_size(), 3);
  EXPECT_DOUBLE_EQ(out.cell_px(), 4.0);  // 2 image pixels per RoI pixel, 2 RoI pixels per cell

  // Cell (col j, row i) covers 4 x 4 image pixels starting at (100 + 4 j, 200 + 4 i): centre +1.5.
  const auto& first = out.pair(0);
  EXPECT_DOUBLE_EQ(first.u(), 101.5);
  EXPECT_DOUBLE_EQ(first.v(), 201.5);
  EXPECT_FLOAT_EQ(first.x(), 0.003f);
  EXPECT_FLOAT_EQ(first.z(), 0.009f);
  const auto& second = out.pair(1);  // row-major: (row 2, col 7) before (row 4, col 4)
  EXPECT_DOUBLE_EQ(second.u(), 100 + 4 * 7 + 1.5);
  EXPECT_DOUBLE_EQ(second.v(), 200 + 4 * 2 + 1.5);
  EXPECT_FLOAT_EQ(second.y(), 0.030f);
  const auto& third = out.pair(2);
  EXPECT_DOUBLE_EQ(third.u(), 117.5);
  EXPECT_DOUBLE_EQ(third.v(), 217.5);
  EXPECT_FLOAT_EQ(third.x(), 0.008f);
}

TEST(CodeMapDecoder, ThresholdsReadProbabilitiesOrLogits) {
  const CodeBook book = make_book();
  std::vector<cv::Mat> logits;
  for (int c = 0; c < 5; ++c) logits.push_back(cv::Mat(1, 1, CV_32FC1, cv::Scalar(-3.0f)));
  logits[0].at<float>(0, 0) = 2.0f;  // object
  logits[1].at<float>(0, 0) = 0.7f;  // MSB 1: class 0b1000 = 8
  const RoiGeometry roi = RoiGeometry::from_square(-0.5, -0.5, 2.0, 2);
  pushflow::msg::Correspondences out;
  ASSERT_TRUE(decode_code_map(logits, roi, book, {0.0f, 0.0f}, &out).ok());
  ASSERT_EQ(out.pair_size(), 1);
  EXPECT_FLOAT_EQ(out.pair(0).x(), 0.008f);
  // Read as probabilities, 0.7 is still a 1 but the mask of 2.0 too; a logit of -3 is 0 either way.
  ASSERT_TRUE(decode_code_map(logits, roi, book, {}, &out).ok());
  EXPECT_EQ(out.pair_size(), 1);
  logits[0].at<float>(0, 0) = 0.3f;
  ASSERT_TRUE(decode_code_map(logits, roi, book, {}, &out).ok());
  EXPECT_EQ(out.pair_size(), 0);
}

TEST(CodeMapDecoder, RejectsChannelsThatDoNotFitTheBook) {
  const CodeBook book = make_book();
  const RoiGeometry roi = RoiGeometry::from_square(0, 0, 16, 16);
  pushflow::msg::Correspondences out;
  std::vector<cv::Mat> three(3, cv::Mat::zeros(8, 8, CV_32FC1));
  const pushflow::Status count = decode_code_map(three, roi, book, {}, &out);
  EXPECT_FALSE(count.ok());
  EXPECT_NE(count.message().find("5"), std::string::npos);
  std::vector<cv::Mat> wrong_type(5, cv::Mat::zeros(8, 8, CV_8UC1));
  EXPECT_FALSE(decode_code_map(wrong_type, roi, book, {}, &out).ok());
  std::vector<cv::Mat> not_square(5, cv::Mat::zeros(8, 4, CV_32FC1));
  EXPECT_FALSE(decode_code_map(not_square, roi, book, {}, &out).ok());
}

TEST(CodeMap, BlobChannelsAreViewsInChannelOrder) {
  const int sizes[] = {1, 3, 2, 2};
  cv::Mat blob(4, sizes, CV_32F);
  for (int i = 0; i < 12; ++i) blob.ptr<float>()[i] = static_cast<float>(i);
  std::vector<cv::Mat> channels;
  ASSERT_TRUE(split_blob_channels(blob, &channels).ok());
  ASSERT_EQ(channels.size(), 3u);
  EXPECT_EQ(channels[2].at<float>(1, 0), 10.0f);  // channel 2, row 1, col 0 = 2 * 4 + 1 * 2 + 0
  blob.ptr<float>()[10] = -1.0f;
  EXPECT_EQ(channels[2].at<float>(1, 0), -1.0f);

  const int two_images[] = {2, 3, 2, 2};
  EXPECT_FALSE(split_blob_channels(cv::Mat(4, two_images, CV_32F), &channels).ok());
}

TEST(CodeMap, ClassMapToChannelsPutsTheMostSignificantBitFirst) {
  cv::Mat class_map(1, 2, CV_32SC1);
  class_map.at<int>(0, 0) = 0b1011;
  class_map.at<int>(0, 1) = kNoClass;
  const auto channels = class_map_to_channels(class_map, 4);
  ASSERT_EQ(channels.size(), 5u);
  EXPECT_EQ(channels[0].at<float>(0, 0), 1.0f);
  EXPECT_EQ(channels[0].at<float>(0, 1), 0.0f);
  EXPECT_EQ(channels[1].at<float>(0, 0), 1.0f);
  EXPECT_EQ(channels[2].at<float>(0, 0), 0.0f);
  EXPECT_EQ(channels[3].at<float>(0, 0), 1.0f);
  EXPECT_EQ(channels[4].at<float>(0, 0), 1.0f);
}

}  // namespace
}  // namespace pushflow::surface_codes
