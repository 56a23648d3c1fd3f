<?xml version="1.0" encoding="UTF-8" ?>
<!-- The opt-in Fast DDS profile (ADRC_DDS_SHM=1): Fast DDS's own transports (shared
     memory, and UDPv4 for discovery and for peers on other hosts), with a deeper
     shared-memory port.

     Why deeper: a participant's shared-memory listening port holds 512 messages by
     default, shared by every topic the participant reads. The recorder reads about 1,750
     messages a second in a bench run, so a recorder descheduled for more than about 0.3 s
     lost best-effort messages. With 4,096 messages per port and a 4 MB segment per
     participant (what the writer holds until every reader has taken it), a port rides out
     about 2 s of a stalled reader. Cost: /dev/shm, about 4.5 MB per participant.

     Why not the default: a reader SIGKILLed while it held its port's lock leaves every
     writer to it waiting for Fast DDS's lock timeout (1 s, twice): a bystander killed while
     it read the turntable's topics froze the controller's and the plant's sends for 2-3 s
     (docs/ros_contract.md, "Transport"). loopback_udp.xml, the default, cannot be frozen
     that way.

     Nothing here binds DDS to this host: ROS_AUTOMATIC_DISCOVERY_RANGE does. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>adrc_attitude_shm</transport_id>
        <type>SHM</type>
        <segment_size>4194304</segment_size>
        <port_queue_capacity>4096</port_queue_capacity>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>adrc_attitude_udpv4</transport_id>
        <type>UDPv4</type>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="adrc_attitude_deep_shm" is_default_profile="true">
      <rtps>
        <userTransports>
          <transport_id>adrc_attitude_shm</transport_id>
          <transport_id>adrc_attitude_udpv4</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>
  </profiles>
</dds>
