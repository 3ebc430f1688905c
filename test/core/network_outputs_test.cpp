#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "stairnet/network_outputs.hpp"

namespace stairnet {
namespace {

TEST(NetworkOutputs, AllocatesTheStairNetShapes) {
  NetworkOutputs outputs;
  outputs.allocate(512, 64, 32);
  for (int type = 0; type < kLineTypeCount; ++type) {
    EXPECT_EQ(outputs.confidence[type].dims, 4);
    EXPECT_EQ(outputs.confidence[type].size[1], 1);
    EXPECT_EQ(outputs.location[type].size[1], kLocationChannels);
    EXPECT_EQ(outputs.location[type].size[2], 64);
    EXPECT_EQ(outputs.location[type].size[3], 32);
  }
  EXPECT_EQ(outputs.segmentation.size[1], kSegmentationClasses);
  EXPECT_EQ(outputs.segmentation.size[2], 512);
  EXPECT_EQ(outputs.depth.size[3], 512);
  EXPECT_EQ(outputs.gridRows(), 64);
  EXPECT_EQ(outputs.gridCols(), 32);
  EXPECT_EQ(outputs.inputSize(), 512);
  // A cell is 512 / 32 = 16 pixels wide and 512 / 64 = 8 tall.
  EXPECT_FLOAT_EQ(outputs.cellWidth(), 16.0f);
  EXPECT_FLOAT_EQ(outputs.cellHeight(), 8.0f);
  EXPECT_EQ(cv::countNonZero(outputs.segmentationMap(2)), 0);
}

TEST(NetworkOutputs, ReallocationKeepsTheBuffersAndZeroesThem) {
  NetworkOutputs outputs;
  outputs.allocate(64, 8, 4);
  const uchar* depth_data = outputs.depth.data;
  outputs.depthMap().at<float>(3, 5) = 0.5f;
  outputs.confidenceMap(LineType::kConcave).at<float>(1, 2) = 0.9f;
  outputs.allocate(64, 8, 4);
  EXPECT_EQ(outputs.depth.data, depth_data);
  EXPECT_FLOAT_EQ(outputs.depthMap().at<float>(3, 5), 0.0f);
  EXPECT_FLOAT_EQ(outputs.confidenceMap(LineType::kConcave).at<float>(1, 2), 0.0f);
}

TEST(NetworkOutputs, RejectsNonPositiveShapesNamingThem) {
  NetworkOutputs outputs;
  try {
    outputs.allocate(0, 64, 32);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("input size 0"), std::string::npos) << error.what();
  }
  EXPECT_THROW(outputs.allocate(512, 64, -1), std::invalid_argument);
}

TEST(NetworkOutputs, ChannelViewsShareTheBlobsMemory) {
  NetworkOutputs outputs;
  outputs.allocate(32, 4, 2);
  // Channel kEndX of the convex location blob, row 3, column 1: element (0, 2, 3, 1).
  outputs.locationMap(LineType::kConvex, kEndX).at<float>(3, 1) = 0.25f;
  const int index[] = {0, kEndX, 3, 1};
  EXPECT_FLOAT_EQ(outputs.location[0].at<float>(index), 0.25f);
  // Logits of class 1 at (10, 20): element (0, 1, 10, 20).
  outputs.segmentationMap(1).at<float>(10, 20) = -2.0f;
  const int seg_index[] = {0, 1, 10, 20};
  EXPECT_FLOAT_EQ(outputs.segmentation.at<float>(seg_index), -2.0f);
  const cv::Mat view = outputs.segmentationMap(1);
  EXPECT_EQ(view.rows, 32);
  EXPECT_EQ(view.cols, 32);
  EXPECT_EQ(view.type(), CV_32F);
}

TEST(NetworkOutputs, BlobChannelRejectsOtherShapesAndChannels) {
  const cv::Mat plain(4, 4, CV_32F, cv::Scalar(0));
  EXPECT_THROW(blobChannel(plain, 0), std::invalid_argument);
  const int shape[] = {1, 3, 2, 2};
  const cv::Mat doubles(4, shape, CV_64F, cv::Scalar(0));
  EXPECT_THROW(blobChannel(doubles, 0), std::invalid_argument);
  const cv::Mat blob(4, shape, CV_32F, cv::Scalar(0));
  try {
    blobChannel(blob, 3);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("channel 3 out of range"), std::string::npos)
        << error.what();
  }
  EXPECT_THROW(blobChannel(blob, -1), std::invalid_argument);
}

TEST(NetworkOutputs, OutputNamesFollowTheFieldOrder) {
  EXPECT_STREQ(kOutputNames[0], "conf_convex");
  EXPECT_STREQ(kOutputNames[1], "loc_convex");
  EXPECT_STREQ(kOutputNames[2], "conf_concave");
  EXPECT_STREQ(kOutputNames[3], "loc_concave");
  EXPECT_STREQ(kOutputNames[4], "segmentation");
  EXPECT_STREQ(kOutputNames[5], "depth");
}

}  // namespace
}  // namespace stairnet
