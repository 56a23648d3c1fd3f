# Sourced by every project script: DDS stays on this host, on a domain of the project's own.
# A caller may choose the domain (tests give each process group its own); default 42.
export ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST
export ROS_DOMAIN_ID="${ROS_DOMAIN_ID:-42}"
export RMW_IMPLEMENTATION="${RMW_IMPLEMENTATION:-rmw_fastrtps_cpp}"
# The project's Fast DDS profile, unless one is set (empty: Fast DDS's defaults):
# config/dds/loopback_udp.xml (user data over UDP on 127.0.0.1, deep socket buffers: no
# reader that dies can stall a writer), or with ADRC_DDS_SHM=1 config/dds/deep_shm.xml
# (shared memory with a deep port). Each file says why and what it costs.
_adrc_dds="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)/config/dds"
if [ "${ADRC_DDS_SHM:-0}" = "1" ]; then
  export FASTRTPS_DEFAULT_PROFILES_FILE="${FASTRTPS_DEFAULT_PROFILES_FILE-$_adrc_dds/deep_shm.xml}"
else
  export FASTRTPS_DEFAULT_PROFILES_FILE="${FASTRTPS_DEFAULT_PROFILES_FILE-$_adrc_dds/loopback_udp.xml}"
fi
unset _adrc_dds
