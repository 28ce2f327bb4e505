set terminal pngcairo size 800,560
set output 'PW_PP_at_rho_0.8.png'
set xlabel 'D / 2R (die diameter in particle diameters)'
set ylabel 'PW/PP at rho 0.8'
set key outside bottom center
set xrange [0:46]
set offsets 0, 0, graph 0.05, graph 0.05
plot 'PW_PP_at_rho_0.8.dat' index 0 using 1:2:3:4 with yerrorlines title 'hertz nu 0.35', \
     'PW_PP_at_rho_0.8.dat' index 1 using 1:2:3:4 with yerrorlines title 'hertz nu 0.45'
