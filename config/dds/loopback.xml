<?xml version="1.0" encoding="UTF-8"?>
<!--
  Default DDS profiles of the ILM service set: every participant keeps its traffic on this machine
  (../shared/DESIGN.md, "Network rule"): Fast DDS's builtin transports are off, the only transport
  is UDPv4 restricted to 127.0.0.1 (see the participant for why not shared memory too), discovery
  goes to initial peers on loopback and never to multicast. The domain id is not here: each process takes it from its command line
  (-domain) so that every test runs on its own domain.

  QoS per topic follows the topic table of DESIGN.md; writers and readers state both sides (Fast DDS
  defaults differ between them). Profile names are the topic names.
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
             every user sample on both transports to a reader on this host (measured: the UDP
             packet count and the SHM dump both carry each sample), which made the pipeline's
             end-to-end latency 25-30 % worse here (tools/bench_pipeline.sh: p50 1.66-1.76 ms with
             both, 1.26-1.35 ms with UDP alone, other work on the machine). An SHM-only profile is
             as fast but no other DDS vendor could then read the topics. -->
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
            <!-- A vanished process is noticed after 2 s instead of Fast DDS's 20 s (NETWORK.md). -->
            <leaseDuration><sec>2</sec></leaseDuration>
            <leaseAnnouncement><sec>0</sec><nanosec>500000000</nanosec></leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>

    <!-- detections: best effort, keep last 5 -->
    <data_writer profile_name="detections">
      <qos><reliability><kind>BEST_EFFORT</kind></reliability><durability><kind>VOLATILE</kind></durability></qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>5</depth></historyQos></topic>
    </data_writer>
    <data_reader profile_name="detections">
      <qos><reliability><kind>BEST_EFFORT</kind></reliability><durability><kind>VOLATILE</kind></durability></qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>5</depth></historyQos></topic>
    </data_reader>

    <!-- odometry: best effort, keep last 10 -->
    <data_writer profile_name="odometry">
      <qos><reliability><kind>BEST_EFFORT</kind></reliability><durability><kind>VOLATILE</kind></durability></qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>10</depth></historyQos></topic>
    </data_writer>
    <data_reader profile_name="odometry">
      <qos><reliability><kind>BEST_EFFORT</kind></reliability><durability><kind>VOLATILE</kind></durability></qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>10</depth></historyQos></topic>
    </data_reader>

    <!-- landmarks: best effort, keep last 1 (a solver wants the newest frame, never a backlog) -->
    <data_writer profile_name="landmarks">
      <qos><reliability><kind>BEST_EFFORT</kind></reliability><durability><kind>VOLATILE</kind></durability></qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
    </data_writer>
    <data_reader profile_name="landmarks">
      <qos><reliability><kind>BEST_EFFORT</kind></reliability><durability><kind>VOLATILE</kind></durability></qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
    </data_reader>

    <!-- pose_estimate: reliable, keep last 1, EXCLUSIVE ownership with a 200 ms deadline on both
         sides (hot swap between solvers, issue 4). Every solver publishes one estimate per frame
         (20 Hz); readers take only the strongest writer's samples, and when that writer misses its
         deadline (killed, stalled) the reader drops its ownership and takes the next writer's:
         DESIGN.md measured 0.2 s this way, against 20 s with liveliness alone. The strength is
         each solver's own (option strength, changed at run time by a CONTROL_SWAP_SOLVER command);
         0 here is the strength of any other writer of this profile (tests). Ownership kind must be
         the same on writer and reader or they do not match: every pose_estimate endpoint takes
         this profile. -->
    <data_writer profile_name="pose_estimate">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability><durability><kind>VOLATILE</kind></durability>
        <ownership><kind>EXCLUSIVE</kind></ownership>
        <ownershipStrength><value>0</value></ownershipStrength>
        <deadline><period><sec>0</sec><nanosec>200000000</nanosec></period></deadline>
      </qos>
      <!-- The writer keeps the last 10 (0.5 s at 20 Hz), so that a sample the reader has not yet
           acknowledged can still be repaired when the next one is written; with depth 1 the writer
           dropped it and readers counted it lost (seen once in a clean-clone test run). Readers keep
           only the newest. -->
      <topic><historyQos><kind>KEEP_LAST</kind><depth>10</depth></historyQos></topic>
      <!-- A late joiner or a restarted reader gets the last sample within 100 ms, not at Fast DDS's
           default 3 s heartbeat (NETWORK.md) -->
      <times><heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod></times>
    </data_writer>
    <data_reader profile_name="pose_estimate">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability><durability><kind>VOLATILE</kind></durability>
        <ownership><kind>EXCLUSIVE</kind></ownership>
        <deadline><period><sec>0</sec><nanosec>200000000</nanosec></period></deadline>
      </qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
    </data_reader>

    <!-- fused_state: reliable, keep last 1, transient local (a late joiner gets the last state) -->
    <data_writer profile_name="fused_state">
      <qos><reliability><kind>RELIABLE</kind></reliability><durability><kind>TRANSIENT_LOCAL</kind></durability></qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <!-- A late joiner or a restarted reader gets the last sample within 100 ms, not at Fast DDS's
           default 3 s heartbeat (NETWORK.md) -->
      <times><heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod></times>
    </data_writer>
    <data_reader profile_name="fused_state">
      <qos><reliability><kind>RELIABLE</kind></reliability><durability><kind>TRANSIENT_LOCAL</kind></durability></qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
    </data_reader>

    <!-- health: reliable, keep last 1 per process (keyed), transient local -->
    <data_writer profile_name="health">
      <qos><reliability><kind>RELIABLE</kind></reliability><durability><kind>TRANSIENT_LOCAL</kind></durability></qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <!-- A late joiner or a restarted reader gets the last sample within 100 ms, not at Fast DDS's
           default 3 s heartbeat (NETWORK.md) -->
      <times><heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod></times>
    </data_writer>
    <data_reader profile_name="health">
      <qos><reliability><kind>RELIABLE</kind></reliability><durability><kind>TRANSIENT_LOCAL</kind></durability></qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
    </data_reader>

    <!-- sim/ground_truth: reliable, keep last 1 -->
    <data_writer profile_name="sim/ground_truth">
      <qos><reliability><kind>RELIABLE</kind></reliability><durability><kind>VOLATILE</kind></durability></qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <!-- A late joiner or a restarted reader gets the last sample within 100 ms, not at Fast DDS's
           default 3 s heartbeat (NETWORK.md) -->
      <times><heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod></times>
    </data_writer>
    <data_reader profile_name="sim/ground_truth">
      <qos><reliability><kind>RELIABLE</kind></reliability><durability><kind>VOLATILE</kind></durability></qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
    </data_reader>

    <!-- control: reliable, transient local -->
    <data_writer profile_name="control">
      <qos><reliability><kind>RELIABLE</kind></reliability><durability><kind>TRANSIENT_LOCAL</kind></durability></qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <!-- A late joiner or a restarted reader gets the last sample within 100 ms, not at Fast DDS's
           default 3 s heartbeat (NETWORK.md) -->
      <times><heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod></times>
    </data_writer>
    <data_reader profile_name="control">
      <qos><reliability><kind>RELIABLE</kind></reliability><durability><kind>TRANSIENT_LOCAL</kind></durability></qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
    </data_reader>
  </profiles>
</dds>
