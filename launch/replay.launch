<!-- Replays a recorded session bag with its clock and shows it in rviz: machine and piece meshes,
     media (one list marker per type), contacts, the sensor force and the dRa map.
       roslaunch virtual_finishing replay.launch bag:=/path/to/session.bag -->
<launch>
  <arg name="bag"/>
  <arg name="rate" default="1.0"/>          <!-- playback speed (1 = simulated time as recorded) -->
  <arg name="rviz" default="true"/>
  <arg name="play_args" default=""/>      <!-- more rosbag play options, e.g. -l to loop -->
  <param name="/use_sim_time" value="true"/>
  <rosparam command="load" file="$(find virtual_finishing)/config/session.yaml"/>
  <node pkg="virtual_finishing" type="session_markers" name="session_markers" output="screen">
    <param name="mesh_root" value="$(find virtual_finishing)"/>
  </node>
  <node pkg="rosbag" type="play" name="player" required="true"
        args="--clock -d 1 -r $(arg rate) $(arg play_args) $(arg bag)"/>
  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(find virtual_finishing)/config/session.rviz"/>
</launch>
