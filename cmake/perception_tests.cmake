# gtest for ape_perception (no roscore), on frames rendered by ape_sim. Included by the
# top-level CMakeLists.txt inside if(CATKIN_ENABLE_TESTING); each test gets APE_SOURCE_DIR from its
# helper (test_helpers.cmake).
ape_add_gtest(test_perception test/test_perception.cpp)
target_link_libraries(test_perception ape_perception ape_sim gtest_main)

# The camera model (view raster, search model, grid world) against rendered frames.
ape_add_gtest(test_camera_model test/test_camera_model.cpp)
target_link_libraries(test_camera_model ape_config ape_sim gtest_main)
