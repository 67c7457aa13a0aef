# Learning curves written by seer plot; run: gnuplot results/craftenv/runs/craft-strip-alternate/pebble/seed4/curves.gp
set terminal pngcairo size 640,420 font ',10'
set output 'results/craftenv/runs/craft-strip-alternate/pebble/seed4/curves.png'
set multiplot layout 1,1
set key top left noenhanced
set grid
set xlabel 'step'
set ylabel 'true_episode_reward' noenhanced
set style fill transparent solid 0.2 noborder
set title 'craft-strip-alternate' noenhanced
plot \
  0.1 with lines dt 2 lw 2 lc rgb 'black' title 'uniform random policy (0.100)', \
  'results/craftenv/runs/craft-strip-alternate/pebble/seed4/curves.dat' index 0 using 1:3:4 with filledcurves lc 1 notitle, \
  'results/craftenv/runs/craft-strip-alternate/pebble/seed4/curves.dat' index 0 using 1:2 with linespoints lw 2 pt 7 ps 0.4 lc 1 title 'pebble'
unset multiplot
