# The ROS layer (doc/design.md section 4, "nodes"): message conversions as free functions and the *_node
# executables. Included by the top-level CMakeLists.txt after the ROS-free libraries exist and
# catkin_package() has run; shares its scope. Only this layer links ${catkin_LIBRARIES}.
#
# roslib (ros::package::getPath, for the package's default config/ and urdf/ paths) is not in
# the top-level find_package(catkin COMPONENTS ...), so it is found here.

find_package(roslib REQUIRED)

# ape_nodes, by role: the simulator's frames and scene as messages (conversions), the belief
# hand-off <-> BeliefArray (belief_message), the sensor messages decoded for perception
# (sensor_decoding: the fuzzing surface), the estimate's messages, the rviz markers, TF look-ups
# (tf_helpers), parameter reading (node_params) and the sim node class. main() of each node
# lives in its own *_node.cpp.
add_library(ape_nodes
  src/nodes/conversions.cpp
  src/nodes/belief_message.cpp
  src/nodes/sensor_decoding.cpp
  src/nodes/estimate_messages.cpp
  src/nodes/markers.cpp
  src/nodes/tf_helpers.cpp
  src/nodes/node_params.cpp
  src/nodes/sim_node_class.cpp)
# The package's headers and the generated message headers; catkin's include folders only here,
# in the one layer that includes ROS headers.
target_include_directories(ape_nodes PUBLIC
  ${APE_INCLUDE}
  $<BUILD_INTERFACE:${CATKIN_DEVEL_PREFIX}/${CATKIN_GLOBAL_INCLUDE_DESTINATION}>)
target_include_directories(ape_nodes SYSTEM PUBLIC ${catkin_INCLUDE_DIRS} ${roslib_INCLUDE_DIRS})
target_link_libraries(ape_nodes PUBLIC ape_sim ape_config ${catkin_LIBRARIES}
  ${roslib_LIBRARIES} yaml-cpp)
add_dependencies(ape_nodes ${PROJECT_NAME}_generate_messages_cpp)

add_executable(sim_node src/nodes/sim_node.cpp)
target_link_libraries(sim_node ape_nodes)

list(APPEND APE_INSTALL_TARGETS ape_nodes sim_node)

# ape_estimator_nodes: the SearchNode, PoseEstimationNode and FindObjectServer classes, their
# move handling and the evaluation of an estimate against the ground truth.
add_library(ape_estimator_nodes
  src/nodes/move_caller.cpp
  src/nodes/move_tracker.cpp
  src/nodes/estimator_node.cpp
  src/nodes/search_node_class.cpp
  src/nodes/pose_estimation_node_class.cpp
  src/nodes/find_object_server.cpp
  src/nodes/estimate_check.cpp)
target_link_libraries(ape_estimator_nodes PUBLIC ape_nodes ape_hierarchy)
add_dependencies(ape_estimator_nodes ${PROJECT_NAME}_generate_messages_cpp)

add_executable(search_node src/nodes/search_node.cpp)
target_link_libraries(search_node ape_estimator_nodes)
add_executable(pose_estimation_node src/nodes/pose_estimation_node.cpp)
target_link_libraries(pose_estimation_node ape_estimator_nodes)
add_executable(find_object_node src/nodes/find_object_node.cpp)
target_link_libraries(find_object_node ape_estimator_nodes)
# find_object_client: one goal, its feedback and result, the estimate against the truth.
add_executable(find_object_client src/nodes/find_object_client.cpp)
target_link_libraries(find_object_client ape_estimator_nodes CLI11::CLI11)
list(APPEND APE_INSTALL_TARGETS ape_estimator_nodes search_node pose_estimation_node
  find_object_node find_object_client)
# find_object_client.py: the same goal from Python (rospy + actionlib), an example to start a
# Python client from; installed beside the C++ one (rosrun active_pose_estimation
# find_object_client.py).
catkin_install_python(PROGRAMS nodes/find_object_client.py
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
