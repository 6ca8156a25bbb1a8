<?xml version="1.0" encoding="UTF-8"?>
<!--
  QoS of every topic of the ILM service set, the same in every deployment: writers and readers
  state both sides (Fast DDS defaults differ between them); docs/topics-and-qos.md has the table
  and the reasons. Profile names are the topic names. A participant loads this file beside its own
  participant profile (loopback.xml, two_host.xml, two_host_discovery.xml: transports, discovery,
  addresses), see common/dds/include/ilm/dds/participant.hpp.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <!-- detections: best effort, keep last 5 -->
    <data_writer profile_name="detections">
      <qos><reliability><kind>BEST_EFFORT</kind></reliability><durability><kind>VOLATILE</kind></durability></qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>5</depth></historyQos></topic>
    </data_writer>
    <data_reader profile_name="detections">
      <qos><reliability><kind>BEST_EFFORT</kind></reliability><durability><kind>VOLATILE</kind></durability></qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>5</depth></historyQos></topic>
    </data_reader>

    <!-- camera_detections: best effort, keep last 5 (as detections: a camera frame of pixels,
         replaced by the next within 50 ms) -->
    <data_writer profile_name="camera_detections">
      <qos><reliability><kind>BEST_EFFORT</kind></reliability><durability><kind>VOLATILE</kind></durability></qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>5</depth></historyQos></topic>
    </data_writer>
    <data_reader profile_name="camera_detections">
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
         sides (hot swap between solvers, docs/services.md). Every solver publishes one estimate per
         frame (20 Hz); readers take only the strongest writer's samples, and when that writer
         misses its deadline (killed, stalled) the reader drops its ownership and takes the next
         writer's, without waiting for the participant lease to expire. The strength is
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
           could drop it and readers counted it lost. Readers keep only the newest. -->
      <topic><historyQos><kind>KEEP_LAST</kind><depth>10</depth></historyQos></topic>
      <!-- A late joiner or a restarted reader gets the last sample within 100 ms, not at Fast DDS's
           default 3 s heartbeat -->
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
      <!-- The writer keeps the last 100 (1 s at 100 Hz) so that a sample not yet acknowledged can
           be repaired after the next ones are written: with depth 1 a busy machine's reader could
           count one lost, and with depth 10 a fusion that comes back from a stall (it works off
           seconds of queued odometry in a burst) overwrote samples its readers had not yet
           acknowledged (docs/robustness.md). Readers keep only the newest; a late joiner gets up
           to 1 s of states, oldest first. -->
      <topic><historyQos><kind>KEEP_LAST</kind><depth>100</depth></historyQos></topic>
      <!-- A late joiner or a restarted reader gets the last sample within 100 ms, not at Fast DDS's
           default 3 s heartbeat -->
      <times><heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod></times>
    </data_writer>
    <data_reader profile_name="fused_state">
      <qos><reliability><kind>RELIABLE</kind></reliability><durability><kind>TRANSIENT_LOCAL</kind></durability></qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
    </data_reader>
    <!-- fused_state for a reader that wants only the newest state: the solvers' prior, the
         GameController's return packets, the live view. Best effort: a state lost is replaced by
         the next one 10 ms later, and a reliable reader in another process costs fusion an
         acknowledgement round per state (measured: docs/composition.md). Volatile: a best-effort
         reader gets no history in Fast DDS; the next state comes within 10 ms. -->
    <data_reader profile_name="fused_state_latest">
      <qos><reliability><kind>BEST_EFFORT</kind></reliability><durability><kind>VOLATILE</kind></durability></qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
    </data_reader>

    <!-- health: reliable, keep last 1 per process (keyed), transient local -->
    <data_writer profile_name="health">
      <qos><reliability><kind>RELIABLE</kind></reliability><durability><kind>TRANSIENT_LOCAL</kind></durability></qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <!-- A late joiner or a restarted reader gets the last sample within 100 ms, not at Fast DDS's
           default 3 s heartbeat -->
      <times><heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod></times>
    </data_writer>
    <data_reader profile_name="health">
      <qos><reliability><kind>RELIABLE</kind></reliability><durability><kind>TRANSIENT_LOCAL</kind></durability></qos>
      <!-- One instance per process: Fast DDS's default max_instances is 10, and a reader silently
           ignored the eleventh process and beyond (seen with the 13 processes of sim_team.yaml:
           the monitor never listed three of them). 64 processes per domain. -->
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>64</max_samples><max_instances>64</max_instances>
          <max_samples_per_instance>1</max_samples_per_instance><allocated_samples>16</allocated_samples>
        </resourceLimitsQos>
      </topic>
    </data_reader>

    <!-- sim/ground_truth: reliable, keep last 1 -->
    <data_writer profile_name="sim/ground_truth">
      <qos><reliability><kind>RELIABLE</kind></reliability><durability><kind>VOLATILE</kind></durability></qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <!-- A late joiner or a restarted reader gets the last sample within 100 ms, not at Fast DDS's
           default 3 s heartbeat -->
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
           default 3 s heartbeat -->
      <times><heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod></times>
    </data_writer>
    <data_reader profile_name="control">
      <qos><reliability><kind>RELIABLE</kind></reliability><durability><kind>TRANSIENT_LOCAL</kind></durability></qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
    </data_reader>

    <!-- game_state (ilm-gamecontroller): reliable, transient local, keep last 1 per robot (keyed).
         Written on every change of the game and once a second; a late joiner (fusion restarted,
         ilm-ctl status) gets the last state at once. 64 instances on the reader: one domain holds
         a whole team, and Fast DDS's default of 10 would silently leave out the eleventh robot. -->
    <data_writer profile_name="game_state">
      <qos><reliability><kind>RELIABLE</kind></reliability><durability><kind>TRANSIENT_LOCAL</kind></durability></qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <!-- A late joiner or a restarted reader gets the last sample within 100 ms, not at Fast DDS's
           default 3 s heartbeat -->
      <times><heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod></times>
    </data_writer>
    <data_reader profile_name="game_state">
      <qos><reliability><kind>RELIABLE</kind></reliability><durability><kind>TRANSIENT_LOCAL</kind></durability></qos>
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>64</max_samples><max_instances>64</max_instances>
          <max_samples_per_instance>1</max_samples_per_instance><allocated_samples>16</allocated_samples>
        </resourceLimitsQos>
      </topic>
    </data_reader>

    <!-- team/pose (team sharing, docs/team-and-security.md): each robot's fusion publishes its
         pose for its teammates and the bench at 10 Hz, in the DDS partition "team_<team>" (set on
         the Publisher and Subscriber in code: common/dds/include/ilm/dds/team.hpp), so two teams on
         one domain never match. Best effort and volatile: a lost sample is replaced 0.1 s later by
         a newer one, and an old pose is worth nothing to a late joiner. KEEP_LAST 1 per instance:
         the type is keyed by robot_id, so a reader holds the newest pose of every robot, never a
         backlog. Lifespan 0.5 s (five publication periods): a sample older than that is removed
         from the writer's and the reader's history, so a robot that vanished (killed, out of the
         network) drops out of its teammates' view within about half a second instead of at the 2 s
         participant lease; TeammatePoses also drops a teammate whose stamp is older than 0.5 s.
         Lifespan is measured from the source timestamp, so it assumes the robots' clocks agree to
         well under 0.5 s. -->
    <data_writer profile_name="team/pose">
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability><durability><kind>VOLATILE</kind></durability>
        <lifespan><duration><sec>0</sec><nanosec>500000000</nanosec></duration></lifespan>
      </qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
    </data_writer>
    <data_reader profile_name="team/pose">
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability><durability><kind>VOLATILE</kind></durability>
        <lifespan><duration><sec>0</sec><nanosec>500000000</nanosec></duration></lifespan>
      </qos>
      <!-- One instance per robot; Fast DDS's default max_instances (10) would silently ignore an
           eleventh robot of a bench reader. -->
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>64</max_samples><max_instances>64</max_instances>
          <max_samples_per_instance>1</max_samples_per_instance><allocated_samples>16</allocated_samples>
        </resourceLimitsQos>
      </topic>
    </data_reader>

    <!-- ROS 2 topics of ilm-ros-bridge (docs/ros.md), named ros/<the ROS topic without its
         namespace>: the QoS a ROS 2 node uses, so that its endpoints match ours. ROS's default
         profile (rclcpp::QoS(10), rmw_qos_profile_default: reliable, volatile, keep last 10) for
         state and commands, the sensor data profile (rmw_qos_profile_sensor_data: best effort,
         volatile, keep last 5) for measurements; no ownership or partition settings: SHARED and the
         default partition, as every ROS endpoint. A best-effort reader also matches a reliable
         writer, so a team's vision may publish either way. The bridge's reliable writers repeat
         their heartbeat every 100 ms as ours do. -->
    <data_writer profile_name="ros/ilm/pose">
      <qos><reliability><kind>RELIABLE</kind></reliability><durability><kind>VOLATILE</kind></durability></qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>10</depth></historyQos></topic>
      <times><heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod></times>
    </data_writer>
    <data_reader profile_name="ros/ilm/pose">
      <qos><reliability><kind>RELIABLE</kind></reliability><durability><kind>VOLATILE</kind></durability></qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>10</depth></historyQos></topic>
    </data_reader>
    <data_writer profile_name="ros/ilm/status">
      <qos><reliability><kind>RELIABLE</kind></reliability><durability><kind>VOLATILE</kind></durability></qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>10</depth></historyQos></topic>
      <times><heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod></times>
    </data_writer>
    <data_reader profile_name="ros/ilm/status">
      <qos><reliability><kind>RELIABLE</kind></reliability><durability><kind>VOLATILE</kind></durability></qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>10</depth></historyQos></topic>
    </data_reader>
    <data_writer profile_name="ros/initialpose">
      <qos><reliability><kind>RELIABLE</kind></reliability><durability><kind>VOLATILE</kind></durability></qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>10</depth></historyQos></topic>
      <times><heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod></times>
    </data_writer>
    <data_reader profile_name="ros/initialpose">
      <qos><reliability><kind>RELIABLE</kind></reliability><durability><kind>VOLATILE</kind></durability></qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>10</depth></historyQos></topic>
    </data_reader>
    <!-- tf2_ros broadcasters and listeners keep 100 (tf2_ros DynamicBroadcasterQoS, DynamicListenerQoS) -->
    <data_writer profile_name="ros/tf">
      <qos><reliability><kind>RELIABLE</kind></reliability><durability><kind>VOLATILE</kind></durability></qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>100</depth></historyQos></topic>
      <times><heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod></times>
    </data_writer>
    <data_reader profile_name="ros/tf">
      <qos><reliability><kind>RELIABLE</kind></reliability><durability><kind>VOLATILE</kind></durability></qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>100</depth></historyQos></topic>
    </data_reader>
    <data_writer profile_name="ros/vision/markings">
      <qos><reliability><kind>BEST_EFFORT</kind></reliability><durability><kind>VOLATILE</kind></durability></qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>5</depth></historyQos></topic>
    </data_writer>
    <data_reader profile_name="ros/vision/markings">
      <qos><reliability><kind>BEST_EFFORT</kind></reliability><durability><kind>VOLATILE</kind></durability></qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>5</depth></historyQos></topic>
    </data_reader>
    <data_writer profile_name="ros/vision/goalposts">
      <qos><reliability><kind>BEST_EFFORT</kind></reliability><durability><kind>VOLATILE</kind></durability></qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>5</depth></historyQos></topic>
    </data_writer>
    <data_reader profile_name="ros/vision/goalposts">
      <qos><reliability><kind>BEST_EFFORT</kind></reliability><durability><kind>VOLATILE</kind></durability></qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>5</depth></historyQos></topic>
    </data_reader>
    <data_writer profile_name="ros/odom">
      <qos><reliability><kind>BEST_EFFORT</kind></reliability><durability><kind>VOLATILE</kind></durability></qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>5</depth></historyQos></topic>
    </data_writer>
    <data_reader profile_name="ros/odom">
      <qos><reliability><kind>BEST_EFFORT</kind></reliability><durability><kind>VOLATILE</kind></durability></qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>5</depth></historyQos></topic>
    </data_reader>
  </profiles>
</dds>
