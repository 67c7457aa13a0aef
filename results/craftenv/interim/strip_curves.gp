# Learning curves written by seer plot; run: gnuplot results/craftenv/interim/strip_curves.gp
set terminal pngcairo size 640,420 font ',10'
set output 'results/craftenv/interim/strip_curves.png'
set multiplot layout 1,1
set key top left noenhanced
set grid
set xlabel 'step'
set ylabel 'true_episode_reward' noenhanced
set style fill transparent solid 0.2 noborder
set title 'craft-strip-alternate' noenhanced
plot \
  0.04 with lines dt 2 lw 2 lc rgb 'black' title 'uniform random policy (0.040)', \
  'results/craftenv/interim/strip_curves.dat' index 0 using 1:3:4 with filledcurves lc 1 notitle, \
  'results/craftenv/interim/strip_curves.dat' index 0 using 1:2 with linespoints lw 2 pt 7 ps 0.4 lc 1 title 'pebble', \
  'results/craftenv/interim/strip_curves.dat' index 1 using 1:3:4 with filledcurves lc 2 notitle, \
  'results/craftenv/interim/strip_curves.dat' index 1 using 1:2 with linespoints lw 2 pt 7 ps 0.4 lc 2 title 'pebble-dqn', \
  'results/craftenv/interim/strip_curves.dat' index 2 using 1:3:4 with filledcurves lc 3 notitle, \
  'results/craftenv/interim/strip_curves.dat' index 2 using 1:2 with linespoints lw 2 pt 7 ps 0.4 lc 3 title 'sac', \
  'results/craftenv/interim/strip_curves.dat' index 3 using 1:3:4 with filledcurves lc 4 notitle, \
  'results/craftenv/interim/strip_curves.dat' index 3 using 1:2 with linespoints lw 2 pt 7 ps 0.4 lc 4 title 'seer'
unset multiplot
