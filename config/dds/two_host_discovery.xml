<?xml version="1.0" encoding="UTF-8"?>
<!--
  Robot and laptop on a team network (docs/deployments.md): like two_host.xml, but participants
  discover each other through a discovery server (Fast DDS's CLIENT role) instead of a list of
  peers, so a team of robots, laptops and tools needs to know one address only. Every process reads
  from the environment (common/dds/include/ilm/dds/host_network.hpp):

    ILM_DDS_ADDRESS=10.0.0.11  ILM_DDS_DISCOVERY_SERVER=10.0.0.20:11811  ilm-launch ...

  The server is services/ilm-discovery-server, started with the same ILM_DDS_ADDRESS rule on its
  host: a server that listened on every interface would answer a client of its own host on
  127.0.0.1, and that client would never discover it. A process that starts while the server is
  out of reach finds no one (docs/deployments.md, "A discovery server"). Lease and heartbeats as
  in two_host.xml; topic QoS: topics.xml beside this file.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <!-- No interfaceWhiteList: the address comes from ILM_DDS_ADDRESS. -->
        <transport_id>ilm_udp_host</transport_id>
        <type>UDPv4</type>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="ilm_participant" is_default_profile="true">
      <rtps>
        <userTransports>
          <transport_id>ilm_udp_host</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>2</sec></leaseDuration>
            <leaseAnnouncement><sec>0</sec><nanosec>500000000</nanosec></leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
