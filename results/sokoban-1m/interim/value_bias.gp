# Learning curves written by seer plot; run: gnuplot results/sokoban-1m/interim/value_bias.gp
set terminal pngcairo size 1920,420 font ',10'
set output 'results/sokoban-1m/interim/value_bias.png'
set multiplot layout 1,3
set key top left noenhanced
set grid
set xlabel 'step'
set ylabel 'q_theta_relative_bias' noenhanced
set style fill transparent solid 0.2 noborder
set title 'sokoban-push-6x6-2' noenhanced
plot \
  'results/sokoban-1m/interim/value_bias.dat' index 0 using 1:3:4 with filledcurves lc 1 notitle, \
  'results/sokoban-1m/interim/value_bias.dat' index 0 using 1:2 with linespoints lw 2 pt 7 ps 0.4 lc 1 title 'pebble', \
  'results/sokoban-1m/interim/value_bias.dat' index 1 using 1:3:4 with filledcurves lc 2 notitle, \
  'results/sokoban-1m/interim/value_bias.dat' index 1 using 1:2 with linespoints lw 2 pt 7 ps 0.4 lc 2 title 'pebble-dqn', \
  'results/sokoban-1m/interim/value_bias.dat' index 2 using 1:3:4 with filledcurves lc 3 notitle, \
  'results/sokoban-1m/interim/value_bias.dat' index 2 using 1:2 with linespoints lw 2 pt 7 ps 0.4 lc 3 title 'sac', \
  'results/sokoban-1m/interim/value_bias.dat' index 3 using 1:3:4 with filledcurves lc 4 notitle, \
  'results/sokoban-1m/interim/value_bias.dat' index 3 using 1:2 with linespoints lw 2 pt 7 ps 0.4 lc 4 title 'seer'
set title 'sokoban-push-7x7-1' noenhanced
plot \
  'results/sokoban-1m/interim/value_bias.dat' index 4 using 1:3:4 with filledcurves lc 1 notitle, \
  'results/sokoban-1m/interim/value_bias.dat' index 4 using 1:2 with linespoints lw 2 pt 7 ps 0.4 lc 1 title 'pebble', \
  'results/sokoban-1m/interim/value_bias.dat' index 5 using 1:3:4 with filledcurves lc 2 notitle, \
  'results/sokoban-1m/interim/value_bias.dat' index 5 using 1:2 with linespoints lw 2 pt 7 ps 0.4 lc 2 title 'pebble-dqn', \
  'results/sokoban-1m/interim/value_bias.dat' index 6 using 1:3:4 with filledcurves lc 3 notitle, \
  'results/sokoban-1m/interim/value_bias.dat' index 6 using 1:2 with linespoints lw 2 pt 7 ps 0.4 lc 3 title 'sac', \
  'results/sokoban-1m/interim/value_bias.dat' index 7 using 1:3:4 with filledcurves lc 4 notitle, \
  'results/sokoban-1m/interim/value_bias.dat' index 7 using 1:2 with linespoints lw 2 pt 7 ps 0.4 lc 4 title 'seer', \
  'results/sokoban-1m/interim/value_bias.dat' index 8 using 1:3:4 with filledcurves lc 5 notitle, \
  'results/sokoban-1m/interim/value_bias.dat' index 8 using 1:2 with linespoints lw 2 pt 7 ps 0.4 lc 5 title 'seer-no-reg'
set title 'sokoban-push-7x7-2' noenhanced
plot \
  'results/sokoban-1m/interim/value_bias.dat' index 9 using 1:3:4 with filledcurves lc 1 notitle, \
  'results/sokoban-1m/interim/value_bias.dat' index 9 using 1:2 with linespoints lw 2 pt 7 ps 0.4 lc 1 title 'pebble', \
  'results/sokoban-1m/interim/value_bias.dat' index 10 using 1:3:4 with filledcurves lc 2 notitle, \
  'results/sokoban-1m/interim/value_bias.dat' index 10 using 1:2 with linespoints lw 2 pt 7 ps 0.4 lc 2 title 'pebble-dqn', \
  'results/sokoban-1m/interim/value_bias.dat' index 11 using 1:3:4 with filledcurves lc 3 notitle, \
  'results/sokoban-1m/interim/value_bias.dat' index 11 using 1:2 with linespoints lw 2 pt 7 ps 0.4 lc 3 title 'sac', \
  'results/sokoban-1m/interim/value_bias.dat' index 12 using 1:3:4 with filledcurves lc 4 notitle, \
  'results/sokoban-1m/interim/value_bias.dat' index 12 using 1:2 with linespoints lw 2 pt 7 ps 0.4 lc 4 title 'seer', \
  'results/sokoban-1m/interim/value_bias.dat' index 13 using 1:3:4 with filledcurves lc 5 notitle, \
  'results/sokoban-1m/interim/value_bias.dat' index 13 using 1:2 with linespoints lw 2 pt 7 ps 0.4 lc 5 title 'seer-no-reg'
unset multiplot
