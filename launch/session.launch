<!-- The nodes every session runs (included by the experiment launch files, not started alone):
     dem_simulator (required: the session ends with it), force_sensor, roughness_predictor, the
     bag recorder, and on request the markers and rviz. -->
<launch>
  <arg name="config"/>                      <!-- experiment config (config/experiments/*.yaml) -->
  <arg name="name"/>                        <!-- experiment name: the bag is <out>/<name>_<date-time>.bag -->
  <arg name="set" default="[]"/>            <!-- YAML list of "key.path=value" overrides of the config -->
  <arg name="sensor_set" default="[]"/>     <!-- YAML list of overrides of config/sensor.yaml -->
  <arg name="out"/>                         <!-- folder for the bag, results, sensor log and profiles -->
  <arg name="record" default="true"/>       <!-- record every topic to a bag (lz4) -->
  <arg name="rviz" default="false"/>        <!-- open rviz with config/session.rviz -->
  <arg name="sensor_config" default="$(find virtual_finishing)/config/sensor.yaml"/>
  <arg name="predictor_config" default="$(find virtual_finishing)/config/predictor.yaml"/>

  <param name="/use_sim_time" value="true"/>
  <rosparam command="load" file="$(find virtual_finishing)/config/session.yaml"/>

  <node pkg="virtual_finishing" type="dem_simulator" name="dem_simulator" required="true" output="screen">
    <param name="config" value="$(arg config)"/>
    <param name="output_dir" value="$(arg out)"/>
    <param name="sensor_config" value="$(arg sensor_config)"/>
    <rosparam param="set" subst_value="true">$(arg set)</rosparam>
    <rosparam param="sensor_set" subst_value="true">$(arg sensor_set)</rosparam>
  </node>
  <node pkg="virtual_finishing" type="force_sensor" name="force_sensor" output="screen">
    <param name="sensor_config" value="$(arg sensor_config)"/>
    <param name="output_dir" value="$(arg out)"/>
    <rosparam param="set" subst_value="true">$(arg sensor_set)</rosparam>
  </node>
  <node pkg="virtual_finishing" type="roughness_predictor" name="roughness_predictor" output="screen">
    <param name="predictor_config" value="$(arg predictor_config)"/>
    <param name="output_dir" value="$(arg out)"/>
  </node>
  <node if="$(arg record)" pkg="rosbag" type="record" name="session_recorder"
        args="--lz4 -a -x '/markers(/.*)?|/rosout(_agg)?' -o $(arg out)/$(arg name)"/>
  <group if="$(arg rviz)">
    <node pkg="virtual_finishing" type="session_markers" name="session_markers">
      <param name="mesh_root" value="$(find virtual_finishing)"/>
    </node>
    <node pkg="rviz" type="rviz" name="rviz" args="-d $(find virtual_finishing)/config/session.rviz"/>
  </group>
</launch>
