<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>fcmc_node</name>
  <version>0.1.0</version>
  <description>Fuel control and monitoring computers (FCMC): fuel quantity, CG, feed and transfer sequence, fuel alerts, ARINC 429 outputs</description>
  <maintainer email="avionics@example.org">Avionics model team</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>rclpy</exec_depend>

  <exec_depend>avionics_bus</exec_depend>
  <exec_depend>avionics_common</exec_depend>
  <exec_depend>avionics_ros</exec_depend>
  <test_depend>flight_model</test_depend>
  <test_depend>fmc_node</test_depend>
  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
