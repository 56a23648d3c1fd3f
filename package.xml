<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>adrc_attitude</name>
  <version>0.1.0</version>
  <description>Attitude loop of the docking test bench's two-axis turntable: deadband-hysteresis
    relay and enhanced ADRC (NTD, NESO, adaptive deadband), a simulated plant, and the tools
    to run, score and compare test phases.</description>
  <maintainer email="adrc-attitude@example.com">adrc_attitude maintainers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>std_srvs</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>ament_index_python</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <!-- compiles the control-law kernels (adrc_attitude/core/kernel.py); without it they run as Python -->
  <exec_depend>python3-numba</exec_depend>
  <exec_depend>rcl_interfaces</exec_depend>
  <exec_depend>lifecycle_msgs</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <!-- recording and reading MCAP bags, and tune: pip packages pinned in requirements.txt -->
  <exec_depend>python3-mcap</exec_depend>
  <exec_depend>python3-mcap-ros2-support</exec_depend>
  <exec_depend>python3-optuna</exec_depend>
  <!-- tune's storage: SQLAlchemy, and psycopg 3, its default PostgreSQL driver (tune, storage postgresql://...) -->
  <exec_depend>python3-sqlalchemy</exec_depend>
  <exec_depend>python3-psycopg</exec_depend>

  <test_depend>ament_flake8</test_depend>
  <test_depend>ament_pep257</test_depend>
  <test_depend>python3-pytest</test_depend>
  <test_depend>python3-hypothesis</test_depend>
  <!-- an independent bag reader: the tests and live-acceptance count recordings with it -->
  <test_depend>python3-rosbags</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
