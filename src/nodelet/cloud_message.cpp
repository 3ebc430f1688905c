#include "stairnet_ros/cloud_message.hpp"

#include <cstddef>
#include <cstring>

#include <sensor_msgs/point_cloud2_iterator.h>

namespace stairnet_ros {
namespace {

// PCL stores x, y, z in the first 16 bytes of a point and rgb at byte 16; PointCloud2Modifier's
// "xyz" / "rgb" layout has the same offsets, which makes whole-point copies valid.
static_assert(offsetof(stairnet::SurfacePoint, x) == 0, "PCL point layout changed");
static_assert(offsetof(stairnet::SurfacePoint, y) == 4, "PCL point layout changed");
static_assert(offsetof(stairnet::SurfacePoint, z) == 8, "PCL point layout changed");
static_assert(offsetof(stairnet::SurfacePoint, rgb) == 16, "PCL point layout changed");
static_assert(sizeof(stairnet::SurfacePoint) == 32, "PCL point layout changed");

}  // namespace

void toPointCloud2(const stairnet::SurfaceCloud& cloud, bool with_color,
                   const std_msgs::Header& header, sensor_msgs::PointCloud2& message) {
  message.header = header;
  sensor_msgs::PointCloud2Modifier modifier(message);
  if (with_color) {
    modifier.setPointCloud2FieldsByString(2, "xyz", "rgb");
  } else {
    modifier.setPointCloud2FieldsByString(1, "xyz");
  }
  const std::size_t count = cloud.points.size();
  modifier.resize(count);   // sets width = count, height = 1, row_step, data size
  message.is_dense = true;  // the builder makes no point for invalid depth
  message.is_bigendian = false;
  if (count == 0) {
    return;
  }
  std::uint8_t* out = message.data.data();
  const auto* in = reinterpret_cast<const std::uint8_t*>(cloud.points.data());
  if (message.point_step == sizeof(stairnet::SurfacePoint)) {
    std::memcpy(out, in, count * sizeof(stairnet::SurfacePoint));
    return;
  }
  // XYZ only: the first 16 bytes (x, y, z and PCL's padding) of every point.
  const std::size_t step = message.point_step;
  for (std::size_t i = 0; i < count; ++i) {
    std::memcpy(out + i * step, in + i * sizeof(stairnet::SurfacePoint), step);
  }
}

}  // namespace stairnet_ros
