# Learning curves written by seer plot; run: gnuplot results/dmc/eta.gp
set terminal pngcairo size 1280,420 font ',10'
set output 'results/dmc/eta.png'
set multiplot layout 1,2
set key top left noenhanced
set grid
set xlabel 'step'
set ylabel 'true_episode_reward' noenhanced
set style fill transparent solid 0.2 noborder
set title 'dmc-cheetah-run' noenhanced
plot \
  4.0984014195030865 with lines dt 2 lw 2 lc rgb 'black' title 'uniform random policy (4.10)', \
  'results/dmc/eta.dat' index 0 using 1:3:4 with filledcurves lc 1 notitle, \
  'results/dmc/eta.dat' index 0 using 1:2 with linespoints lw 2 pt 7 ps 0.4 lc 1 title 'seer seer.eta=0.0', \
  'results/dmc/eta.dat' index 1 using 1:3:4 with filledcurves lc 2 notitle, \
  'results/dmc/eta.dat' index 1 using 1:2 with linespoints lw 2 pt 7 ps 0.4 lc 2 title 'seer seer.eta=0.1', \
  'results/dmc/eta.dat' index 2 using 1:3:4 with filledcurves lc 3 notitle, \
  'results/dmc/eta.dat' index 2 using 1:2 with linespoints lw 2 pt 7 ps 0.4 lc 3 title 'seer seer.eta=1.0', \
  'results/dmc/eta.dat' index 3 using 1:3:4 with filledcurves lc 4 notitle, \
  'results/dmc/eta.dat' index 3 using 1:2 with linespoints lw 2 pt 7 ps 0.4 lc 4 title 'seer seer.eta=5.0', \
  'results/dmc/eta.dat' index 4 using 1:3:4 with filledcurves lc 5 notitle, \
  'results/dmc/eta.dat' index 4 using 1:2 with linespoints lw 2 pt 7 ps 0.4 lc 5 title 'seer seer.eta=6.0', \
  'results/dmc/eta.dat' index 5 using 1:3:4 with filledcurves lc 6 notitle, \
  'results/dmc/eta.dat' index 5 using 1:2 with linespoints lw 2 pt 7 ps 0.4 lc 6 title 'seer seer.eta=10.0'
set title 'dmc-walker-walk' noenhanced
plot \
  33.20484797196361 with lines dt 2 lw 2 lc rgb 'black' title 'uniform random policy (33.20)', \
  'results/dmc/eta.dat' index 6 using 1:3:4 with filledcurves lc 1 notitle, \
  'results/dmc/eta.dat' index 6 using 1:2 with linespoints lw 2 pt 7 ps 0.4 lc 1 title 'seer seer.eta=0.0', \
  'results/dmc/eta.dat' index 7 using 1:3:4 with filledcurves lc 2 notitle, \
  'results/dmc/eta.dat' index 7 using 1:2 with linespoints lw 2 pt 7 ps 0.4 lc 2 title 'seer seer.eta=0.1'
unset multiplot
