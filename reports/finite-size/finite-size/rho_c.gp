set terminal pngcairo size 800,560
set output 'rho_c.png'
set xlabel 'D / 2R (die diameter in particle diameters)'
set ylabel 'rho_c'
set key outside bottom center
set xrange [0:46]
set offsets 0, 0, graph 0.05, graph 0.05
plot 'rho_c.dat' index 0 using 1:2:3:4 with yerrorlines title 'hertz nu 0.35', \
     '+' using (40):(0.5878):(0) every ::0::0 with yerrorbars pointtype 7 title 'paper, hertz nu 0.35', \
     0.5878 with lines dashtype 2 notitle, \
     'rho_c.dat' index 1 using 1:2:3:4 with yerrorlines title 'hertz nu 0.45', \
     '+' using (40):(0.5916):(0) every ::0::0 with yerrorbars pointtype 7 title 'paper, hertz nu 0.45', \
     0.5916 with lines dashtype 2 notitle
