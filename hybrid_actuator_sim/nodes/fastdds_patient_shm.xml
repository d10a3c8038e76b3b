<?xml version="1.0" encoding="UTF-8" ?>
<!-- The default participant of our nodes, when HYBRID_ACTUATOR_SIM_PATIENT_SHM=1 and the
     user gives Fast DDS no profile of their own (nodes/_fastdds.py): Fast DDS's two
     built-in transports, shared memory and UDPv4 (with rmw_fastrtps's LOCALHOST range of
     32 initial peers), with one change. A shared-memory port whose reader has not answered for
     healthy_check_timeout_ms is declared dead, and a recorder that the host stopped for
     longer than that (1 s by default) could resume to a stream that never came back
     (benchmarks/recorder_stall.py). The reader's own participant creates its port and
     sets this value for it, so each node's profile protects what that node receives.
     Under ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST, rmw_fastrtps adds its own transports
     after these, as it does to the built-in ones. -->
<dds xmlns="http://www.eprosima.com">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>patient_shm</transport_id>
        <type>SHM</type>
        <healthy_check_timeout_ms>30000</healthy_check_timeout_ms>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>udp</transport_id>
        <type>UDPv4</type>
        <maxInitialPeersRange>32</maxInitialPeersRange>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="hybrid_actuator_sim_patient_shm" is_default_profile="true">
      <rtps>
        <userTransports>
          <transport_id>patient_shm</transport_id>
          <transport_id>udp</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>
  </profiles>
</dds>
