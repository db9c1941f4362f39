<!-- Force measurement (SPEC 7): the wireless sensor in the running machine, `repetitions`
     measurements of `measurement_duration` each. Example (short, reduced fill):
       roslaunch virtual_finishing force_measurement.launch media_mass:=2 measurement_duration:=0.5 repetitions:=2
     In a reduced fill the 562 g sensor rests on a few media, and at the study's f_k = 0.001 it can
     press one of them near its size into the soft polyurethane (0.90 L, 14 N into the bowl wall,
     in one run of 2 kg); the machine walls hold it out, up to dem.max_overlap_fraction
     (1.3 L in machine_sensor.yaml), where the run stops as unstable rather than let it through. -->
<launch>
  <arg name="media" default="RS 11 G"/>              <!-- media type of config/media.yaml -->
  <arg name="speed" default="140"/>                  <!-- disc speed, min^-1 (SPEC 1: 120, 140, 160) -->
  <arg name="f_k" default="0.001"/>                  <!-- stiffness factor f_k (SPEC 5) -->
  <arg name="media_mass" default="30.0"/>            <!-- kg (SPEC 1: 30) -->
  <arg name="measurement_duration" default="30.0"/>  <!-- s (SPEC 7: 30) -->
  <arg name="repetitions" default="6"/>              <!-- (SPEC 7: 6) -->
  <arg name="spin_up" default="1.0"/>                <!-- s of disc turning before the sensor drops -->
  <arg name="sensor_position" default="[0.10, 0.0, 0.22]"/>  <!-- m, where the sensor is dropped -->
  <arg name="out" default="$(find virtual_finishing)/results/sessions/force_measurement"/>
  <arg name="record" default="true"/>
  <arg name="rviz" default="false"/>
  <arg name="duration" value="$(eval float(arg('measurement_duration')) * int(arg('repetitions')))"/>
  <include file="$(find virtual_finishing)/launch/session.launch">
    <arg name="config" value="$(find virtual_finishing)/config/experiments/machine_sensor.yaml"/>
    <arg name="name" value="force_measurement"/>
    <arg name="out" value="$(arg out)"/>
    <arg name="record" value="$(arg record)"/>
    <arg name="rviz" value="$(arg rviz)"/>
    <arg name="set" value="['machine.media=$(arg media)', 'machine.disc_speed_rpm=$(arg speed)',
                            'dem_overrides.stiffness_factor=$(arg f_k)', 'machine.media_mass=$(arg media_mass)',
                            'machine.spin_up_time=$(arg spin_up)', 'machine.workpieces.0.position=$(arg sensor_position)',
                            'machine.duration=$(arg duration)']"/>
    <arg name="sensor_set" value="['sensor.measurement_duration_s=$(arg measurement_duration)',
                                   'sensor.repetitions=$(arg repetitions)']"/>
  </include>
</launch>
