# Learning curves written by seer plot; run: gnuplot results/human/entropy.gp
set terminal pngcairo size 1280,420 font ',10'
set output 'results/human/entropy.png'
set multiplot layout 1,2
set key top left noenhanced
set grid
set xlabel 'step'
set ylabel 'entropy' noenhanced
set style fill transparent solid 0.2 noborder
set title 'dmc-cheetah-hind-legs' noenhanced
plot \
  'results/human/entropy.dat' index 0 using 1:3:4 with filledcurves lc 1 notitle, \
  'results/human/entropy.dat' index 0 using 1:2 with linespoints lw 2 pt 7 ps 0.4 lc 1 title 'pebble', \
  'results/human/entropy.dat' index 1 using 1:3:4 with filledcurves lc 2 notitle, \
  'results/human/entropy.dat' index 1 using 1:2 with linespoints lw 2 pt 7 ps 0.4 lc 2 title 'sac', \
  'results/human/entropy.dat' index 2 using 1:3:4 with filledcurves lc 3 notitle, \
  'results/human/entropy.dat' index 2 using 1:2 with linespoints lw 2 pt 7 ps 0.4 lc 3 title 'seer'
set title 'dmc-cheetah-run' noenhanced
plot \
  'results/human/entropy.dat' index 3 using 1:3:4 with filledcurves lc 1 notitle, \
  'results/human/entropy.dat' index 3 using 1:2 with linespoints lw 2 pt 7 ps 0.4 lc 1 title 'sac'
unset multiplot
