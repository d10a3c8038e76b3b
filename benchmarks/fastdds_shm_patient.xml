<?xml version="1.0" encoding="UTF-8" ?>
<!-- An experiment of benchmarks/recorder_stall.py, not shipped to the nodes: the default
     participant with Fast DDS's shared-memory transport given 30 s, instead of 1 s, before
     it declares a port whose reader does not answer dead. UDP is loopback-only, as under
     ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST. -->
<dds xmlns="http://www.eprosima.com">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>patient_shm</transport_id>
        <type>SHM</type>
        <healthy_check_timeout_ms>30000</healthy_check_timeout_ms>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>loopback_udp</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList><address>127.0.0.1</address></interfaceWhiteList>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="patient_default" is_default_profile="true">
      <rtps>
        <userTransports>
          <transport_id>patient_shm</transport_id>
          <transport_id>loopback_udp</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>
  </profiles>
</dds>
