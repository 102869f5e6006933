<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>flight_model</name>
  <version>0.1.0</version>
  <description>The flight-physics plant: atmosphere, aircraft performance, 3-DOF dynamics, engines, sensors; owns /clock</description>
  <maintainer email="avionics@example.org">Avionics model team</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>

  <exec_depend>avionics_bus</exec_depend>
  <exec_depend>avionics_common</exec_depend>
  <exec_depend>avionics_ros</exec_depend>
  <exec_depend>navdata</exec_depend>
  <exec_depend>eicas_node</exec_depend>
  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
