# The replay's reading of a recording and its comparison (plant_sim/replay): synthetic MCAP files
# written with adcs_mcap, good and damaged. The end-to-end replay (deploy/hil replay of a
# recorded run) is a rig test: rig.hil_record_replay.
adcs_add_gtest(adcs_replay_tests LABEL unit SOURCES replay_recording_test.cpp
  LIBS adcs_replay_recording adcs_mcap)
