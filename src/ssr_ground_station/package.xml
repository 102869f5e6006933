<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>ssr_ground_station</name>
  <version>0.1.0</version>
  <description>A ground station outside the aircraft: SSR interrogations and an ADS-B receiver decoding with pyModeS</description>
  <maintainer email="avionics@example.org">Avionics model team</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>avionics_bus</exec_depend>
  <exec_depend>avionics_ros</exec_depend>
  <exec_depend>navdata</exec_depend>
  <exec_depend>xpdr_node</exec_depend>
  <test_depend>avionics_common</test_depend>
  <test_depend>fdr_node</test_depend>
  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
