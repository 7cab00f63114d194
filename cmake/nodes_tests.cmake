# Tests of the ROS layer. Included by the top-level CMakeLists.txt inside
# if(CATKIN_ENABLE_TESTING); each test gets APE_SOURCE_DIR from its helper (test_helpers.cmake).
#
# test_nodes: gtest without a roscore (the sim's conversions, the belief message, the sensor
# decoding, scene -> world, the estimators' move handling).
# test_sim_node: rostest of sim_node + robot_state_publisher (test/ros/sim_node.test).
# test_node_io, test_pipeline: the estimators alone and the whole pipeline (below).
# test_find_object_client_py: the Python example client against the whole pipeline (below).

ape_add_gtest(test_nodes
  test/ros/test_conversions.cpp
  test/ros/test_messages.cpp
  test/ros/test_scene_world.cpp
  test/ros/test_move_tracker.cpp)
target_link_libraries(test_nodes ape_estimator_nodes gtest_main)

find_package(rostest REQUIRED)
ape_add_rostest_gtest(test_sim_node test/ros/sim_node.test test/ros/test_sim_node.cpp)
target_link_libraries(test_sim_node ape_nodes gtest_main)
add_dependencies(test_sim_node ${PROJECT_NAME}_generate_messages_cpp sim_node search_node)
# The nodes as programs (refused parameters end them; test_sim_node starts them itself).
target_compile_definitions(test_sim_node PRIVATE APE_SIM_NODE_BIN="$<TARGET_FILE:sim_node>"
  APE_SEARCH_NODE_BIN="$<TARGET_FILE:search_node>")

# test_node_io: each estimator alone against a fake move service and synthetic images /
# clouds (test/ros/search_node_io.test, test/ros/pose_node_io.test).
ape_add_rostest_gtest(test_node_io test/ros/search_node_io.test test/ros/test_node_io.cpp)
target_link_libraries(test_node_io ape_estimator_nodes gtest)
add_dependencies(test_node_io ${PROJECT_NAME}_generate_messages_cpp search_node
  pose_estimation_node)
ape_add_rostest(test/ros/pose_node_io.test DEPENDENCIES test_node_io)

# test_pipeline: sim + the estimators + find_object_node; goals through the action, their
# results against the ground truth: one scene each, and 20 goals with resets and a cancel
# (test/ros/pipeline_*.test).
ape_add_rostest_gtest(test_pipeline test/ros/pipeline_flat_l.test test/ros/test_pipeline.cpp)
target_link_libraries(test_pipeline ape_estimator_nodes gtest)
add_dependencies(test_pipeline ${PROJECT_NAME}_generate_messages_cpp sim_node search_node
  pose_estimation_node find_object_node)
ape_add_rostest(test/ros/pipeline_upright_t.test DEPENDENCIES test_pipeline)
ape_add_rostest(test/ros/pipeline_distractors.test DEPENDENCIES test_pipeline)
ape_add_rostest(test/ros/pipeline_occluded.test DEPENDENCIES test_pipeline)
ape_add_rostest(test/ros/pipeline_d405.test DEPENDENCIES test_pipeline)
# A baseline (search_node ~policy sweep) through the same pipeline.
ape_add_rostest(test/ros/pipeline_policy.test DEPENDENCIES test_pipeline)
ape_add_rostest(test/ros/pipeline_goals.test DEPENDENCIES test_pipeline)
ape_add_rostest(test/ros/pipeline_sim_restart.test DEPENDENCIES test_pipeline)
# The integration contract: the estimators against a stand-in robot that offers only the
# contract (README "Using it on a robot", test/ros/contract.test).
ape_add_rostest_gtest(test_contract test/ros/contract.test test/ros/test_contract.cpp)
target_link_libraries(test_contract ape_estimator_nodes gtest)
add_dependencies(test_contract ${PROJECT_NAME}_generate_messages_cpp search_node
  pose_estimation_node find_object_node)
# Passive mode from a bag the test records (test/ros/test_passive_bag.py).
ape_add_rostest(test/ros/passive_bag.test DEPENDENCIES sim_node search_node pose_estimation_node
  find_object_node find_object_client)
# The Python example client (nodes/find_object_client.py) run as a program against the whole
# pipeline: a goal, an unknown object, two objects, no server, Ctrl-C
# (test/ros/test_find_object_client_py.py).
ape_add_rostest(test/ros/find_object_client_py.test DEPENDENCIES sim_node search_node
  pose_estimation_node find_object_node ${PROJECT_NAME}_generate_messages_py)
