# Wake-up latency distribution per rate: P(latency >= x) on log-log axes, one panel per
# load x scheduling, cyclictest (lines) next to ours (lines for per-cycle data, points for the
# controller's p50/p99/p99.9/max). Run by campaign.sh: gnuplot -e "datadir='...'" cdf.gp
load datadir.'/campaign.gp'
set terminal pngcairo size 1400,1000 font ",10" noenhanced
set logscale xy
set format y "%g"
set grid
set xlabel "wake-up latency x [µs]"
set ylabel "fraction of cycles with latency >= x"
set key top right
f(rate, tr, load, sched, kind) = sprintf("%s/%shz-%s-%s-%s.%s.cdf", datadir, rate, tr[6:], load, sched, kind)
do for [rate in rates] {
  set output sprintf("cdf_%shz.png", rate)
  set multiplot layout words(loads), words(scheds) title sprintf("Wake-up latency at %s Hz: %s vs cyclictest (same period, priority, time)", rate, ours_label)
  do for [load in loads] {
    do for [sched in scheds] {
      set title sprintf("%s, SCHED_%s", load, sched eq "fifo" ? "FIFO" : "OTHER")
      if (ours_kind eq "cycles") {
        plot for [tr in transports] f(rate, tr, load, sched, "ct") u 1:3 w l lw 2 t "cyclictest (".tr[6:]." row)", \
             for [tr in transports] f(rate, tr, load, sched, "ours") u 1:3 w l lw 2 dt 2 t ours_label." ".tr[6:]
      } else {
        plot for [tr in transports] f(rate, tr, load, sched, "ct") u 1:3 w l lw 2 t "cyclictest (".tr[6:]." row)", \
             for [tr in transports] f(rate, tr, load, sched, "ours") u 1:3 w lp pt 7 ps 1.5 lw 1 dt 2 t ours_label." ".tr[6:]." p50/p99/p99.9/max"
      }
    }
  }
  unset multiplot
}
