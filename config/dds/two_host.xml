<?xml version="1.0" encoding="UTF-8"?>
<!--
  Robot and laptop (docs/deployments.md): the participant profile of a deployment over a real
  network, with unicast discovery between known hosts. Never the default: config/deploy/robot.yaml
  and laptop.yaml select it. The addresses are not here, they differ per machine: every process
  reads them from the environment (common/dds/include/ilm/dds/host_network.hpp):

    ILM_DDS_ADDRESS=10.0.0.11  ILM_DDS_PEERS=10.0.0.20  ilm-launch config/deploy/robot.yaml

  binds the participant to 10.0.0.11 only (the UDPv4 transport's only interface, its metatraffic
  and user-data unicast locators) and discovers the processes of 10.0.0.11 and 10.0.0.20 through
  initial peers; no multicast is ever sent. A process started from this file without
  ILM_DDS_ADDRESS refuses to start, since Fast DDS would otherwise use every interface.

  Detection: a participant lease of 2 s (announced every 0.5 s; Fast DDS's default is 20 s) drops
  a peer 2 s into a link cut and re-matches it when the link returns; the 200 ms deadline on
  pose_estimate (topics.xml) switches fusion to the onboard solver long before that (measured in
  docs/deployments.md, "Tested over a real link"); reliable writers heartbeat every 100 ms, so a
  sample lost on the link is repaired at the next heartbeat. Topic QoS: topics.xml beside this
  file.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <!-- No interfaceWhiteList: the address comes from ILM_DDS_ADDRESS. -->
        <transport_id>ilm_udp_host</transport_id>
        <type>UDPv4</type>
        <!-- Initial peers without a port reach participant ids 0..N-1 on each host; a host runs up
             to a dozen processes (and tools such as ilm-ctl), so allow 32. -->
        <maxInitialPeersRange>32</maxInitialPeersRange>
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
