# 3.16: Ubuntu 20.04 (ROS Noetic); keep to its commands and modules.
cmake_minimum_required(VERSION 3.16)
project(stairnet_ros CXX)

# The ROS-free core (library, tools, tests) builds without catkin so that its tests need no ROS
# at all and the sanitizer build stays small: cmake -DSTAIRNET_CORE_ONLY=ON.
option(STAIRNET_CORE_ONLY "Build only the ROS-free core library, its tools, tests and benchmarks" OFF)
option(STAIRNET_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(STAIRNET_TSAN "Build with ThreadSanitizer (make test TSAN=1)" OFF)
option(STAIRNET_BUILD_BENCHMARKS "Build the Google Benchmark binaries when the library is found" ON)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
add_compile_options(-Wall -Wextra)
if(STAIRNET_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()
if(STAIRNET_TSAN)
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()

find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs dnn)
find_package(PCL REQUIRED COMPONENTS common)
find_package(Eigen3 REQUIRED)

if(NOT STAIRNET_CORE_ONLY)
  set(STAIRNET_CATKIN_COMPONENTS
    roscpp nodelet message_filters image_transport cv_bridge sensor_msgs geometry_msgs std_msgs
    visualization_msgs diagnostic_msgs diagnostic_updater dynamic_reconfigure tf2 tf2_ros tf2_eigen
    rosbag roslib message_generation)
  find_package(catkin REQUIRED COMPONENTS ${STAIRNET_CATKIN_COMPONENTS})

  add_message_files(DIRECTORY msg)
  generate_messages(DEPENDENCIES std_msgs geometry_msgs)
  file(GLOB STAIRNET_RECONFIGURE_FILES RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} cfg/*.cfg)
  if(STAIRNET_RECONFIGURE_FILES)
    generate_dynamic_reconfigure_options(${STAIRNET_RECONFIGURE_FILES})
  endif()

  catkin_package(
    INCLUDE_DIRS include
    LIBRARIES stairnet_core
    CATKIN_DEPENDS roscpp nodelet message_runtime sensor_msgs geometry_msgs std_msgs
                   visualization_msgs)
endif()

include(cmake/core.cmake)
include(cmake/testing.cmake)
if(NOT STAIRNET_CORE_ONLY)
  include(cmake/ros.cmake)
endif()
