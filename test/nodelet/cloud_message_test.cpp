#include "stairnet_ros/cloud_message.hpp"

#include <gtest/gtest.h>
#include <pcl_conversions/pcl_conversions.h>
#include <sensor_msgs/point_cloud2_iterator.h>

namespace stairnet_ros {
namespace {

stairnet::SurfaceCloud threePoints() {
  stairnet::SurfaceCloud cloud;
  for (int i = 0; i < 3; ++i) {
    stairnet::SurfacePoint p;
    p.x = 0.1f * i;
    p.y = -0.2f * i;
    p.z = 1.0f + i;
    p.r = static_cast<std::uint8_t>(10 * i);
    p.g = static_cast<std::uint8_t>(20 + i);
    p.b = 250;
    cloud.push_back(p);
  }
  return cloud;
}

std_msgs::Header header() {
  std_msgs::Header h;
  h.stamp = ros::Time(12, 345);
  h.frame_id = "camera_color_optical_frame";
  return h;
}

TEST(CloudMessage, ColouredCloudRoundTripsThroughPclConversions) {
  const stairnet::SurfaceCloud cloud = threePoints();
  sensor_msgs::PointCloud2 message;
  toPointCloud2(cloud, true, header(), message);
  EXPECT_EQ(message.header.stamp, ros::Time(12, 345));
  EXPECT_EQ(message.header.frame_id, "camera_color_optical_frame");
  EXPECT_EQ(message.width, 3u);
  EXPECT_EQ(message.height, 1u);
  EXPECT_TRUE(message.is_dense);

  pcl::PointCloud<pcl::PointXYZRGB> back;
  pcl::fromROSMsg(message, back);
  ASSERT_EQ(back.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_FLOAT_EQ(back[i].x, cloud[i].x);
    EXPECT_FLOAT_EQ(back[i].y, cloud[i].y);
    EXPECT_FLOAT_EQ(back[i].z, cloud[i].z);
    EXPECT_EQ(back[i].r, cloud[i].r);
    EXPECT_EQ(back[i].g, cloud[i].g);
    EXPECT_EQ(back[i].b, cloud[i].b);
  }

  // Same fields and layout as pcl_conversions writes.
  sensor_msgs::PointCloud2 reference;
  pcl::toROSMsg(cloud, reference);
  ASSERT_EQ(message.fields.size(), reference.fields.size());
  for (std::size_t i = 0; i < reference.fields.size(); ++i) {
    EXPECT_EQ(message.fields[i].name, reference.fields[i].name);
    EXPECT_EQ(message.fields[i].offset, reference.fields[i].offset);
    EXPECT_EQ(message.fields[i].datatype, reference.fields[i].datatype);
  }
  EXPECT_EQ(message.point_step, reference.point_step);
}

TEST(CloudMessage, XyzOnlyCloudHasNoColourField) {
  const stairnet::SurfaceCloud cloud = threePoints();
  sensor_msgs::PointCloud2 message;
  toPointCloud2(cloud, false, header(), message);
  ASSERT_EQ(message.fields.size(), 3u);
  EXPECT_EQ(message.point_step, 16u);
  sensor_msgs::PointCloud2ConstIterator<float> x(message, "x"), z(message, "z");
  for (std::size_t i = 0; i < 3; ++i, ++x, ++z) {
    EXPECT_FLOAT_EQ(*x, cloud[i].x);
    EXPECT_FLOAT_EQ(*z, cloud[i].z);
  }
}

TEST(CloudMessage, EmptyCloudIsAValidEmptyMessage) {
  sensor_msgs::PointCloud2 message;
  toPointCloud2(stairnet::SurfaceCloud(), true, header(), message);
  EXPECT_EQ(message.width, 0u);
  EXPECT_EQ(message.height, 1u);
  EXPECT_TRUE(message.data.empty());
  EXPECT_EQ(message.fields.size(), 4u);
}

TEST(CloudMessage, ReusableMessageIsReusedOnlyOnceNobodyElseHoldsIt) {
  boost::shared_ptr<sensor_msgs::PointCloud2> slot;
  const sensor_msgs::PointCloud2* first = reusableMessage(slot).get();
  ASSERT_NE(first, nullptr);
  EXPECT_EQ(reusableMessage(slot).get(), first);  // the returned copy was dropped
  const boost::shared_ptr<const sensor_msgs::PointCloud2> subscriber = reusableMessage(slot);
  const boost::shared_ptr<sensor_msgs::PointCloud2> next = reusableMessage(slot);
  EXPECT_NE(next.get(), first);  // still held: a fresh one
  EXPECT_EQ(subscriber.get(), first);
  EXPECT_EQ(slot.get(), next.get());
}

TEST(CloudMessage, RefilledMessageEqualsAFreshOne) {
  stairnet::SurfaceCloud large = threePoints();
  for (int i = 0; i < 3; ++i) large.push_back(large[static_cast<std::size_t>(i)]);
  const stairnet::SurfaceCloud small = threePoints();
  for (const bool with_color : {true, false}) {
    sensor_msgs::PointCloud2 reused;
    toPointCloud2(large, !with_color, header(), reused);
    toPointCloud2(small, with_color, header(), reused);
    sensor_msgs::PointCloud2 fresh;
    toPointCloud2(small, with_color, header(), fresh);
    EXPECT_EQ(reused, fresh);
  }
}

}  // namespace
}  // namespace stairnet_ros
