# The ROS layer (DESIGN.md "nodes"): message conversions as free functions and the *_node
# executables. Included by the top-level CMakeLists.txt after the ROS-free libraries exist and
# catkin_package() has run; shares its scope. Only this layer links ${catkin_LIBRARIES}.
#
# roslib (ros::package::getPath, for the package's default config/ and urdf/ paths) is not in
# the top-level find_package(catkin COMPONENTS ...), so it is found here.

find_package(roslib REQUIRED)

# ape_nodes: conversions (RgbdFrame -> Image / PointCloud2 / CameraInfo, ground truth, markers)
# and the node classes. main() of each node lives in its own *_node.cpp.
add_library(ape_nodes
  src/nodes/conversions.cpp
  src/nodes/sim_node_class.cpp)
target_include_directories(ape_nodes PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  ${CATKIN_DEVEL_PREFIX}/${CATKIN_GLOBAL_INCLUDE_DESTINATION})
target_include_directories(ape_nodes SYSTEM PUBLIC ${catkin_INCLUDE_DIRS} ${roslib_INCLUDE_DIRS})
target_link_libraries(ape_nodes PUBLIC ape_sim ${catkin_LIBRARIES} ${roslib_LIBRARIES} yaml-cpp)
add_dependencies(ape_nodes ${PROJECT_NAME}_generate_messages_cpp)

add_executable(sim_node src/nodes/sim_node.cpp)
target_link_libraries(sim_node ape_nodes)

list(APPEND APE_INSTALL_TARGETS ape_nodes sim_node)
