<!-- Calibration experiments (SPEC 6): experiment:=drop_test, incline or pendulum. -->
<launch>
  <arg name="experiment" default="drop_test"/>
  <arg name="out" default="$(find virtual_finishing)/results/sessions/$(arg experiment)"/>
  <arg name="record" default="true"/>
  <arg name="rviz" default="false"/>
  <include file="$(find virtual_finishing)/launch/session.launch">
    <arg name="config" value="$(find virtual_finishing)/config/experiments/$(arg experiment).yaml"/>
    <arg name="name" value="$(arg experiment)"/>
    <arg name="out" value="$(arg out)"/>
    <arg name="record" value="$(arg record)"/>
    <arg name="rviz" value="$(arg rviz)"/>
  </include>
</launch>
