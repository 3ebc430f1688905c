#include "stairnet/camera_intrinsics.hpp"

#include <cmath>

namespace stairnet {

bool PinholeIntrinsics::valid() const {
  return std::isfinite(fx) && std::isfinite(fy) && std::isfinite(cx) && std::isfinite(cy) &&
         fx > 0.0 && fy > 0.0 && width > 0 && height > 0;
}

PinholeIntrinsics PinholeIntrinsics::scaledTo(cv::Size new_size) const {
  const double sx = static_cast<double>(new_size.width) / width;
  const double sy = static_cast<double>(new_size.height) / height;
  PinholeIntrinsics scaled;
  scaled.fx = fx * sx;
  scaled.fy = fy * sy;
  // Pixel centres sit at integer indices: the centre of pixel 0 maps from 0.5 px to 0.5 px.
  scaled.cx = (cx + 0.5) * sx - 0.5;
  scaled.cy = (cy + 0.5) * sy - 0.5;
  scaled.width = new_size.width;
  scaled.height = new_size.height;
  return scaled;
}

}  // namespace stairnet
