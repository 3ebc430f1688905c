# The ROS adapter: the nodelet plugin, the stand-alone node, ROS tools, and the plugin index.
set(STAIRNET_ROS_INCLUDES ${CMAKE_CURRENT_SOURCE_DIR}/include ${catkin_INCLUDE_DIRS})

file(GLOB STAIRNET_NODELET_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/nodelet/*.cpp)
if(STAIRNET_NODELET_SOURCES)
  add_library(stairnet_nodelet SHARED ${STAIRNET_NODELET_SOURCES})
  target_include_directories(stairnet_nodelet PUBLIC ${STAIRNET_ROS_INCLUDES}
    ${CATKIN_DEVEL_PREFIX}/${CATKIN_GLOBAL_INCLUDE_DESTINATION})
  target_link_libraries(stairnet_nodelet PUBLIC stairnet_core ${catkin_LIBRARIES})
  add_dependencies(stairnet_nodelet ${PROJECT_NAME}_generate_messages_cpp ${catkin_EXPORTED_TARGETS})
  if(TARGET ${PROJECT_NAME}_gencfg)
    add_dependencies(stairnet_nodelet ${PROJECT_NAME}_gencfg)
  endif()
  install(TARGETS stairnet_nodelet LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
endif()

# ROS tools: src/ros_tools/<tool>/*.cpp becomes executable <tool> (node, bag writer, ...).
file(GLOB STAIRNET_ROS_TOOL_DIRS LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/src/ros_tools/*)
foreach(tool_dir ${STAIRNET_ROS_TOOL_DIRS})
  if(IS_DIRECTORY ${tool_dir})
    get_filename_component(tool_name ${tool_dir} NAME)
    file(GLOB tool_sources CONFIGURE_DEPENDS ${tool_dir}/*.cpp)
    add_executable(${tool_name} ${tool_sources})
    target_include_directories(${tool_name} PRIVATE ${STAIRNET_ROS_INCLUDES}
      ${CATKIN_DEVEL_PREFIX}/${CATKIN_GLOBAL_INCLUDE_DESTINATION})
    target_link_libraries(${tool_name} PRIVATE ${STAIRNET_CORE_LIBS} ${catkin_LIBRARIES})
    add_dependencies(${tool_name} ${PROJECT_NAME}_generate_messages_cpp ${catkin_EXPORTED_TARGETS})
    if(TARGET stairnet_nodelet)
      target_link_libraries(${tool_name} PRIVATE stairnet_nodelet)
    endif()
    install(TARGETS ${tool_name} RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
  endif()
endforeach()

# Plugin discovery. Debian's pluginlib is the ROS 2 flavour and finds plugins through the ament
# resource index; Noetic's reads the <export> in package.xml. Write both, in devel and install.
set(STAIRNET_AMENT_INDEX share/ament_index/resource_index)
set(STAIRNET_PLUGIN_XML nodelet_plugins.xml)
file(WRITE ${CATKIN_DEVEL_PREFIX}/${STAIRNET_AMENT_INDEX}/nodelet__pluginlib__plugin/${PROJECT_NAME}
  "share/${PROJECT_NAME}/${STAIRNET_PLUGIN_XML}")
file(WRITE ${CATKIN_DEVEL_PREFIX}/${STAIRNET_AMENT_INDEX}/packages/${PROJECT_NAME} "")
# The library path in the XML: Noetic's pluginlib loads <path>.so as written (the source XML,
# which package.xml's export names, says libstairnet_nodelet); the ROS 2 flavour adds the lib
# prefix itself and warns about a path that has it, so its copy (the one the index names) says
# stairnet_nodelet.
file(READ ${STAIRNET_PLUGIN_XML} STAIRNET_PLUGIN_XML_TEXT)
if(pluginlib_VERSION VERSION_GREATER_EQUAL 2.0)
  string(REPLACE "path=\"libstairnet_nodelet\"" "path=\"stairnet_nodelet\""
    STAIRNET_PLUGIN_XML_TEXT "${STAIRNET_PLUGIN_XML_TEXT}")
endif()
file(GENERATE OUTPUT ${CATKIN_DEVEL_PREFIX}/share/${PROJECT_NAME}/${STAIRNET_PLUGIN_XML}
  CONTENT "${STAIRNET_PLUGIN_XML_TEXT}")
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${STAIRNET_PLUGIN_XML})
configure_file(package.xml ${CATKIN_DEVEL_PREFIX}/share/${PROJECT_NAME}/package.xml COPYONLY)
install(DIRECTORY ${CATKIN_DEVEL_PREFIX}/${STAIRNET_AMENT_INDEX}/ DESTINATION ${STAIRNET_AMENT_INDEX})
install(FILES ${CATKIN_DEVEL_PREFIX}/share/${PROJECT_NAME}/${STAIRNET_PLUGIN_XML}
  DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
catkin_add_env_hooks(50.stairnet_ament_prefix SHELLS sh DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/env-hooks)

install(DIRECTORY launch config rviz models msg DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

# rostests: every test/ros/*.test is one rostest (real roscore, real nodes). The tests write
# generated bags and ground truth into the build tree (data_dir).
if(CATKIN_ENABLE_TESTING)
  # Unit tests of the nodelet's ROS-side helpers (messages, checks, markers): no roscore needed.
  file(GLOB STAIRNET_NODELET_TEST_SOURCES CONFIGURE_DEPENDS
    ${CMAKE_CURRENT_SOURCE_DIR}/test/nodelet/*.cpp)
  if(STAIRNET_NODELET_TEST_SOURCES AND TARGET stairnet_nodelet)
    # Only the cloud layout test needs pcl_conversions (a test dependency).
    find_package(pcl_conversions REQUIRED)
    catkin_add_gtest(stairnet_nodelet_tests ${STAIRNET_NODELET_TEST_SOURCES})
    target_link_libraries(stairnet_nodelet_tests stairnet_nodelet gtest_main)
    target_include_directories(stairnet_nodelet_tests PRIVATE
      ${CMAKE_CURRENT_SOURCE_DIR}/test/common ${pcl_conversions_INCLUDE_DIRS})
    target_compile_definitions(stairnet_nodelet_tests PRIVATE
      STAIRNET_TEST_DATA_DIR="${STAIRNET_TEST_DATA_DIR}"
      STAIRNET_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
  endif()

  find_package(rostest REQUIRED)
  set(STAIRNET_ROSTEST_DATA_DIR ${CMAKE_CURRENT_BINARY_DIR}/rostest_data)
  file(MAKE_DIRECTORY ${STAIRNET_ROSTEST_DATA_DIR})
  file(GLOB STAIRNET_ROSTESTS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} test/ros/*.test)
  foreach(rostest_file ${STAIRNET_ROSTESTS})
    add_rostest(${rostest_file} ARGS data_dir:=${STAIRNET_ROSTEST_DATA_DIR})
  endforeach()
endif()
