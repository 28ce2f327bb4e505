set terminal pngcairo size 800,560
set output 'N_c.png'
set xlabel 'D / 2R (die diameter in particle diameters)'
set ylabel 'N_c'
set key outside bottom center
set xrange [0:46]
set offsets 0, 0, graph 0.05, graph 0.05
plot 'N_c.dat' index 0 using 1:2:3:4 with yerrorlines title 'hertz nu 0.35', \
     '+' using (40):(8.144):(0.016288) every ::0::0 with yerrorbars pointtype 7 title 'paper, hertz nu 0.35', \
     8.144 with lines dashtype 2 notitle, \
     'N_c.dat' index 1 using 1:2:3:4 with yerrorlines title 'hertz nu 0.45', \
     '+' using (40):(8.27):(0.01654) every ::0::0 with yerrorbars pointtype 7 title 'paper, hertz nu 0.45', \
     8.27 with lines dashtype 2 notitle
