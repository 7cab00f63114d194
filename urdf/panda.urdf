<?xml version="1.0"?>
<!--
  Franka Emika Panda, plain URDF (no xacro, no meshes): kinematics exact, geometry primitive.

  Sources of the numbers (cited per joint below):
  [DH]  Franka Emika, "Robot and interface specifications", modified DH (Craig) table, as
        reproduced in doc/design.md section 12 of this package. Row i gives a_{i-1}, d_i, alpha_{i-1}.
        A modified-DH row (a, d, alpha) is the URDF joint origin
          rpy = (alpha, 0, 0),  xyz = RotX(alpha) * (a, 0, d) = (a, -d sin(alpha), d cos(alpha)).
  [FD]  frankaemika/franka_ros, franka_description/robots/panda/panda_arm (.xacro / expanded URDF)
        and robots/panda/joint_limits.yaml: the same joint origins (e.g. panda_joint3
        xyz="0 -0.316 0" rpy="pi/2 0 0", panda_joint5 xyz="-0.0825 0.384 0" rpy="-pi/2 0 0"),
        the limits below, velocity 2.175 rad/s (joints 1-4) / 2.61 rad/s (5-7), effort 87 Nm / 12 Nm.
        Cross-checked independently against the rai-robotModels panda description
        (panda_clean.g: joint origins as quaternions, identical limits).
  [APE] This package (doc/design.md section 1): camera 0.10 m beyond the flange on the flange axis.

  Collision and visual shapes are rough cylinders and boxes (for rviz and clearance only);
  the camera's ray caster does not see the arm.
-->
<robot name="panda">
  <material name="panda_white"><color rgba="0.95 0.95 0.95 1.0"/></material>
  <material name="panda_grey"><color rgba="0.35 0.35 0.38 1.0"/></material>
  <material name="camera_black"><color rgba="0.1 0.1 0.1 1.0"/></material>

  <link name="panda_link0">
    <visual>
      <origin xyz="-0.03 0 0.07" rpy="0 0 0"/>
      <geometry><cylinder radius="0.09" length="0.14"/></geometry>
      <material name="panda_white"/>
    </visual>
    <collision>
      <origin xyz="-0.03 0 0.07" rpy="0 0 0"/>
      <geometry><cylinder radius="0.09" length="0.14"/></geometry>
    </collision>
  </link>

  <!-- [DH] row 1: a=0, d=0.333, alpha=0.  [FD] xyz="0 0 0.333" rpy="0 0 0". -->
  <joint name="panda_joint1" type="revolute">
    <parent link="panda_link0"/>
    <child link="panda_link1"/>
    <origin xyz="0 0 0.333" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <!-- [DH]/[FD] -2.8973 .. 2.8973 rad -->
    <limit lower="-2.8973" upper="2.8973" effort="87" velocity="2.1750"/>
  </joint>

  <link name="panda_link1">
    <visual>
      <origin xyz="0 0 -0.1" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.2"/></geometry>
      <material name="panda_white"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.1" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.2"/></geometry>
    </collision>
  </link>

  <!-- [DH] row 2: a=0, d=0, alpha=-pi/2.  [FD] xyz="0 0 0" rpy="-pi/2 0 0". -->
  <joint name="panda_joint2" type="revolute">
    <parent link="panda_link1"/>
    <child link="panda_link2"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <!-- [DH]/[FD] -1.7628 .. 1.7628 rad -->
    <limit lower="-1.7628" upper="1.7628" effort="87" velocity="2.1750"/>
  </joint>

  <link name="panda_link2">
    <!-- upper arm: runs along -y of this frame towards joint 3 (0.316 m) -->
    <visual>
      <origin xyz="0 -0.12 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.06" length="0.24"/></geometry>
      <material name="panda_white"/>
    </visual>
    <collision>
      <origin xyz="0 -0.12 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.06" length="0.24"/></geometry>
    </collision>
  </link>

  <!-- [DH] row 3: a=0, d=0.316, alpha=pi/2 -> xyz=(0, -0.316, 0).  [FD] xyz="0 -0.316 0" rpy="pi/2 0 0". -->
  <joint name="panda_joint3" type="revolute">
    <parent link="panda_link2"/>
    <child link="panda_link3"/>
    <origin xyz="0 -0.316 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <!-- [DH]/[FD] -2.8973 .. 2.8973 rad -->
    <limit lower="-2.8973" upper="2.8973" effort="87" velocity="2.1750"/>
  </joint>

  <link name="panda_link3">
    <visual>
      <origin xyz="0.04 0 -0.04" rpy="0 0 0"/>
      <geometry><box size="0.14 0.11 0.12"/></geometry>
      <material name="panda_white"/>
    </visual>
    <collision>
      <origin xyz="0.04 0 -0.04" rpy="0 0 0"/>
      <geometry><box size="0.14 0.11 0.12"/></geometry>
    </collision>
  </link>

  <!-- [DH] row 4: a=0.0825, d=0, alpha=pi/2.  [FD] xyz="0.0825 0 0" rpy="pi/2 0 0". -->
  <joint name="panda_joint4" type="revolute">
    <parent link="panda_link3"/>
    <child link="panda_link4"/>
    <origin xyz="0.0825 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <!-- [DH]/[FD] -3.0718 .. -0.0698 rad (the elbow only bends one way) -->
    <limit lower="-3.0718" upper="-0.0698" effort="87" velocity="2.1750"/>
  </joint>

  <link name="panda_link4">
    <!-- forearm: runs along +y of this frame towards joint 5 (0.384 m) -->
    <visual>
      <origin xyz="-0.06 0.17 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.055" length="0.26"/></geometry>
      <material name="panda_white"/>
    </visual>
    <collision>
      <origin xyz="-0.06 0.17 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.055" length="0.26"/></geometry>
    </collision>
  </link>

  <!-- [DH] row 5: a=-0.0825, d=0.384, alpha=-pi/2 -> xyz=(-0.0825, 0.384, 0).
       [FD] xyz="-0.0825 0.384 0" rpy="-pi/2 0 0". -->
  <joint name="panda_joint5" type="revolute">
    <parent link="panda_link4"/>
    <child link="panda_link5"/>
    <origin xyz="-0.0825 0.384 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <!-- [DH]/[FD] -2.8973 .. 2.8973 rad -->
    <limit lower="-2.8973" upper="2.8973" effort="12" velocity="2.6100"/>
  </joint>

  <link name="panda_link5">
    <visual>
      <origin xyz="0 0.03 -0.12" rpy="0 0 0"/>
      <geometry><cylinder radius="0.05" length="0.2"/></geometry>
      <material name="panda_white"/>
    </visual>
    <collision>
      <origin xyz="0 0.03 -0.12" rpy="0 0 0"/>
      <geometry><cylinder radius="0.05" length="0.2"/></geometry>
    </collision>
  </link>

  <!-- [DH] row 6: a=0, d=0, alpha=pi/2.  [FD] xyz="0 0 0" rpy="pi/2 0 0". -->
  <joint name="panda_joint6" type="revolute">
    <parent link="panda_link5"/>
    <child link="panda_link6"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <!-- [DH]/[FD] -0.0175 .. 3.7525 rad -->
    <limit lower="-0.0175" upper="3.7525" effort="12" velocity="2.6100"/>
  </joint>

  <link name="panda_link6">
    <visual>
      <origin xyz="0.04 0 0" rpy="0 0 0"/>
      <geometry><box size="0.12 0.09 0.09"/></geometry>
      <material name="panda_white"/>
    </visual>
    <collision>
      <origin xyz="0.04 0 0" rpy="0 0 0"/>
      <geometry><box size="0.12 0.09 0.09"/></geometry>
    </collision>
  </link>

  <!-- [DH] row 7: a=0.088, d=0, alpha=pi/2.  [FD] xyz="0.088 0 0" rpy="pi/2 0 0". -->
  <joint name="panda_joint7" type="revolute">
    <parent link="panda_link6"/>
    <child link="panda_link7"/>
    <origin xyz="0.088 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <!-- [DH]/[FD] -2.8973 .. 2.8973 rad -->
    <limit lower="-2.8973" upper="2.8973" effort="12" velocity="2.6100"/>
  </joint>

  <link name="panda_link7">
    <visual>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.1"/></geometry>
      <material name="panda_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.1"/></geometry>
    </collision>
  </link>

  <!-- [DH] flange row: a=0, d=0.107, alpha=0.  [FD] panda_joint8 xyz="0 0 0.107" rpy="0 0 0". -->
  <joint name="panda_joint8" type="fixed">
    <parent link="panda_link7"/>
    <child link="panda_link8"/>
    <origin xyz="0 0 0.107" rpy="0 0 0"/>
  </joint>

  <!-- flange: z axis points out of the flange -->
  <link name="panda_link8"/>

  <!-- [APE] camera 0.10 m beyond the flange on its axis. camera_link follows REP 103 body
       axes (x forward = the viewing direction = flange +z): pitch -pi/2 turns x onto the
       flange axis. The yaw (fixed axes: applied last, about the flange z) only re-labels q7
       for a given image orientation; pi was chosen by measurement so that, with the image x
       axis along the table +x and the base facing the table +y, q7 stays within about
       [-1.3, 1.3] rad over the 20 x 20 grid (yaw 0 needs q7 up to +-2.63, 0.27 rad from its
       limits). -->
  <joint name="camera_joint" type="fixed">
    <parent link="panda_link8"/>
    <child link="camera_link"/>
    <origin xyz="0 0 0.10" rpy="0 -1.5707963267948966 3.141592653589793"/>
  </joint>

  <link name="camera_link">
    <visual>
      <origin xyz="-0.05 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.03" length="0.1"/></geometry>
      <material name="camera_black"/>
    </visual>
    <collision>
      <origin xyz="-0.05 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.03" length="0.1"/></geometry>
    </collision>
  </link>

  <!-- REP 103 optical frame: z forward (viewing direction), x right, y down. Standard
       body -> optical rotation rpy = (-pi/2, 0, -pi/2). -->
  <joint name="camera_optical_joint" type="fixed">
    <parent link="camera_link"/>
    <child link="camera_optical_frame"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 -1.5707963267948966"/>
  </joint>

  <link name="camera_optical_frame"/>
</robot>
