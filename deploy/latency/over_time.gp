# Wake-up latency over the run, SCHED_FIFO rows of the first transport, one panel per load:
# every cyclictest cycle (dots) and ours (every cycle, or the controller's 1 s windows
# p50/p99/max from the monitor's loop-timing log).
load datadir.'/campaign.gp'
set terminal pngcairo size 1400,900 font ",10" noenhanced
set logscale y
set grid
set xlabel "time since the row started (monitor and cyclictest start together) [s]"
set ylabel "wake-up latency [µs]"
set key top right
tr = word(transports, 1)
f(rate, load, kind) = sprintf("%s/%shz-%s-%s-fifo.%s.time", datadir, rate, tr[6:], load, kind)
do for [rate in rates] {
  set output sprintf("over_time_%shz.png", rate)
  set multiplot layout words(loads), 1 title sprintf("Wake-up latency over time at %s Hz, SCHED_FIFO, %s", rate, tr[6:])
  do for [load in loads] {
    set title load
    if (ours_kind eq "cycles") {
      plot f(rate, load, "ct") u 1:2 w d lc rgb "#888888" t "cyclictest, every cycle", \
           f(rate, load, "ours") u 1:2 w p pt 7 ps 0.3 lc rgb "#d62728" t ours_label.", every cycle"
    } else {
      plot f(rate, load, "ct") u 1:2 w d lc rgb "#888888" t "cyclictest, every cycle", \
           f(rate, load, "ours") u 1:4 w lp pt 7 lc rgb "#d62728" t ours_label." max per 1 s", \
           f(rate, load, "ours") u 1:3 w lp pt 5 lc rgb "#1f77b4" t ours_label." p99 per 1 s", \
           f(rate, load, "ours") u 1:2 w lp pt 9 lc rgb "#2ca02c" t ours_label." p50 per 1 s"
    }
  }
  unset multiplot
}
