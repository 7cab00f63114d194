<?xml version="1.0"?>
<package format="2">
  <name>active_pose_estimation</name>
  <version>0.1.0</version>
  <description>
    Hierarchical active pose estimation (Hellwig et al., TU Darmstadt): a robot arm finds an
    object on a table with a 2D POMCP search on RGB grid observations, then estimates its pose
    with a 3D POMCP on point-cloud voxel observations, starting from the search's belief.
  </description>
  <maintainer email="maintainers@active-pose-estimation.org">active_pose_estimation maintainers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>

  <build_depend>message_generation</build_depend>
  <build_depend>benchmark</build_depend>
  <exec_depend>message_runtime</exec_depend>

  <depend>roscpp</depend>
  <depend>roslib</depend>
  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>tf2</depend>
  <depend>tf2_ros</depend>
  <depend>tf2_eigen</depend>
  <depend>image_transport</depend>
  <depend>cv_bridge</depend>
  <depend>pcl_ros</depend>
  <depend>pcl_conversions</depend>
  <depend>urdf</depend>
  <depend>kdl_parser</depend>
  <depend>eigen</depend>
  <depend>yaml-cpp</depend>
  <depend>bullet</depend>
  <depend>libopencv-dev</depend>
  <depend>libpcl-all-dev</depend>
  <depend>orocos_kdl</depend>

  <exec_depend>robot_state_publisher</exec_depend>
  <exec_depend>rviz</exec_depend>

  <test_depend>rostest</test_depend>
  <test_depend>gtest</test_depend>

  <export/>
</package>
