<?xml version="1.0" encoding="UTF-8" ?>
<!-- The default Fast DDS profile of every process the project starts: user data over UDPv4
     on the loopback interface (127.0.0.1), with deep socket buffers; never through a
     shared-memory port.

     Why: a writer to a shared-memory port waits when the port's reader died holding its
     lock (Fast DDS times such a lock out after 1 s, twice). With the shared-memory profile
     (deep_shm.xml) a bystander SIGKILLed while it read the turntable's topics froze the
     controller's and the plant's sends for 2.0-3.0 s. A participant that announces only a
     UDP locator cannot block a writer by dying. A reader on Fast DDS's default profile
     still announces a shared-memory port, which this profile cannot refuse (below): on the
     bench such readers read the mirror's copies of the loop's topics, never the loop's own
     writers (docs/ros_contract.md, "Transport" and "Isolation").

     The buffers: a reader's receive socket is where a stalled reader's best-effort data
     waits. 8 MB is asked for (the kernel grants at most net.core.rmem_max, and reports
     twice what it grants); with rmem_max at 4 MB a recorder stopped for 1 s loses nothing.
     With the kernel's usual 208 KB it keeps about 0.1 s: docs/realtime.md says how to raise
     it. rmw_fastrtps_cpp still adds its shared-memory transport under
     ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST; the participant opens no port on it.

     Nothing here binds DDS to this host: ROS_AUTOMATIC_DISCOVERY_RANGE does. A process with
     FASTRTPS_DEFAULT_PROFILES_FILE already set keeps its own (an empty value means Fast
     DDS's defaults); ADRC_DDS_SHM=1 picks deep_shm.xml instead. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>adrc_attitude_udpv4</transport_id>
        <type>UDPv4</type>
        <receiveBufferSize>8388608</receiveBufferSize>
        <sendBufferSize>1048576</sendBufferSize>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="adrc_attitude_loopback_udp" is_default_profile="true">
      <rtps>
        <userTransports>
          <transport_id>adrc_attitude_udpv4</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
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
