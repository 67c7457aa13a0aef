# Learning curves written by seer plot; run: gnuplot results/dmc/curves.gp
set terminal pngcairo size 1280,420 font ',10'
set output 'results/dmc/curves.png'
set multiplot layout 1,2
set key top left noenhanced
set grid
set xlabel 'step'
set ylabel 'true_episode_reward' noenhanced
set style fill transparent solid 0.2 noborder
set title 'dmc-cheetah-run' noenhanced
plot \
  'results/dmc/curves.dat' index 0 using 1:3:4 with filledcurves lc 1 notitle, \
  'results/dmc/curves.dat' index 0 using 1:2 with linespoints lw 2 pt 7 ps 0.4 lc 1 title 'pebble', \
  'results/dmc/curves.dat' index 1 using 1:3:4 with filledcurves lc 2 notitle, \
  'results/dmc/curves.dat' index 1 using 1:2 with linespoints lw 2 pt 7 ps 0.4 lc 2 title 'sac', \
  'results/dmc/curves.dat' index 2 using 1:3:4 with filledcurves lc 3 notitle, \
  'results/dmc/curves.dat' index 2 using 1:2 with linespoints lw 2 pt 7 ps 0.4 lc 3 title 'seer', \
  'results/dmc/curves.dat' index 3 using 1:3:4 with filledcurves lc 4 notitle, \
  'results/dmc/curves.dat' index 3 using 1:2 with linespoints lw 2 pt 7 ps 0.4 lc 4 title 'seer-alpha-kl'
set title 'dmc-walker-walk' noenhanced
plot \
  'results/dmc/curves.dat' index 4 using 1:3:4 with filledcurves lc 1 notitle, \
  'results/dmc/curves.dat' index 4 using 1:2 with linespoints lw 2 pt 7 ps 0.4 lc 1 title 'pebble', \
  'results/dmc/curves.dat' index 5 using 1:3:4 with filledcurves lc 2 notitle, \
  'results/dmc/curves.dat' index 5 using 1:2 with linespoints lw 2 pt 7 ps 0.4 lc 2 title 'sac', \
  'results/dmc/curves.dat' index 6 using 1:3:4 with filledcurves lc 3 notitle, \
  'results/dmc/curves.dat' index 6 using 1:2 with linespoints lw 2 pt 7 ps 0.4 lc 3 title 'seer', \
  'results/dmc/curves.dat' index 7 using 1:3:4 with filledcurves lc 4 notitle, \
  'results/dmc/curves.dat' index 7 using 1:2 with linespoints lw 2 pt 7 ps 0.4 lc 4 title 'seer-alpha-kl'
unset multiplot
