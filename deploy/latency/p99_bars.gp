# p99 wake-up latency of every campaign row: ours next to cyclictest's (log scale).
load datadir.'/campaign.gp'
set terminal pngcairo size 1400,700 font ",10" noenhanced
set output "p99_bars.png"
set title sprintf("p99 wake-up latency per row: %s vs cyclictest", ours_label)
set style data histograms
set style histogram clustered gap 1
set style fill solid 0.8 border -1
set logscale y
set grid ytics
set ylabel "p99 wake-up latency [µs]"
set xtics rotate by -45 scale 0
set key top left
set rmargin 10
set bmargin 10
plot datadir."/table.dat" u 2:xtic(1) t ours_label, "" u 3 t "cyclictest"
