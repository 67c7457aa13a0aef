# Learning curves written by seer plot; run: gnuplot results/offline/interim/hopper-medium-expert_curves.gp
set terminal pngcairo size 640,420 font ',10'
set output 'results/offline/interim/hopper-medium-expert_curves.png'
set multiplot layout 1,1
set key top left noenhanced
set grid
set xlabel 'step'
set ylabel 'd4rl_score' noenhanced
set style fill transparent solid 0.2 noborder
set title 'gym-hopper' noenhanced
plot \
  1.298552947412997 with lines dt 2 lw 2 lc rgb 'black' title 'uniform random policy (1.30)', \
  'results/offline/interim/hopper-medium-expert_curves.dat' index 0 using 1:3:4 with filledcurves lc 1 notitle, \
  'results/offline/interim/hopper-medium-expert_curves.dat' index 0 using 1:2 with linespoints lw 2 pt 7 ps 0.4 lc 1 title 'iql', \
  'results/offline/interim/hopper-medium-expert_curves.dat' index 1 using 1:3:4 with filledcurves lc 2 notitle, \
  'results/offline/interim/hopper-medium-expert_curves.dat' index 1 using 1:2 with linespoints lw 2 pt 7 ps 0.4 lc 2 title 'lstm', \
  'results/offline/interim/hopper-medium-expert_curves.dat' index 2 using 1:3:4 with filledcurves lc 3 notitle, \
  'results/offline/interim/hopper-medium-expert_curves.dat' index 2 using 1:2 with linespoints lw 2 pt 7 ps 0.4 lc 3 title 'mr', \
  'results/offline/interim/hopper-medium-expert_curves.dat' index 3 using 1:3:4 with filledcurves lc 4 notitle, \
  'results/offline/interim/hopper-medium-expert_curves.dat' index 3 using 1:2 with linespoints lw 2 pt 7 ps 0.4 lc 4 title 'td3bc'
unset multiplot
