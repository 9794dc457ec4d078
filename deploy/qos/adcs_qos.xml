<?xml version="1.0" encoding="UTF-8" ?>
<!--
  adcs-hil QoS: the single place where QoS lives (see deploy/RIG.md, "QoS").
  Processes load this file by default (command-line option "qos", or the ADCS_QOS_PROFILE environment
  variable) and pick a participant profile by name (command-line option "transport").

  Participant profiles (transport):
    adcs_udp_loopback  UDPv4 on 127.0.0.1 only, unicast discovery to localhost (the default:
                       the bare ping-pong measured equal to SHM for our ~100-byte samples on
                       the 2-core VM and the rig's lockstep loop within a few per cent; see
                       deploy/RIG.md. Kept as default so every helper process interoperates).
    adcs_shm           shared memory only (one host).
    adcs_udp           UDPv4 on every interface, multicast discovery (across hosts).

  Endpoint profiles: every periodic topic has a deadline; the writer offers less than the
  reader requests (offered <= requested, or the endpoints do not match). Chosen from
  measurement on the 2-core VM (deploy/RIG.md): with parallel builds running, the plant loop
  saw wake-up stalls up to 18 ms and cyclictest shows 12-29 ms maxima; a 25 ms writer deadline
  at 100 Hz reported misses, so the writer offers 40 ms (4 periods at 100 Hz) and the reader
  requests 50 ms (5 periods at 100 Hz, 50 at 1 kHz): above the stalls, so an idle machine sees
  no misses, and still short next to the attitude dynamics (seconds). Fast DDS 2.9 also
  reports spurious misses when the deadline is close to the period: another reason for margin.
  Supported control rates: 50 Hz to 1 kHz (a writer below 25 Hz would miss 40 ms).
  Real-time streams: KEEP_LAST 1, best effort (the newest sample is the only one that
  matters). Lockstep: reliable and TRANSIENT_LOCAL (every step must arrive, to a late reader
  too). Liveliness: AUTOMATIC with a lease.
  Ownership of the real-time streams: EXCLUSIVE (one owner per command and sensor stream,
  issue #14). Each reader of an instance uses the samples of one writer, the strongest alive
  one (equal strengths: the smaller GUID); Fast DDS 2.9.1 drops the others' samples in the
  reader's history. The owner loses the instance when it misses the reader's deadline or goes
  away, and the next strongest takes it then; a stronger writer takes it back with its first
  sample. The rig's writers offer strength 10, the standby controller 5 (controller --standby).
  Exclusive ownership is arbitration, not protection: a stranger may offer any strength (DDS
  Security keeps strangers out: deploy/security/). Lockstep topics stay SHARED: the plant waits
  for the answer to each step, which a handover would lose (a standby is realtime only).
  The UDP transports send non-blocking: a loop thread writes its sample itself (synchronous
  publish), and Fast DDS 2.9's per-send socket timeout for best-effort writers is out of range
  (setsockopt SO_SNDTIMEO fails with EDOM), which left the send blocking with no timeout. A
  full socket buffer now drops the datagram (best effort: a lost sample; reliable: resent)
  instead of stalling the loop (tests/rig/loop_syscalls_test.sh).
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>adcs_udp_lo</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList><address>127.0.0.1</address></interfaceWhiteList>
        <non_blocking_send>true</non_blocking_send>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>adcs_udp_any</transport_id>
        <type>UDPv4</type>
        <non_blocking_send>true</non_blocking_send>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>adcs_shm_t</transport_id>
        <type>SHM</type>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="adcs_udp_loopback">
      <rtps>
        <userTransports><transport_id>adcs_udp_lo</transport_id></userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <initialPeersList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </initialPeersList>
        </builtin>
      </rtps>
    </participant>

    <participant profile_name="adcs_shm">
      <rtps>
        <userTransports><transport_id>adcs_shm_t</transport_id></userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>

    <participant profile_name="adcs_udp">
      <rtps>
        <userTransports><transport_id>adcs_udp_any</transport_id></userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>

    <!-- attitude, body rate, wheel telemetry (realtime clock): offers 40 ms -->
    <data_writer profile_name="rt_sensor_writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <!-- Instances: up to 256, as the readers'. A writer of one satellite has one; a writer of
             several (plant_sim and controller with --satellites M) one per satellite, and Fast DDS's
             default of 10 refuses the write of an 11th instance. -->
        <resourceLimitsQos>
          <max_instances>256</max_instances>
          <max_samples_per_instance>1</max_samples_per_instance>
          <max_samples>256</max_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <ownership><kind>EXCLUSIVE</kind></ownership>
        <ownershipStrength><value>10</value></ownershipStrength>
        <deadline><period><sec>0</sec><nanosec>40000000</nanosec></period></deadline>
          <liveliness>
            <kind>AUTOMATIC</kind>
            <lease_duration><sec>1</sec><nanosec>0</nanosec></lease_duration>
            <announcement_period><sec>0</sec><nanosec>250000000</nanosec></announcement_period>
          </liveliness>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
    <!-- attitude, body rate, wheel telemetry (realtime clock): requests 50 ms; a miss = safe mode -->
    <data_reader profile_name="rt_sensor_reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <!-- Instances: one per satellite (and per process on loop timing), up to 256 (max_samples
             = 256 x depth, as Fast DDS requires). Its default keeps 10 instances and drops every
             sample of an 11th: with more than 10 satellites on a domain some pairs never met. -->
        <resourceLimitsQos>
          <max_instances>256</max_instances>
          <max_samples_per_instance>1</max_samples_per_instance>
          <max_samples>256</max_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <ownership><kind>EXCLUSIVE</kind></ownership>
        <deadline><period><sec>0</sec><nanosec>50000000</nanosec></period></deadline>
          <liveliness>
            <kind>AUTOMATIC</kind>
            <lease_duration><sec>1</sec><nanosec>0</nanosec></lease_duration>
          </liveliness>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>
    <!-- wheel torque command (realtime clock): offers 40 ms -->
    <data_writer profile_name="rt_command_writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <!-- Instances: up to 256, as the readers'. A writer of one satellite has one; a writer of
             several (plant_sim and controller with --satellites M) one per satellite, and Fast DDS's
             default of 10 refuses the write of an 11th instance. -->
        <resourceLimitsQos>
          <max_instances>256</max_instances>
          <max_samples_per_instance>1</max_samples_per_instance>
          <max_samples>256</max_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <ownership><kind>EXCLUSIVE</kind></ownership>
        <ownershipStrength><value>10</value></ownershipStrength>
        <deadline><period><sec>0</sec><nanosec>40000000</nanosec></period></deadline>
          <liveliness>
            <kind>AUTOMATIC</kind>
            <lease_duration><sec>1</sec><nanosec>0</nanosec></lease_duration>
            <announcement_period><sec>0</sec><nanosec>250000000</nanosec></announcement_period>
          </liveliness>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
    <!-- wheel torque command (realtime clock): requests 50 ms; a miss = safe mode -->
    <data_reader profile_name="rt_command_reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <!-- Instances: one per satellite (and per process on loop timing), up to 256 (max_samples
             = 256 x depth, as Fast DDS requires). Its default keeps 10 instances and drops every
             sample of an 11th: with more than 10 satellites on a domain some pairs never met. -->
        <resourceLimitsQos>
          <max_instances>256</max_instances>
          <max_samples_per_instance>1</max_samples_per_instance>
          <max_samples>256</max_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <ownership><kind>EXCLUSIVE</kind></ownership>
        <deadline><period><sec>0</sec><nanosec>50000000</nanosec></period></deadline>
          <liveliness>
            <kind>AUTOMATIC</kind>
            <lease_duration><sec>1</sec><nanosec>0</nanosec></lease_duration>
          </liveliness>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>
    <!-- every lockstep topic: reliable; the deadline is a watchdog. The loop waits for each
         step, so a lost datagram costs a heartbeat period before it is sent again: 5 ms
         (Fast DDS's default is 3 s), and a NACK is answered at once. TRANSIENT_LOCAL with
         KEEP_LAST 1: a reader that matches late still gets the step it waits for (VOLATILE
         lost the first command of 3 in 8 runs with loss during discovery, deploy/rigs) -->
    <data_writer profile_name="lockstep_writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <!-- Instances: up to 256, as rt_sensor_writer (--satellites M writes M). -->
        <resourceLimitsQos>
          <max_instances>256</max_instances>
          <max_samples_per_instance>1</max_samples_per_instance>
          <max_samples>256</max_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <deadline><period><sec>1</sec><nanosec>0</nanosec></period></deadline>
          <liveliness>
            <kind>AUTOMATIC</kind>
            <lease_duration><sec>1</sec><nanosec>0</nanosec></lease_duration>
            <announcement_period><sec>0</sec><nanosec>250000000</nanosec></announcement_period>
          </liveliness>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
      </qos>
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>5000000</nanosec></heartbeatPeriod>
        <nackResponseDelay><sec>0</sec><nanosec>0</nanosec></nackResponseDelay>
      </times>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
    <!-- every lockstep topic: reliable; requests 2 s; answers a heartbeat at once -->
    <data_reader profile_name="lockstep_reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <!-- Instances: one per satellite (and per process on loop timing), up to 256 (max_samples
             = 256 x depth, as Fast DDS requires). Its default keeps 10 instances and drops every
             sample of an 11th: with more than 10 satellites on a domain some pairs never met. -->
        <resourceLimitsQos>
          <max_instances>256</max_instances>
          <max_samples_per_instance>1</max_samples_per_instance>
          <max_samples>256</max_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <deadline><period><sec>2</sec><nanosec>0</nanosec></period></deadline>
          <liveliness>
            <kind>AUTOMATIC</kind>
            <lease_duration><sec>1</sec><nanosec>0</nanosec></lease_duration>
          </liveliness>
      </qos>
      <times>
        <heartbeatResponseDelay><sec>0</sec><nanosec>0</nanosec></heartbeatResponseDelay>
      </times>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>
    <!-- loop timing, about 1 Hz: offers 2 s -->
    <data_writer profile_name="timing_writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><sec>2</sec><nanosec>0</nanosec></period></deadline>
          <liveliness>
            <kind>AUTOMATIC</kind>
            <lease_duration><sec>3</sec><nanosec>0</nanosec></lease_duration>
            <announcement_period><sec>0</sec><nanosec>750000000</nanosec></announcement_period>
          </liveliness>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
    <!-- loop timing: requests 4 s -->
    <data_reader profile_name="timing_reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <!-- Instances: one per satellite (and per process on loop timing), up to 256 (max_samples
             = 256 x depth, as Fast DDS requires). Its default keeps 10 instances and drops every
             sample of an 11th: with more than 10 satellites on a domain some pairs never met. -->
        <resourceLimitsQos>
          <max_instances>256</max_instances>
          <max_samples_per_instance>1</max_samples_per_instance>
          <max_samples>256</max_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><sec>4</sec><nanosec>0</nanosec></period></deadline>
          <liveliness>
            <kind>AUTOMATIC</kind>
            <lease_duration><sec>3</sec><nanosec>0</nanosec></lease_duration>
          </liveliness>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>
  </profiles>
</dds>
