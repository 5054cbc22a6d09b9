<?xml version="1.0"?>
<!-- GTX-III-like biped (gaitproof). Numbers: docs/plants.md §2.2 (proposal sized to
     4.8 kg, upright COM 0.256 m above the sole). Frames: x forward, y left, z up; zero pose =
     straight legs. Torso origin = pelvis, 0.275 m above the sole. Every <collision><sphere> is a
     contact sphere of the plant (feet: sole corners; knees, torso box corners, elbows, head).
     Joint damping is not used (the servo model owns it); effort is the servo stall torque. -->
<robot name="gtx3">
  <!-- Visual geometry (boxes, cylinders, spheres sized to the links as built) is for viewers
       only: the plant reads inertials, joints and the collision spheres, never the visuals. -->
  <material name="gtx3_body"><color rgba="0.75 0.77 0.8 1"/></material>
  <material name="gtx3_joint"><color rgba="0.25 0.27 0.3 1"/></material>
  <material name="gtx3_sole"><color rgba="0.15 0.35 0.6 1"/></material>
  <link name="torso">
    <inertial>
      <origin xyz="0 0 0.058" rpy="0 0 0"/>
      <mass value="2.83"/>
      <inertia ixx="0.0129" ixy="0" ixz="0" iyy="0.0092" iyz="0" izz="0.0084"/>
    </inertial>
    <collision>
      <origin xyz="-0.0500 -0.0800 -0.0270" rpy="0 0 0"/>
      <geometry><sphere radius="0.01"/></geometry>
    </collision>
    <collision>
      <origin xyz="-0.0500 -0.0800 0.1430" rpy="0 0 0"/>
      <geometry><sphere radius="0.01"/></geometry>
    </collision>
    <collision>
      <origin xyz="-0.0500 0.0800 -0.0270" rpy="0 0 0"/>
      <geometry><sphere radius="0.01"/></geometry>
    </collision>
    <collision>
      <origin xyz="-0.0500 0.0800 0.1430" rpy="0 0 0"/>
      <geometry><sphere radius="0.01"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.0500 -0.0800 -0.0270" rpy="0 0 0"/>
      <geometry><sphere radius="0.01"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.0500 -0.0800 0.1430" rpy="0 0 0"/>
      <geometry><sphere radius="0.01"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.0500 0.0800 -0.0270" rpy="0 0 0"/>
      <geometry><sphere radius="0.01"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.0500 0.0800 0.1430" rpy="0 0 0"/>
      <geometry><sphere radius="0.01"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.0000 0.0000 0.1930" rpy="0 0 0"/>
      <geometry><sphere radius="0.05"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.0000 0.1000 0.0500" rpy="0 0 0"/>
      <geometry><sphere radius="0.02"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.0000 -0.1000 0.0500" rpy="0 0 0"/>
      <geometry><sphere radius="0.02"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0 0.058" rpy="0 0 0"/>
      <geometry><box size="0.1 0.16 0.17"/></geometry>
      <material name="gtx3_body"/>
    </visual>
    <visual>
      <origin xyz="0!0 0.193" rpy="0 0 0"/>
      <geometry><sphere radius="0.05"/></geometry>
      <material name="gtx3_body"/>
    </visual>
    <visual>
      <origin xyz="0 0.1 0.08" rpy="0 0 0"/>
      <geometry><box size="0.03 0.03 0.1"/></geometry>
      <material name="gtx3_joint"/>
    </visual>
    <visual>
      <origin xyz="0 -0.1 0.08" rpy="0 0 0"/>
      <geometry><box size="0.03 0.03 0.1"/></geometry>
      <material name="gtx3_joint"/>
    </visual>
  </link>
  <link name="imu_link"/>
  <joint name="imu_joint" type="fixed">
    <parent link="torso"/>
    <child link="imu_link"/>
    <origin xyz="0 0 0.058" rpy="0 0 0"/>
  </joint>
  <link name="r_hip_yaw_link">
    <inertial>
      <origin xyz="0 0 -0.015" rpy="0 0 0"/>
      <mass value="0.165"/>
      <inertia ixx="3.9e-05" ixy="0" ixz="0" iyy="4.5e-05" iyz="0" izz="5e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.015" rpy="0 0 0"/>
      <geometry><cylinder radius="0.018" length="0.03"/></geometry>
      <material name="gtx3_joint"/>
    </visual>
  </link>
  <joint name="r_hip_yaw" type="revolute">
    <parent link="torso"/>
    <child link="r_hip_yaw_link"/>
    <origin xyz="0 -0.04 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.785398" upper="0.785398" effort="6.0" velocity="6.6"/>
  </joint>
  <link name="r_hip_roll_link">
    <inertial>
      <origin xyz="0 0 0.0" rpy="0 0 0"/>
      <mass value="0.165"/>
      <inertia ixx="7.4e-05" ixy="0" ixz="0" iyy="4.6e-05" iyz="0" izz="7.4e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 1.5707963 0"/>
      <geometry><cylinder radius="0.018" length="0.04"/></geometry>
      <material name="gtx3_joint"/>
    </visual>
  </link>
  <joint name="r_hip_roll" type="revolute">
    <parent link="r_hip_yaw_link"/>
    <child link="r_hip_roll_link"/>
    <origin xyz="0 0 -0.03" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.785398" upper="0.436332" effort="6.0" velocity="6.6"/>
  </joint>
  <link name="r_thigh">
    <inertial>
      <origin xyz="0 0 -0.061" rpy="0 0 0"/>
      <mass value="0.205"/>
      <inertia ixx="0.00023" ixy="0" ixz="0" iyy="0.00022" iyz="0" izz="7e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.0525" rpy="0 0 0"/>
      <geometry><box size="0.04 0.045 0.105"/></geometry>
      <material name="gtx3_body"/>
    </visual>
  </link>
  <joint name="r_hip_pitch" type="revolute">
    <parent link="r_hip_roll_link"/>
    <child link="r_thigh"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.745329" upper="0.523599" effort="6.0" velocity="6.6"/>
  </joint>
  <link name="r_shank">
    <inertial>
      <origin xyz="0 0 -0.065" rpy="0 0 0"/>
      <mass value="0.195"/>
      <inertia ixx="0.00022" ixy="0" ixz="0" iyy="0.00021" iyz="0" izz="6.7e-05"/>
    </inertial>
    <collision>
      <origin xyz="0.0250 0.0000 0.0000" rpy="0 0 0"/>
      <geometry><sphere radius="0.02"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0 -0.0525" rpy="0 0 0"/>
      <geometry><box size="0.04 0.045 0.105"/></geometry>
      <material name="gtx3_body"/>
    </visual>
  </link>
  <joint name="r_knee" type="revolute">
    <parent link="r_thigh"/>
    <child link="r_shank"/>
    <origin xyz="0 0 -0.105" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0.000000" upper="2.268928" effort="6.0" velocity="6.6"/>
  </joint>
  <link name="r_ankle_link">
    <inertial>
      <origin xyz="0 0 0.0" rpy="0 0 0"/>
      <mass value="0.155"/>
      <inertia ixx="7e-05" ixy="0" ixz="0" iyy="4.3e-05" iyz="0" izz="7e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963 0 0"/>
      <geometry><cylinder radius="0.015" length="0.045"/></geometry>
      <material name="gtx3_joint"/>
    </visual>
  </link>
  <joint name="r_ankle_pitch" type="revolute">
    <parent link="r_shank"/>
    <child link="r_ankle_link"/>
    <origin xyz="0 0 -0.105" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.047198" upper="1.047198" effort="6.0" velocity="6.6"/>
  </joint>
  <link name="r_foot">
    <inertial>
      <origin xyz="-0.01 0 -0.017" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="5.7e-05" ixy="0" ixz="0" iyy="0.00017" iyz="0" izz="0.00022"/>
    </inertial>
    <collision>
      <origin xyz="-0.0800 -0.0400 -0.0300" rpy="0 0 0"/>
      <geometry><sphere radius="0.005"/></geometry>
    </collision>
    <collision>
      <origin xyz="-0.0800 0.0400 -0.0300" rpy="0 0 0"/>
      <geometry><sphere radius="0.005"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.0600 -0.0400 -0.0300" rpy="0 0 0"/>
      <geometry><sphere radius="0.005"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.0600 0.0400 -0.0300" rpy="0 0 0"/>
      <geometry><sphere radius="0.005"/></geometry>
    </collision>
    <visual>
      <origin xyz="-0.01 0 -0.03" rpy="0 0 0"/>
      <geometry><box size="0.15 0.09 0.01"/></geometry>
      <material name="gtx3_sole"/>
    </visual>
  </link>
  <joint name="r_ankle_roll" type="revolute">
    <parent link="r_ankle_link"/>
    <child link="r_foot"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.610865" upper="0.610865" effort="6.0" velocity="6.6"/>
  </joint>
  <link name="l_hip_yaw_link">
    <inertial>
      <origin xyz="0 0 -0.015" rpy="0 0 0"/>
      <mass value="0.165"/>
      <inertia ixx="3.9e-05" ixy="0" ixz="0" iyy="4.5e-05" iyz="0" izz="5e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.015" rpy="0 0 0"/>
      <geometry><cylinder radius="0.018" length="0.03"/></geometry>
      <material name="gtx3_joint"/>
    </visual>
  </link>
  <joint name="l_hip_yaw" type="revolute">
    <parent link="torso"/>
    <child link="l_hip_yaw_link"/>
    <origin xyz="0 0.04 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.785398" upper="0.785398" effort="6.0" velocity="6.6"/>
  </joint>
  <link name="l_hip_roll_link">
    <inertial>
      <origin xyz="0 0 0.0" rpy="0 0 0"/>
      <mass value="0.165"/>
      <inertia ixx="7.4e-05" ixy="0" ixz="0" iyy="4.6e-05" iyz="0" izz="7.4e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 1.5707963 0"/>
      <geometry><cylinder radius="0.018" length="0.04"/></geometry>
      <material name="gtx3_joint"/>
    </visual>
  </link>
  <joint name="l_hip_roll" type="revolute">
    <parent link="l_hip_yaw_link"/>
    <child link="l_hip_roll_link"/>
    <origin xyz="0 0 -0.03" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.436332" upper="0.785398" effort="6.0" velocity="6.6"/>
  </joint>
  <link name="l_thigh">
    <inertial>
      <origin xyz="0 0 -0.061" rpy="0 0 0"/>
      <mass value="0.205"/>
      <inertia ixx="0.00023" ixy="0" ixz="0" iyy="0.00022" iyz="0" izz="7e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.0525" rpy="0 0 0"/>
      <geometry><box size="0.04 0.045 0.105"/></geometry>
      <material name="gtx3_body"/>
    </visual>
  </link>
  <joint name="l_hip_pitch" type="revolute">
    <parent link="l_hip_roll_link"/>
    <child link="l_thigh"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.745329" upper="0.523599" effort="6.0" velocity="6.6"/>
  </joint>
  <link name="l_shank">
    <inertial>
      <origin xyz="0 0 -0.065" rpy="0 0 0"/>
      <mass value="0.195"/>
      <inertia ixx="0.00022" ixy="0" ixz="0" iyy="0.00021" iyz="0" izz="6.7e-05"/>
    </inertial>
    <collision>
      <origin xyz="0.0250 0.0000 0.0000" rpy="0 0 0"/>
      <geometry><sphere radius="0.02"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0 -0.0525" rpy="0 0 0"/>
      <geometry><box size="0.04 0.045 0.105"/></geometry>
      <material name="gtx3_body"/>
    </visual>
  </link>
  <joint name="l_knee" type="revolute">
    <parent link="l_thigh"/>
    <child link="l_shank"/>
    <origin xyz="0 0 -0.105" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0.000000" upper="2.268928" effort="6.0" velocity="6.6"/>
  </joint>
  <link name="l_ankle_link">
    <inertial>
      <origin xyz="0 0 0.0" rpy="0 0 0"/>
      <mass value="0.155"/>
      <inertia ixx="7e-05" ixy="0" ixz="0" iyy="4.3e-05" iyz="0" izz="7e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963 0 0"/>
      <geometry><cylinder radius="0.015" length="0.045"/></geometry>
      <material name="gtx3_joint"/>
    </visual>
  </link>
  <joint name="l_ankle_pitch" type="revolute">
    <parent link="l_shank"/>
    <child link="l_ankle_link"/>
    <origin xyz="0 0 -0.105" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.047198" upper="1.047198" effort="6.0" velocity="6.6"/>
  </joint>
  <link name="l_foot">
    <inertial>
      <origin xyz="-0.01 0 -0.017" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="5.7e-05" ixy="0" ixz="0" iyy="0.00017" iyz="0" izz="0.00022"/>
    </inertial>
    <collision>
      <origin xyz="-0.0800 -0.0400 -0.0300" rpy="0 0 0"/>
      <geometry><sphere radius="0.005"/></geometry>
    </collision>
    <collision>
      <origin xyz="-0.0800 0.0400 -0.0300" rpy="0 0 0"/>
      <geometry><sphere radius="0.005"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.0600 -0.0400 -0.0300" rpy="0 0 0"/>
      <geometry><sphere radius="0.005"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.0600 0.0400 -0.0300" rpy="0 0 0"/>
      <geometry><sphere radius="0.005"/></geometry>
    </collision>
    <visual>
      <origin xyz="-0.01 0 -0.03" rpy="0 0 0"/>
      <geometry><box size="0.15 0.09 0.01"/></geometry>
      <material name="gtx3_sole"/>
    </visual>
  </link>
  <joint name="l_ankle_roll" type="revolute">
    <parent link="l_ankle_link"/>
    <child link="l_foot"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.610865" upper="0.610865" effort="6.0" velocity="6.6"/>
  </joint>
<joint name="loop" type="fixed"><parent link="r_foot"/><child link="r_thigh"/></joint>
</robot>
