# gtest for ape_perception (no roscore), on frames rendered by ape_sim. Included by the
# top-level CMakeLists.txt inside if(CATKIN_ENABLE_TESTING); each test gets APE_SOURCE_DIR from its
# helper (test_helpers.cmake).
# With the tools' calibration (src/tools/calibration.cpp): the shipped profiles' error rates.
ape_add_gtest(test_perception test/test_perception.cpp)
target_sources(test_perception PRIVATE src/tools/calibration.cpp)
target_include_directories(test_perception PRIVATE ${PROJECT_SOURCE_DIR}/src/tools)
target_link_libraries(test_perception ape_perception ape_sim ape_search gtest_main)

# The camera model (view raster, search model, grid world) against rendered frames.
ape_add_gtest(test_camera_model test/test_camera_model.cpp)
target_link_libraries(test_camera_model ape_config ape_sim gtest_main)
