<!-- Finishing experiment (SPEC 8, 9): workpiece A or B in the running machine; the predictor maps
     I_c and dRa on its measured face. Example:
       roslaunch virtual_finishing finishing.launch workpiece:=B media_mass:=3 duration:=1 -->
<launch>
  <arg name="workpiece" default="A"/>                <!-- A or B (SPEC 8) -->
  <arg name="media" default="RS 11 G"/>
  <arg name="speed" default="140"/>                  <!-- min^-1 -->
  <arg name="f_k" default="0.001"/>
  <arg name="media_mass" default="30.0"/>            <!-- kg -->
  <arg name="duration" default="15.0"/>              <!-- s after the drop (SPEC 1: 15 s of contact statistics) -->
  <arg name="spin_up" default="1.0"/>                <!-- s -->
  <arg name="position" default="[0.10, 0.0, 0.22]"/> <!-- m, where the workpiece is dropped -->
  <arg name="out" default="$(find virtual_finishing)/results/sessions/finishing"/>
  <arg name="record" default="true"/>
  <arg name="rviz" default="false"/>
  <include file="$(find virtual_finishing)/launch/session.launch">
    <arg name="config" value="$(find virtual_finishing)/config/experiments/machine_finishing.yaml"/>
    <arg name="name" value="finishing_$(arg workpiece)"/>
    <arg name="out" value="$(arg out)"/>
    <arg name="record" value="$(arg record)"/>
    <arg name="rviz" value="$(arg rviz)"/>
    <arg name="set" value="['machine.workpieces.0.type=$(arg workpiece)', 'machine.media=$(arg media)',
                            'machine.disc_speed_rpm=$(arg speed)', 'dem_overrides.stiffness_factor=$(arg f_k)',
                            'machine.media_mass=$(arg media_mass)', 'machine.duration=$(arg duration)',
                            'machine.spin_up_time=$(arg spin_up)', 'machine.workpieces.0.position=$(arg position)']"/>
  </include>
</launch>
