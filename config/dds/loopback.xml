<?xml version="1.0" encoding="UTF-8"?>
<!--
  Default DDS profiles of the ILM service set: every participant keeps its traffic on this machine
  (docs/deployments.md, "The default: loopback only"): Fast DDS's builtin transports are off, the
  only transport is UDPv4 restricted to 127.0.0.1 (see the participant for why not shared memory
  too), discovery goes to initial peers on loopback and never to multicast (Fast DDS's defaults
  would send discovery multicast out of every interface). The domain id is not here: each process
  takes it from its command line (option domain) so that every test runs on its own domain.

  The QoS of each topic is in topics.xml beside this file, shared by every deployment.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>ilm_udp_loopback</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
        <!-- Initial peers without a port reach participant ids 0..N-1 on this host; a deployment
             runs up to a dozen processes, so allow 32. -->
        <maxInitialPeersRange>32</maxInitialPeersRange>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="ilm_participant" is_default_profile="true">
      <rtps>
        <!-- UDP on 127.0.0.1 only. With the shared-memory transport beside it, Fast DDS 2.9 sends
             every user sample on both transports to a reader on this host (the UDP packet count
             and the SHM dump both carry each sample), which makes the pipeline slower
             (docs/deployments.md). An SHM-only profile is no faster than UDP alone, and no other
             DDS vendor could then read the topics. -->
        <userTransports>
          <transport_id>ilm_udp_loopback</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <metatrafficUnicastLocatorList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </metatrafficUnicastLocatorList>
          <initialPeersList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </initialPeersList>
          <discovery_config>
            <!-- A vanished process is noticed after 2 s, not at Fast DDS's default 20 s lease. -->
            <leaseDuration><sec>2</sec></leaseDuration>
            <leaseAnnouncement><sec>0</sec><nanosec>500000000</nanosec></leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>

  </profiles>
</dds>
