set terminal pngcairo size 800,560
set output 'N_0.png'
set xlabel 'D / 2R (die diameter in particle diameters)'
set ylabel 'N_0'
set key outside bottom center
set xrange [0:46]
set offsets 0, 0, graph 0.05, graph 0.05
plot 'N_0.dat' index 0 using 1:2:3:4 with yerrorlines title 'hertz nu 0.35', \
     '+' using (40):(0.2547):(0.0078957) every ::0::0 with yerrorbars pointtype 7 title 'paper, hertz nu 0.35', \
     0.2547 with lines dashtype 2 notitle, \
     'N_0.dat' index 1 using 1:2:3:4 with yerrorlines title 'hertz nu 0.45', \
     '+' using (40):(0.2334):(0.0102696) every ::0::0 with yerrorbars pointtype 7 title 'paper, hertz nu 0.45', \
     0.2334 with lines dashtype 2 notitle
