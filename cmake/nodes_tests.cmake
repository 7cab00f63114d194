# Tests of the ROS layer. Included by the top-level CMakeLists.txt inside
# if(CATKIN_ENABLE_TESTING); APE_SOURCE_DIR is defined there.
#
# test_nodes: gtest without a roscore (conversions, scene -> world).
# test_sim_node: rostest of sim_node + robot_state_publisher (test/ros/sim_node.test).

catkin_add_gtest(test_nodes
  test/ros/test_conversions.cpp
  test/ros/test_scene_world.cpp)
if(TARGET test_nodes)
  target_link_libraries(test_nodes ape_nodes gtest_main)
endif()

find_package(rostest REQUIRED)
add_rostest_gtest(test_sim_node test/ros/sim_node.test test/ros/test_sim_node.cpp)
if(TARGET test_sim_node)
  target_include_directories(test_sim_node SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(test_sim_node ape_nodes ${catkin_LIBRARIES} gtest_main)
  add_dependencies(test_sim_node ${PROJECT_NAME}_generate_messages_cpp sim_node)
endif()
