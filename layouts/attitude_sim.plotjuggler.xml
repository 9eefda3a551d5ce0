<?xml version='1.0' encoding='UTF-8'?>
<!-- Copyright 2026 The attitude_sim authors -->
<!-- SPDX-License-Identifier: Apache-2.0 -->
<!-- PlotJuggler layout of the attitude_sim plant (root namespace), against header stamps:
     live:  ros2 run plotjuggler plotjuggler -l .../share/attitude_sim/layouts/attitude_sim.plotjuggler.xml (yes: start the ROS2 Topic Subscriber)
     a bag: ros2 run plotjuggler plotjuggler -d out/demo_DATE/bag/bag.mcap -l .../attitude_sim.plotjuggler.xml (no streamer) -->
<root>
 <tabbed_widget name="Main Window" parent="main_window">
  <Tab containers="1" tab_name="attitude">
   <Container>
    <DockSplitter orientation="-" count="2" sizes="0.5;0.5">
     <DockSplitter orientation="|" count="2" sizes="0.5;0.5">
      <DockArea name="3-2-1 Euler angles (rad): roll, pitch, yaw">
       <plot mode="TimeSeries" flip_x="false" flip_y="false" style="Lines">
        <range bottom="-1" top="1" left="0" right="1"/>
        <limitY/>
        <curve name="/attitude/euler/vector/x" color="#d62728"/>
        <curve name="/attitude/euler/vector/y" color="#2ca02c"/>
        <curve name="/attitude/euler/vector/z" color="#1f77b4"/>
       </plot>
      </DockArea>
      <DockArea name="body rates (rad/s, body axes)">
       <plot mode="TimeSeries" flip_x="false" flip_y="false" style="Lines">
        <range bottom="-1" top="1" left="0" right="1"/>
        <limitY/>
        <curve name="/attitude/body_rates/vector/x" color="#d62728"/>
        <curve name="/attitude/body_rates/vector/y" color="#2ca02c"/>
        <curve name="/attitude/body_rates/vector/z" color="#1f77b4"/>
       </plot>
      </DockArea>
     </DockSplitter>
     <DockSplitter orientation="|" count="2" sizes="0.5;0.5">
      <DockArea name="quaternion (x, y, z, w), body in world">
       <plot mode="TimeSeries" flip_x="false" flip_y="false" style="Lines">
        <range bottom="-1" top="1" left="0" right="1"/>
        <limitY/>
        <curve name="/attitude/quaternion/quaternion/x" color="#d62728"/>
        <curve name="/attitude/quaternion/quaternion/y" color="#2ca02c"/>
        <curve name="/attitude/quaternion/quaternion/z" color="#1f77b4"/>
        <curve name="/attitude/quaternion/quaternion/w" color="#9467bd"/>
       </plot>
      </DockArea>
      <DockArea name="angular momentum H_I (N m s, world axes)">
       <plot mode="TimeSeries" flip_x="false" flip_y="false" style="Lines">
        <range bottom="-1" top="1" left="0" right="1"/>
        <limitY/>
        <curve name="/attitude/angular_momentum/vector/x" color="#d62728"/>
        <curve name="/attitude/angular_momentum/vector/y" color="#2ca02c"/>
        <curve name="/attitude/angular_momentum/vector/z" color="#1f77b4"/>
       </plot>
      </DockArea>
     </DockSplitter>
    </DockSplitter>
   </Container>
  </Tab>
  <Tab containers="1" tab_name="control and energy">
   <Container>
    <DockSplitter orientation="-" count="2" sizes="0.5;0.5">
     <DockSplitter orientation="|" count="2" sizes="0.5;0.5">
      <DockArea name="torque command (N m, body axes)">
       <plot mode="TimeSeries" flip_x="false" flip_y="false" style="Lines">
        <range bottom="-1" top="1" left="0" right="1"/>
        <limitY/>
        <curve name="/torque/vector/x" color="#d62728"/>
        <curve name="/torque/vector/y" color="#2ca02c"/>
        <curve name="/torque/vector/z" color="#1f77b4"/>
       </plot>
      </DockArea>
      <DockArea name="pointing error slew/error (rad, body axes)">
       <plot mode="TimeSeries" flip_x="false" flip_y="false" style="Lines">
        <range bottom="-1" top="1" left="0" right="1"/>
        <limitY/>
        <curve name="/slew/error/vector/x" color="#d62728"/>
        <curve name="/slew/error/vector/y" color="#2ca02c"/>
        <curve name="/slew/error/vector/z" color="#1f77b4"/>
       </plot>
      </DockArea>
     </DockSplitter>
     <DockSplitter orientation="|" count="2" sizes="0.5;0.5">
      <DockArea name="kinetic energy (J)">
       <plot mode="TimeSeries" flip_x="false" flip_y="false" style="Lines">
        <range bottom="-1" top="1" left="0" right="1"/>
        <limitY/>
        <curve name="/diagnostics//attitude_dynamics//attitude_dynamics: attitude plant/kinetic_energy_J" color="#d62728"/>
       </plot>
      </DockArea>
      <DockArea name="|H| (N m s)">
       <plot mode="TimeSeries" flip_x="false" flip_y="false" style="Lines">
        <range bottom="-1" top="1" left="0" right="1"/>
        <limitY/>
        <curve name="/diagnostics//attitude_dynamics//attitude_dynamics: attitude plant/angular_momentum_norm_Nms" color="#d62728"/>
       </plot>
      </DockArea>
     </DockSplitter>
    </DockSplitter>
   </Container>
  </Tab>
  <currentTabIndex index="0"/>
 </tabbed_widget>
 <use_relative_time_offset enabled="0"/>
 <streaming_buffer_size value="120"/>
 <Plugins>
  <plugin ID="DataLoad ROS2 bags">
   <use_header_stamp value="true"/>
   <discard_large_arrays value="true"/>
   <max_array_size value="100"/>
   <boolean_strings_to_number value="true"/>
   <remove_suffix_from_strings value="true"/>
   <selected_topics value="/attitude/angular_momentum;/attitude/body_rates;/attitude/euler;/attitude/quaternion;/diagnostics;/slew/error;/torque"/>
  </plugin>
  <plugin ID="ROS2 Topic Subscriber">
   <use_header_stamp value="true"/>
   <discard_large_arrays value="true"/>
   <max_array_size value="100"/>
   <boolean_strings_to_number value="true"/>
   <remove_suffix_from_strings value="true"/>
   <selected_topics value="/attitude/angular_momentum;/attitude/body_rates;/attitude/euler;/attitude/quaternion;/diagnostics;/slew/error;/torque"/>
  </plugin>
 </Plugins>
 <previouslyLoaded_Datafiles/>
 <previouslyLoaded_Streamer name="ROS2 Topic Subscriber"/>
 <customMathEquations/>
 <snippets/>
</root>
