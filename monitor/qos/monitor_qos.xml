<?xml version="1.0" encoding="UTF-8" ?>
<!--
  The monitor's own reader QoS (loaded after deploy/qos/adcs_qos.xml, whose participant profiles
  it uses). The monitor must never slow the rig down:
   - BEST_EFFORT readers: a reliable writer never waits for the monitor's acknowledgements
     (a best-effort reader matches both best-effort and reliable writers);
   - KEEP_LAST 32: the listener takes every sample as it arrives; the depth only absorbs a
     listener that was briefly descheduled, so a lost sample is the rig's, not the monitor's;
   - requested deadlines equal to the rig readers' (offered <= requested, or no match):
     realtime 50 ms (writers offer 25 ms), lockstep 2 s (writers offer 1 s), loop timing 4 s
     (writers offer 2 s). A miss is reported by on_requested_deadline_missed and counted;
   - liveliness AUTOMATIC with a 3 s lease (writers offer 1 s or 3 s).
   - realtime: EXCLUSIVE ownership, as the rig's readers (the kinds must match): the monitor
     sees each stream's owner, the writer the rig uses.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <data_reader profile_name="monitor_realtime_reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>32</depth></historyQos>
        <!-- Instances: one per satellite (and per process on loop timing), up to 256 (max_samples
             = 256 x depth, as Fast DDS requires). Its default keeps 10 instances and drops every
             sample of an 11th: with more than 10 satellites on a domain some pairs never met. -->
        <resourceLimitsQos>
          <max_instances>256</max_instances>
          <max_samples_per_instance>32</max_samples_per_instance>
          <max_samples>8192</max_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <ownership><kind>EXCLUSIVE</kind></ownership>
        <deadline><period><sec>0</sec><nanosec>50000000</nanosec></period></deadline>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration><sec>3</sec><nanosec>0</nanosec></lease_duration>
        </liveliness>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>
    <data_reader profile_name="monitor_lockstep_reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>32</depth></historyQos>
        <!-- Instances: one per satellite (and per process on loop timing), up to 256 (max_samples
             = 256 x depth, as Fast DDS requires). Its default keeps 10 instances and drops every
             sample of an 11th: with more than 10 satellites on a domain some pairs never met. -->
        <resourceLimitsQos>
          <max_instances>256</max_instances>
          <max_samples_per_instance>32</max_samples_per_instance>
          <max_samples>8192</max_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><sec>2</sec><nanosec>0</nanosec></period></deadline>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration><sec>3</sec><nanosec>0</nanosec></lease_duration>
        </liveliness>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>
    <data_reader profile_name="monitor_timing_reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>32</depth></historyQos>
        <!-- Instances: one per satellite (and per process on loop timing), up to 256 (max_samples
             = 256 x depth, as Fast DDS requires). Its default keeps 10 instances and drops every
             sample of an 11th: with more than 10 satellites on a domain some pairs never met. -->
        <resourceLimitsQos>
          <max_instances>256</max_instances>
          <max_samples_per_instance>32</max_samples_per_instance>
          <max_samples>8192</max_samples>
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
    <!-- The recorder (monitor/recorder): as the monitor's readers (best effort, keep last 32, 256 instances), but no deadline and no liveliness requested (infinite: matches any offer), since it only stores. Realtime streams: EXCLUSIVE, as the rig's. -->
    <data_reader profile_name="recorder_realtime_reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>32</depth></historyQos>
        <resourceLimitsQos>
          <max_instances>256</max_instances>
          <max_samples_per_instance>32</max_samples_per_instance>
          <max_samples>8192</max_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <ownership><kind>EXCLUSIVE</kind></ownership>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>
    <!-- The recorder in lockstep: SHARED, as the lockstep writers. -->
    <data_reader profile_name="recorder_lockstep_reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>32</depth></historyQos>
        <resourceLimitsQos>
          <max_instances>256</max_instances>
          <max_samples_per_instance>32</max_samples_per_instance>
          <max_samples>8192</max_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>
    <!-- The recorder on adcs/loop_timing (SHARED). -->
    <data_reader profile_name="recorder_timing_reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>32</depth></historyQos>
        <resourceLimitsQos>
          <max_instances>256</max_instances>
          <max_samples_per_instance>32</max_samples_per_instance>
          <max_samples>8192</max_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>
  </profiles>
</dds>
