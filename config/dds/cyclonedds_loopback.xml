<?xml version="1.0" encoding="UTF-8"?>
<!--
  Eclipse Cyclone DDS on this machine only, for ilm-cyclone-echo (another vendor reading the service
  set's topics; docs/topics-and-qos.md): UDP on 127.0.0.1, no multicast, discovery by
  unicast to the loopback ports of participant indices 0..31, the same ports Fast DDS's initial
  peers (config/dds/loopback.xml, maxInitialPeersRange 32) reach, since both follow the RTPS port
  formula. The domain id is not here: the tool takes it from its command line.
-->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <General>
      <Interfaces><NetworkInterface address="127.0.0.1"/></Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>31</MaxAutoParticipantIndex>
      <Peers><Peer address="127.0.0.1"/></Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
