<?xml version="1.0" encoding="UTF-8" ?>
<!-- The opt-in Fast DDS profile (ADRC_DDS_UDP=1): user data over UDPv4 on the loopback
     interface (127.0.0.1), never through the shared-memory transport.

     Why: with ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST, rmw_fastrtps_cpp (Jazzy) always adds
     Fast DDS's shared-memory transport. A process SIGKILLed while it held the lock of its
     shared-memory port left every writer to it blocked for 1 s (Fast DDS times such locks
     out after 1 s): the controller stopped for 1.0 s when the plant was killed under it. A
     reader that announces only a UDP locator cannot block its writers when it dies. The
     participant still creates its shared-memory segment; it opens no shared-memory port.

     Opt-in: ADRC_DDS_UDP=1 makes scripts/env.sh, adrc_attitude.nodes.processes.ros_env and
     every node's main() set FASTRTPS_DEFAULT_PROFILES_FILE to this file (unless one is set)
     instead of deep_shm.xml. Off by default: its socket held about 40 messages of each
     best-effort stream for a stalled recorder (deep_shm.xml: all of a 1 s stall), and on
     the 2-core machine the UDP transport cost timing margin (the docking phase's offline
     draws, fresh-clone CI runs); docs/ros_contract.md, "Transport". -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <participant profile_name="adrc_attitude_user_data_over_udp" is_default_profile="true">
      <rtps>
        <defaultUnicastLocatorList>
          <locator>
            <udpv4>
              <address>127.0.0.1</address>
            </udpv4>
          </locator>
        </defaultUnicastLocatorList>
      </rtps>
    </participant>
  </profiles>
</dds>
