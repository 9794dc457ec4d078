# The CI fault campaign (issue #11 §3; deploy/faults/README.md): deploy/hil campaign
# deploy/faults/ci.yaml, a subset of the full campaign (deploy/faults/standard.yaml; its first 10
# rows took 3.4 min in a fresh-clone run of deploy/test.sh on the 2-core VM): the reference run, a
# controller killed without and with --restart, plant_sim killed and its restart refused, NaN
# attitude, the monitor stopped for 2 s, the controller stopped for 2 s, NaN rate, and the wheel
# bridge killed and restarted inside user-mode Linux, and the flight computer's link down for
# 200 ms across namespaced hosts (deploy/faults/rig.yaml: root, as CI runs). It passes when every fault met its bounds (campaign.md and campaign.xml,
# JUnit, in the build tree's tests/faults/campaigns/).
#
# RUN_SERIAL: the campaign compares each fault's run with its own fault-free reference run (the
# monitor must not disturb the loop; the ride-through windows allow no zero-torque episode), so
# every run of it must see the same machine. Other rig tests beside it would load some of its
# runs and not others, and their stalls of > 50 ms give zero-torque episodes no fault caused.
# RESOURCE_LOCK vcan0: on a host with vcan, deploy/vcan/with-vcan.sh runs the guest rows on the
# host's vcan0, which the vcan tests take down and up. DDS domains 180-199 (the rig tests use
# 100-128, the soak 171-172).
if(NOT ADCS_BUILD_RIG)
  return()
endif()
add_test(NAME faults.campaign_ci
         COMMAND ${PROJECT_SOURCE_DIR}/deploy/hil campaign ${PROJECT_SOURCE_DIR}/deploy/faults/ci.yaml
                 --build-dir ${PROJECT_BINARY_DIR}/bin --out ${CMAKE_CURRENT_BINARY_DIR}/campaigns)
set_tests_properties(faults.campaign_ci PROPERTIES LABELS rig TIMEOUT 600 RUN_SERIAL TRUE
                     RESOURCE_LOCK vcan0)
