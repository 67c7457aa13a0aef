# Learning curves written by seer plot; run: gnuplot results/sokoban-1m/runs/sokoban-push-7x7-1/pebble-dqn/seed2/curves.gp
set terminal pngcairo size 640,420 font ',10'
set output 'results/sokoban-1m/runs/sokoban-push-7x7-1/pebble-dqn/seed2/curves.png'
set multiplot layout 1,1
set key top left noenhanced
set grid
set xlabel 'step'
set ylabel 'true_episode_reward' noenhanced
set style fill transparent solid 0.2 noborder
set title 'sokoban-push-7x7-1' noenhanced
plot \
  'results/sokoban-1m/runs/sokoban-push-7x7-1/pebble-dqn/seed2/curves.dat' index 0 using 1:3:4 with filledcurves lc 1 notitle, \
  'results/sokoban-1m/runs/sokoban-push-7x7-1/pebble-dqn/seed2/curves.dat' index 0 using 1:2 with linespoints lw 2 pt 7 ps 0.4 lc 1 title 'pebble-dqn'
unset multiplot
