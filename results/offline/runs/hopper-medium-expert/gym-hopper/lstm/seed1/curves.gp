# Learning curves written by seer plot; run: gnuplot results/offline/runs/hopper-medium-expert/gym-hopper/lstm/seed1/curves.gp
set terminal pngcairo size 640,420 font ',10'
set output 'results/offline/runs/hopper-medium-expert/gym-hopper/lstm/seed1/curves.png'
set multiplot layout 1,1
set key top left noenhanced
set grid
set xlabel 'step'
set ylabel 'true_episode_reward' noenhanced
set style fill transparent solid 0.2 noborder
set title 'gym-hopper' noenhanced
plot \
  21.99003959226462 with lines dt 2 lw 2 lc rgb 'black' title 'uniform random policy (21.99)', \
  'results/offline/runs/hopper-medium-expert/gym-hopper/lstm/seed1/curves.dat' index 0 using 1:3:4 with filledcurves lc 1 notitle, \
  'results/offline/runs/hopper-medium-expert/gym-hopper/lstm/seed1/curves.dat' index 0 using 1:2 with linespoints lw 2 pt 7 ps 0.4 lc 1 title 'lstm'
unset multiplot
