# Learning curves written by seer plot; run: gnuplot results/learning-unchanged/curves_dmc.gp
set terminal pngcairo size 640,420 font ',10'
set output 'results/learning-unchanged/curves_dmc.png'
set multiplot layout 1,1
set key top left noenhanced
set grid
set xlabel 'step'
set ylabel 'true_episode_reward' noenhanced
set style fill transparent solid 0.2 noborder
set title 'dmc-cheetah-run' noenhanced
plot \
  3.610928576068441 with lines dt 2 lw 2 lc rgb 'black' title 'uniform random policy (3.61)', \
  'results/learning-unchanged/curves_dmc.dat' index 0 using 1:3:4 with filledcurves lc 1 notitle, \
  'results/learning-unchanged/curves_dmc.dat' index 0 using 1:2 with linespoints lw 2 pt 7 ps 0.4 lc 1 title 'pebble runs_dir=results/dmc/runs', \
  'results/learning-unchanged/curves_dmc.dat' index 1 using 1:3:4 with filledcurves lc 2 notitle, \
  'results/learning-unchanged/curves_dmc.dat' index 1 using 1:2 with linespoints lw 2 pt 7 ps 0.4 lc 2 title 'pebble runs_dir=results/learning-unchanged/runs', \
  'results/learning-unchanged/curves_dmc.dat' index 2 using 1:3:4 with filledcurves lc 3 notitle, \
  'results/learning-unchanged/curves_dmc.dat' index 2 using 1:2 with linespoints lw 2 pt 7 ps 0.4 lc 3 title 'seer runs_dir=results/dmc/eta/eta0.1', \
  'results/learning-unchanged/curves_dmc.dat' index 3 using 1:3:4 with filledcurves lc 4 notitle, \
  'results/learning-unchanged/curves_dmc.dat' index 3 using 1:2 with linespoints lw 2 pt 7 ps 0.4 lc 4 title 'seer runs_dir=results/learning-unchanged/runs'
unset multiplot
