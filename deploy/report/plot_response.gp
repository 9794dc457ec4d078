# Two PNGs for one run's CSV (plant_sim/src/trajectory_csv.cpp columns), as the paper's figures:
#   <stem>_rates.png : angular velocity [rad/s] and quaternion q_IB (scalar last)
#   <stem>_torque.png: wheel torque command T_w (limited) [N m] and sliding variable S
# Shaded: the disturbance window; dashed: the inertia step.
# gnuplot -e "csv='a.csv'; stem='out/a'; title='...'; d0=60; d1=120; ti=-1" plot_response.gp
set datafile separator ','
set terminal pngcairo size 1100,820 font 'DejaVu Sans,11' noenhanced
set key outside right top
set lmargin at screen 0.09
set rmargin at screen 0.82   # both panels share one x scale
set grid
set xrange [0:*]
set xlabel 'time t [s]'
mark_window = (d0 >= 0)
mark_step = (ti >= 0)
if (mark_window) {
  set object 1 rect from d0, graph 0 to d1, graph 1 behind fillcolor rgb '#f2dede' fillstyle solid 0.6 noborder
  set label 1 'disturbance' at d0 + 1, graph 0.93 tc rgb '#a94442'
}
if (mark_step) {
  set arrow 1 from ti, graph 0 to ti, graph 1 nohead dashtype 2 lw 2 lc rgb '#31708f'
  set label 2 'inertia step' at ti + 1, graph 0.85 tc rgb '#31708f'
}

set output stem.'_rates.png'
set multiplot layout 2,1 title title
set ylabel 'angular velocity ω_IB_B [rad/s]'
plot csv using 1:6 with lines lw 1.5 title 'ω_x', \
     ''  using 1:7 with lines lw 1.5 title 'ω_y', \
     ''  using 1:8 with lines lw 1.5 title 'ω_z'
set ylabel 'quaternion q_IB [-]'
plot csv using 1:2 with lines lw 1.5 title 'q_x', \
     ''  using 1:3 with lines lw 1.5 title 'q_y', \
     ''  using 1:4 with lines lw 1.5 title 'q_z', \
     ''  using 1:5 with lines lw 1.5 title 'q_w (scalar)'
unset multiplot

set output stem.'_torque.png'
set multiplot layout 2,1 title title
set ylabel 'wheel torque T_w (limited) [N m]'
plot csv using 1:18 with lines lw 1.2 title 'T_w,x', \
     ''  using 1:19 with lines lw 1.2 title 'T_w,y', \
     ''  using 1:20 with lines lw 1.2 title 'T_w,z'
set ylabel 'sliding variable S, eq. (12) or (20) [-]'
plot csv using 1:24 with lines lw 1.5 title 'S_x', \
     ''  using 1:25 with lines lw 1.5 title 'S_y', \
     ''  using 1:26 with lines lw 1.5 title 'S_z'
unset multiplot
set output
