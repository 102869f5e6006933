<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>avionics_cli</name>
  <version>0.1.0</version>
  <description>The ./avionics command: fly, graph, bus echo, bench; the process launcher and the fast-time engine</description>
  <maintainer email="avionics@example.org">Avionics model team</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>rclpy</exec_depend>

  <exec_depend>avionics_bus</exec_depend>
  <exec_depend>avionics_common</exec_depend>
  <exec_depend>avionics_ros</exec_depend>
  <exec_depend>eicas_node</exec_depend>
  <exec_depend>fcc_node</exec_depend>
  <exec_depend>fdr_node</exec_depend>
  <exec_depend>flight_recordings</exec_depend>
  <exec_depend>fmc_node</exec_depend>
  <exec_depend>navdata</exec_depend>
  <exec_depend>view_node</exec_depend>
  <exec_depend>ssr_ground_station</exec_depend>
  <exec_depend>xpdr_node</exec_depend>
  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
