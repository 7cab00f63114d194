# ape_perception (OpenCV, PCL; ROS-free): colour classification and the grid observation of an
# RGB image, the 3D voxel observation of a point cloud, ICP refinement of the final estimate.
# Included by the top-level CMakeLists.txt after the core targets exist; shares its scope.
#
# PCL is included by src/perception/icp.cpp only and linked PRIVATE: no public header of the
# package includes PCL or OpenCV (perception.h uses Eigen only).

find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(PCL REQUIRED COMPONENTS common kdtree search registration)

add_library(ape_perception
  src/perception/perception.cpp
  src/perception/object_geometry.cpp
  src/perception/icp.cpp
  src/perception/nearest_points.cpp)
target_include_directories(ape_perception PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>)
target_include_directories(ape_perception SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS} ${PCL_INCLUDE_DIRS})
target_compile_definitions(ape_perception PRIVATE ${PCL_DEFINITIONS})
target_link_libraries(ape_perception
  PUBLIC ape_core
  PRIVATE opencv_core opencv_imgproc ${PCL_LIBRARIES})
set_target_properties(ape_perception PROPERTIES POSITION_INDEPENDENT_CODE ON)

list(APPEND APE_BENCH_SOURCES src/tools/bench_perception.cpp)
list(APPEND APE_BENCH_LIBRARIES ape_perception)
list(APPEND APE_INSTALL_TARGETS ape_perception)
