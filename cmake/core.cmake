# stairnet_core: every algorithm, no ROS. Each concept is one file pair that mirrors the other:
# include/stairnet/<area>/<name>.hpp and src/core/<area>/<name>.cpp (the area is empty for the
# network side, geometry/ for the 3D stair model), globbed so a new pair needs no edit here.
file(GLOB_RECURSE STAIRNET_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/core/*.cpp)
add_library(stairnet_core SHARED ${STAIRNET_CORE_SOURCES})
target_include_directories(stairnet_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  ${OpenCV_INCLUDE_DIRS} ${PCL_INCLUDE_DIRS} ${EIGEN3_INCLUDE_DIR})
target_compile_definitions(stairnet_core PUBLIC ${PCL_DEFINITIONS})
# Calls between the library's own functions may be inlined and bound directly (no PLT stub):
# nothing interposes them, and the hot loops call small helpers of their own file.
target_compile_options(stairnet_core PRIVATE -fno-semantic-interposition)
# The row-wise chord tests vectorize only where a square root need not set errno (the values
# are the same either way).
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/src/core/geometry/depth_chord_row.cpp
  PROPERTIES COMPILE_OPTIONS -fno-math-errno)
target_link_libraries(stairnet_core PUBLIC ${OpenCV_LIBS} ${PCL_LIBRARIES})

# stairnet_synthesis: the synthetic RGB-D stair generator (scenes, renderer, dataset writer), also
# ROS-free; its headers live in include/stairnet/synth/.
file(GLOB STAIRNET_SYNTH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/synth/*.cpp)
if(STAIRNET_SYNTH_SOURCES)
  add_library(stairnet_synthesis SHARED ${STAIRNET_SYNTH_SOURCES})
  target_link_libraries(stairnet_synthesis PUBLIC stairnet_core)
  set(STAIRNET_CORE_LIBS stairnet_core stairnet_synthesis)
else()
  set(STAIRNET_CORE_LIBS stairnet_core)
endif()

# ROS-free command-line tools: src/tools/<tool>/*.cpp becomes executable <tool>.
file(GLOB STAIRNET_TOOL_DIRS LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/src/tools/*)
foreach(tool_dir ${STAIRNET_TOOL_DIRS})
  # A tool directory without sources yet (work in progress) is skipped, not a configure error.
  file(GLOB tool_sources CONFIGURE_DEPENDS ${tool_dir}/*.cpp)
  if(IS_DIRECTORY ${tool_dir} AND tool_sources)
    get_filename_component(tool_name ${tool_dir} NAME)
    add_executable(${tool_name} ${tool_sources})
    target_link_libraries(${tool_name} PRIVATE ${STAIRNET_CORE_LIBS})
    if(COMMAND catkin_package)
      install(TARGETS ${tool_name} RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
    endif()
  endif()
endforeach()

if(NOT STAIRNET_CORE_ONLY)
  install(TARGETS ${STAIRNET_CORE_LIBS} LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
  install(DIRECTORY include/stairnet/ DESTINATION ${CATKIN_GLOBAL_INCLUDE_DESTINATION}/stairnet)
endif()
