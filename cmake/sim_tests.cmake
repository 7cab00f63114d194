# gtest for ape_sim (no roscore). Included by the top-level CMakeLists.txt inside
# if(CATKIN_ENABLE_TESTING); each test gets APE_SOURCE_DIR (the URDF path) from its helper.
ape_add_gtest(test_sim
  test/sim/test_panda.cpp
  test/sim/test_world_camera.cpp
  test/sim/test_simulator.cpp
  test/sim/test_sensor_profile.cpp)
target_link_libraries(test_sim ape_sim gtest_main)
