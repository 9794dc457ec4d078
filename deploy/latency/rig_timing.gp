# Timing plots of one rig run from the monitor (rig_timing.py writes the data):
#   timing_age.png    P(sample age >= x) per topic (log-log)
#   timing_jitter.png P(|inter-arrival - period| >= x) per topic
#   timing_e2e.png    P(hop latency >= x) for the end-to-end hops and the loop's round trip
#   timing_loops.png  each process's wake-up latency p50/p99/max per ~1 s window over time
# gnuplot -e "datadir='report/data'" rig_timing.gp   (run in the report folder)
load datadir.'/lists.gp'
set terminal pngcairo size 1100,700 font ",10" noenhanced
set logscale xy
set format y "%g"
set grid
set key top right
set ylabel "fraction of samples >= x"
topics = "attitude body_rate torque_cmd wheel_tlm"
ok(f) = system("test -s ".f." && echo 1 || echo 0") eq "1"
# How many of the words of `list` have a data file datadir/<pre><word><post>.
found(list, pre, post) = sum [i=1:words(list)] (ok(datadir."/".pre.word(list, i).post) ? 1 : 0)
# A frame with a note instead of a plot of no points (which gnuplot refuses).
empty_frame = 'unset logscale; set xrange [0:1]; set yrange [0:1]; set label 1 note at graph 0.25, graph 0.5; plot -1 notitle; unset label 1; set autoscale; set logscale xy'
note = "none comparable: the writers' and the monitor's hosts have unrelated clocks (monitor/README.md)"
set output "timing_age.png"
set title "Sample age = receive time - source stamp"
set xlabel "age x [µs]"
if (found(topics, "", ".age.ccdf") > 0) {
  plot for [t in topics] (ok(datadir."/".t.".age.ccdf") ? datadir."/".t.".age.ccdf" : "/dev/null") u 1:2 w steps lw 2 t t
} else {
  eval empty_frame
}
set output "timing_jitter.png"
set title "Inter-arrival jitter = |inter-arrival - nominal period|"
set xlabel "jitter x [µs]"
plot for [t in topics] (ok(datadir."/".t.".jitter.ccdf") ? datadir."/".t.".jitter.ccdf" : "/dev/null") u 1:2 w steps lw 2 t t
set output "timing_e2e.png"
set title "End to end: sensor sample -> torque command -> wheels -> telemetry"
set xlabel "latency x [µs]"
hops = "sensor_to_command_made sensor_to_command_seen command_to_frame frame_to_telemetry command_to_telemetry sensor_to_telemetry"
rtt = datadir."/clocks.round_trip.ccdf"
if (found(hops, "e2e.", ".ccdf") + (ok(rtt) ? 1 : 0) > 0) {
  plot for [h in hops] (ok(datadir."/e2e.".h.".ccdf") ? datadir."/e2e.".h.".ccdf" : "/dev/null") u 1:2 w steps lw 2 t h, \
       (ok(rtt) ? rtt : "/dev/null") u 1:2 w steps lw 2 dt 2 t "loop round trip (plant's clock)"
} else {
  eval empty_frame
}
set output "timing_loops.png"
unset logscale x
set logscale y
set title "Loop wake-up latency per ~1 s window (adcs/loop_timing)"
set xlabel "time since the monitor started [s]"
set ylabel "wake-up latency [µs]"
if (words(processes) > 0) {
  plot for [p in processes] datadir."/loop_".p.".dat" u 1:3 w lp pt 7 t p." p99", \
       for [p in processes] datadir."/loop_".p.".dat" u 1:4 w lp pt 5 dt 2 t p." max"
} else {
  # Nothing to plot: an empty frame with the note (gnuplot refuses a plot of no points).
  unset logscale
  set xrange [0:1]
  set yrange [0:1]
  set label 1 "no loop-timing samples" at graph 0.4, graph 0.5
  plot -1 notitle
}
