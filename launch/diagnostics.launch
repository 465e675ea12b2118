<!-- The diagnostics aggregator: every node's /diagnostics grouped by
     config/diagnostics/analyzers.yaml into /diagnostics_agg (README "Diagnostics"). Read it
     with `rostopic echo /diagnostics_agg` or rosdiagnostic. sim.launch and testbed.launch
     include it (arg diagnostics, default true); localisation:=true adds the Localisation
     group (cameras and the localiser's robots), which would be STALE without a localiser;
     visualisation:=true the visualiser's group. -->
<launch>
  <arg name="localisation" default="true"/>
  <arg name="visualisation" default="false"/>
  <node pkg="diagnostic_aggregator" type="aggregator_node" name="diagnostic_aggregator">
    <rosparam command="load" file="$(find mvpc_testbed)/config/diagnostics/analyzers.yaml"/>
    <rosparam if="$(arg localisation)" command="load"
              file="$(find mvpc_testbed)/config/diagnostics/localisation_analyzers.yaml"/>
    <rosparam if="$(arg visualisation)" command="load"
              file="$(find mvpc_testbed)/config/diagnostics/visualisation_analyzers.yaml"/>
  </node>
</launch>
