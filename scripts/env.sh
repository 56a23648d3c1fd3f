# Sourced by every project script: DDS stays on this host, on a domain of the project's own.
# A caller may choose the domain (tests give each process group its own); default 42.
export ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST
export ROS_DOMAIN_ID="${ROS_DOMAIN_ID:-42}"
export RMW_IMPLEMENTATION="${RMW_IMPLEMENTATION:-rmw_fastrtps_cpp}"
