# Sourced by every project script: DDS stays on this host, on a domain of the project's own.
# A caller may choose the domain (tests give each process group its own); default 42.
export ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST
export ROS_DOMAIN_ID="${ROS_DOMAIN_ID:-42}"
export RMW_IMPLEMENTATION="${RMW_IMPLEMENTATION:-rmw_fastrtps_cpp}"
# Fast DDS over UDP on the loopback only, no shared memory: a writer to a reader whose
# process was killed blocked for Fast DDS's 1 s shared-memory health check (the controller
# stopped for 1.0 s when the plant was SIGKILLed in the fault tests). A caller may choose.
export FASTDDS_BUILTIN_TRANSPORTS="${FASTDDS_BUILTIN_TRANSPORTS:-UDPv4}"
