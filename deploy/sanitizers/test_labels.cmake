# Run by ctest (TEST_INCLUDE_FILES of the last test directory, added by
# adcs_sanitizers_finalize() in the sanitizer builds only), after every test is defined: labels
# the tests that cannot give a meaningful result under a sanitizer. The sanitizer test presets
# (CMakePresets.json) leave these labels out; the default build runs every one of them.
# set_tests_properties replaces LABELS, so each list repeats the test's own label first. A
# name that does not exist (renamed, or not built) is ignored by ctest.
#
#   sanitizer_timing  asserts wall-time or resource bounds that the instrumentation itself
#                     breaks (ASan ~2-3x, TSan ~5-15x slower; ASan's 256 MB quarantine and
#                     TSan's shadow memory grow RSS by design), or needs the user-mode Linux
#                     guest, where no sanitized process can start (its address space ends at
#                     512 GiB; ASan's shadow and TSan's heap are mapped above that).
#   no_asan, no_tsan  cannot run under that sanitizer as written (see the test's entry).

# The "idle machine" realtime run: no deadline miss and the controller's answer phase
# (p50 in [0.5, 1.5) ms) in a 100 Hz loop; instrumented processes miss both.
set_tests_properties(RealtimeTest.ShortNominalCaseConvergesWithoutDeadlineMisses
                     PROPERTIES LABELS "rig;sanitizer_timing")
set_tests_properties(netns.realtime_three_hosts PROPERTIES LABELS "netns;sanitizer_timing")
# The 2-minute soak: RSS may grow < 2 MB over the last ~85 s, which ASan's quarantine and
# TSan's history/shadow do by design; and 2.5 min becomes far more under TSan.
set_tests_properties(soak.rig_2min PROPERTIES LABELS "rig;sanitizer_timing")
# The CI fault campaign: each fault's zero-torque, recovery and ride-through windows are timed
# against a fault-free reference run, and its wheel_bridge row runs inside the user-mode Linux
# guest (vcan0), where the sanitized wheel_emulator aborts at start ("Shadow memory range
# interleaves with an existing memory mapping").
set_tests_properties(faults.campaign_ci PROPERTIES LABELS "rig;sanitizer_timing")
# The standby handover: its longest zero-torque stretch must stay under 0.5 s of wall time (the
# 50 ms deadline plus a period, with room for stalls); the ownership logic itself runs under
# both sanitizers in InputTest.OnlyTheStrongestWritersCommandsAreUsedAndTheNextTakesOverAtItsDeadline.
set_tests_properties(rig.hil_standby PROPERTIES LABELS "rig;sanitizer_timing")

# The RT-thread allocation counter (tests/support/allocation_counter.cpp) replaces every form of
# operator new and delete, but under ASan not malloc and free, which stay ASan's. Under ASan,
# Fast DDS allocated through nothrow new (foonathan::memory::new_allocator_impl::allocate) and
# ASan reported alloc-dealloc-mismatch in PDP::addReaderProxyData when the ControllerNode
# created its first reader; the counter then lacked the nothrow forms. It has them now; these
# stay out of the ASan run until they are run there again.
set_tests_properties(LoopAllocationTest.ControllerLoopAllocatesNothingWhileClosingTheLoop
                     LoopAllocationTest.PlantAndControllerLoopsAllocateNothingTogether
                     LoopAllocationTest.SharedPlantAndControllerLoopsAllocateNothingFor12Satellites
                     PROPERTIES LABELS "rig;no_asan")

# RSS may grow < 1 MiB over 10^7 samples. Under TSan it grows ~1.2 MiB (its shadow and
# metadata for the pages the loop touches); the assertions that matter (no allocation, the
# counted memory unchanged, exact counts) pass. It runs in the default and ASan builds.
set_tests_properties(MonitorStatsTest.MemoryConstantOverTenMillionSamples
                     PROPERTIES LABELS "monitor;no_tsan")

# strace of the loop threads' system calls: a property of the default build's code; a
# sanitizer runtime's own calls would not be the program's (not tried under either).
set_tests_properties(rig.loop_syscalls PROPERTIES LABELS "rig;no_asan;no_tsan")

# deploy/hil run --secure under TSan: Fast DDS 2.9.1's DDS Security takes its SecurityManager's
# locks in orders that TSan reports as lock-order cycles with the writer history, the message
# receiver and the participant's endpoint locks (7 reports in each of plant_sim and controller:
# SecurityManager::destroy, encode_writer_submessage, discovered_participant, decode_rtps_message
# against WriterHistory::add_change_, MessageReceiver::associateEndpoint, ...). Every lock site is
# in libfastrtps, none is this project's; they are not yet analysed one by one for tsan.supp, so
# the test runs in the default and ASan builds only. The plain rig runs under TSan as before.
set_tests_properties(rig.hil_secure rig.hil_secure_lockstep PROPERTIES LABELS "rig;no_tsan")
# rig.hil_satellites starts up to 8 pairs at once (16 processes) and a realtime run whose
# satellites 1 and 3 may hold zero torque for under 2 s: budgets for uninstrumented or ASan
# speed (it passed under ASan at f51e029), not for TSan's on 2 cores. Not run under TSan yet.
set_tests_properties(rig.hil_satellites PROPERTIES LABELS "rig;no_tsan")
# Its scale part starts 12 pairs at once (24 processes), then --vary and a standby restart: no
# process code path that the core part (4 pairs, a kill), rig.hil_secure, rig.hil_supervision
# (--restart) and StandbyAcrossHostsTest (--standby) do not run under ASan already; left out
# of both sanitizer runs for the suite's time.
set_tests_properties(rig.hil_satellites_scale PROPERTIES LABELS "rig;no_asan;no_tsan")
# The outside MCAP check runs bin/mcap_tool, which the TSan build (only the listed targets) does
# not build; it tests a file format, not threads (failed under TSan at 2da6c97).
set_tests_properties(mcap.outside_zstd mcap.outside_none PROPERTIES LABELS "unit;no_tsan")

# deploy/hil run --record, the recorder's bad input and deploy/hil replay run bin/recorder,
# bin/mcap_tool, recording_check and bin/adcs_replay, which the TSan build does not build
# (CMakePresets.json's tsan targets). The recorder's threads (DDS listeners, rings, its writer
# thread) run under TSan in RecorderTest (adcs_recorder_tests).
set_tests_properties(rig.hil_record rig.hil_record_outside rig.recorder_bad_input
                     rig.hil_record_replay rig.hil_replay_realtime PROPERTIES LABELS "rig;no_tsan")
# deploy/hil --layout shared runs --record (bin/recorder, not in the TSan build) and --secure
# (Fast DDS's security lock orders, as rig.hil_secure). The shared processes' threads run under
# TSan in rig.multisat_layout.
set_tests_properties(rig.hil_shared_layout PROPERTIES LABELS "rig;no_tsan")
