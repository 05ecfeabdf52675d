<?xml version="1.0"?>
<robot name="arm">
  <link name="base"/>
  <link name="mount"/>
  <link name="l1"/>
  <link name="tool0"/>
  <joint name="fixed_mount" type="fixed">
    <parent link="base"/>
    <child link="mount"/>
    <origin xyz="0 0 0.05" rpy="0.1 0 0"/>
  </joint>
  <joint name="spin" type="continuous">
    <parent link="mount"/>
    <child link="l1"/>
    <axis xyz="1 0 0"/>
  </joint>
  <joint name="flange" type="fixed">
    <parent link="l1"/>
    <child link="tool0"/>
    <origin xyz="0 0 0.3"/>
  </joint>
</robot>
