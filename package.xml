<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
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
  <build_depend>libcli11-dev</build_depend>
  <build_depend>nlohmann-json3-dev</build_depend>
  <build_export_depend>message_runtime</build_export_depend>
  <exec_depend>message_runtime</exec_depend>

  <depend>roscpp</depend>
  <depend>roslib</depend>
  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>diagnostic_msgs</depend>
  <depend>actionlib_msgs</depend>
  <depend>actionlib</depend>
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
  <!-- scripts/ros_demo.sh reads a scene's target -->
  <exec_depend>python3-yaml</exec_depend>
  <!-- nodes/find_object_client.py, the Python example client (actionlib's Python side is in
       actionlib above) -->
  <exec_depend>rospy</exec_depend>

  <test_depend>rostest</test_depend>
  <test_depend>gtest</test_depend>
  <!-- test/ros/test_passive_bag.py records and plays a bag -->
  <test_depend>rosbag</test_depend>

  <export/>
</package>
