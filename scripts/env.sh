# Sourced by every project script: DDS stays on this host, on a domain of the project's own.
# A caller may choose the domain (tests give each process group its own); default 42.
export ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST
export ROS_DOMAIN_ID="${ROS_DOMAIN_ID:-42}"
export RMW_IMPLEMENTATION="${RMW_IMPLEMENTATION:-rmw_fastrtps_cpp}"
# ADRC_DDS_UDP=1: the project's Fast DDS profile (user data over UDP on 127.0.0.1, no
# shared-memory port; config/dds/localhost_udp.xml says why and what it costs). Off by default.
if [ "${ADRC_DDS_UDP:-0}" = "1" ]; then
  export FASTRTPS_DEFAULT_PROFILES_FILE="${FASTRTPS_DEFAULT_PROFILES_FILE-$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)/config/dds/localhost_udp.xml}"
fi
