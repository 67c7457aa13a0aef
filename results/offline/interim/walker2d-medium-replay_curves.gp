# Learning curves written by seer plot; run: gnuplot results/offline/interim/walker2d-medium-replay_curves.gp
set terminal pngcairo size 640,420 font ',10'
set output 'results/offline/interim/walker2d-medium-replay_curves.png'
set multiplot layout 1,1
set key top left noenhanced
set grid
set xlabel 'step'
set ylabel 'd4rl_score' noenhanced
set style fill transparent solid 0.2 noborder
set title 'gym-walker2d' noenhanced
plot \
  -0.002440986117972529 with lines dt 2 lw 2 lc rgb 'black' title 'uniform random policy (-0.002)', \
  'results/offline/interim/walker2d-medium-replay_curves.dat' index 0 using 1:3:4 with filledcurves lc 1 notitle, \
  'results/offline/interim/walker2d-medium-replay_curves.dat' index 0 using 1:2 with linespoints lw 2 pt 7 ps 0.4 lc 1 title 'ipl', \
  'results/offline/interim/walker2d-medium-replay_curves.dat' index 1 using 1:3:4 with filledcurves lc 2 notitle, \
  'results/offline/interim/walker2d-medium-replay_curves.dat' index 1 using 1:2 with linespoints lw 2 pt 7 ps 0.4 lc 2 title 'iql', \
  'results/offline/interim/walker2d-medium-replay_curves.dat' index 2 using 1:3:4 with filledcurves lc 3 notitle, \
  'results/offline/interim/walker2d-medium-replay_curves.dat' index 2 using 1:2 with linespoints lw 2 pt 7 ps 0.4 lc 3 title 'lstm', \
  'results/offline/interim/walker2d-medium-replay_curves.dat' index 3 using 1:3:4 with filledcurves lc 4 notitle, \
  'results/offline/interim/walker2d-medium-replay_curves.dat' index 3 using 1:2 with linespoints lw 2 pt 7 ps 0.4 lc 4 title 'mr', \
  'results/offline/interim/walker2d-medium-replay_curves.dat' index 4 using 1:3:4 with filledcurves lc 5 notitle, \
  'results/offline/interim/walker2d-medium-replay_curves.dat' index 4 using 1:2 with linespoints lw 2 pt 7 ps 0.4 lc 5 title 'pt', \
  'results/offline/interim/walker2d-medium-replay_curves.dat' index 5 using 1:3:4 with filledcurves lc 6 notitle, \
  'results/offline/interim/walker2d-medium-replay_curves.dat' index 5 using 1:2 with linespoints lw 2 pt 7 ps 0.4 lc 6 title 'seer', \
  'results/offline/interim/walker2d-medium-replay_curves.dat' index 6 using 1:3:4 with filledcurves lc 7 notitle, \
  'results/offline/interim/walker2d-medium-replay_curves.dat' index 6 using 1:2 with linespoints lw 2 pt 7 ps 0.4 lc 7 title 'td3bc'
unset multiplot
