<!-- Shows a diagnosis (vf_diagnose's DIR/regions.yaml) on the bodies: the located dRa intervals on
     the measured face, the force findings above the sensor, the verdict. With a session replay
     (replay.launch) the workpiece and sensor frames come from its /tf.
       roslaunch virtual_finishing diagnosis.launch regions:=/path/to/diagnosis/regions.yaml -->
<launch>
  <arg name="regions"/>
  <arg name="setting" default=""/>                 <!-- default: the first setting in the file -->
  <arg name="workpiece_frame" default="workpiece_0"/>
  <arg name="sensor_frame" default="sensor"/>
  <arg name="rviz" default="true"/>
  <node pkg="virtual_finishing" type="diagnosis_markers" name="diagnosis_markers" output="screen" required="true">
    <param name="regions" value="$(arg regions)"/>
    <param name="setting" value="$(arg setting)"/>
    <param name="workpiece_frame" value="$(arg workpiece_frame)"/>
    <param name="sensor_frame" value="$(arg sensor_frame)"/>
  </node>
  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(find virtual_finishing)/config/session.rviz"/>
</launch>
