<?xml version="1.0"?>
<!-- random6r: written by tests/dh_chains.py from a standard-DH table. Link i's frame is DH frame
     i-1 turned by joint i; joint i+1's origin is DH row i, Tz(d) Tx(a) Rx(alpha), then the
     row's theta offset Rz(offset). -->
<robot name="random6r">
  <link name="base_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.004" ixy="0" ixz="0" iyy="0.004" iyz="0" izz="0.004"/>
    </inertial>
  </link>
  <link name="link1">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.004" ixy="0" ixz="0" iyy="0.004" iyz="0" izz="0.004"/>
    </inertial>
  </link>
  <joint name="joint1" type="continuous">
    <parent link="base_link"/>
    <child link="link1"/>
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 1.1055254871596079"/>
    <axis xyz="0 0 1"/>
    <limit velocity="1.0" effort="100.0"/>
  </joint>
  <link name="link2">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.004" ixy="0" ixz="0" iyy="0.004" iyz="0" izz="0.004"/>
    </inertial>
  </link>
  <joint name="joint2" type="continuous">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0.12339473297264211 0.0 0.07503713420930719" rpy="2.052436699487971 -0.32233860605186115 -0.16409417802214582"/>
    <axis xyz="0 0 1"/>
    <limit velocity="1.0" effort="100.0"/>
  </joint>
  <link name="link3">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.004" ixy="0" ixz="0" iyy="0.004" iyz="0" izz="0.004"/>
    </inertial>
  </link>
  <joint name="joint3" type="continuous">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="-0.08008424949617099 0.0 0.10811669655891831" rpy="-2.5958389199429868 0.02016697871037254 -0.033194364445238767"/>
    <axis xyz="0 0 1"/>
    <limit velocity="1.0" effort="100.0"/>
  </joint>
  <link name="link4">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.004" ixy="0" ixz="0" iyy="0.004" iyz="0" izz="0.004"/>
    </inertial>
  </link>
  <joint name="joint4" type="continuous">
    <parent link="link3"/>
    <child link="link4"/>
    <origin xyz="-0.13848158540496058 0.0 0.22394050844721525" rpy="2.7336999133700064 -0.38375901185543404 -0.7139553950638043"/>
    <axis xyz="0 0 1"/>
    <limit velocity="1.0" effort="100.0"/>
  </joint>
  <link name="link5">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.004" ixy="0" ixz="0" iyy="0.004" iyz="0" izz="0.004"/>
    </inertial>
  </link>
  <joint name="joint5" type="continuous">
    <parent link="link4"/>
    <child link="link5"/>
    <origin xyz="0.1793679101873446 0.0 -0.08282063490401559" rpy="-0.34020527060466066 0.2540862277325947 0.6174883534618665"/>
    <axis xyz="0 0 1"/>
    <limit velocity="1.0" effort="100.0"/>
  </joint>
  <link name="link6">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.004" ixy="0" ixz="0" iyy="0.004" iyz="0" izz="0.004"/>
    </inertial>
  </link>
  <joint name="joint6" type="continuous">
    <parent link="link5"/>
    <child link="link6"/>
    <origin xyz="0.0805470761638616 0.0 -0.001819893191755323" rpy="2.535955761821045 -0.27468308014541803 2.768247408570494"/>
    <axis xyz="0 0 1"/>
    <limit velocity="1.0" effort="100.0"/>
  </joint>
  <link name="flange"/>
  <joint name="flange_mount" type="fixed">
    <parent link="link6"/>
    <child link="flange"/>
    <origin xyz="0.0 0.0 0.09654900975182645" rpy="0.0 0.0 0.0"/>
  </joint>
  <link name="weld_tip"/>
  <joint name="tool_mount" type="fixed">
    <parent link="flange"/>
    <child link="weld_tip"/>
    <origin xyz="0.04060660171779821 0.0 0.3806066017177982" rpy="0.0 0.7853981633974483 0.0"/>
  </joint>
</robot>
