set terminal pngcairo size 800,560
set output 'Z_c.png'
set xlabel 'D / 2R (die diameter in particle diameters)'
set ylabel 'Z_c'
set key outside bottom center
set xrange [0:46]
set offsets 0, 0, graph 0.05, graph 0.05
plot 'Z_c.dat' index 0 using 1:2:3:4 with yerrorlines title 'hertz nu 0.35', \
     '+' using (40):(5.372):(0.010744) every ::0::0 with yerrorbars pointtype 7 title 'paper, hertz nu 0.35', \
     5.372 with lines dashtype 2 notitle, \
     'Z_c.dat' index 1 using 1:2:3:4 with yerrorlines title 'hertz nu 0.45', \
     '+' using (40):(5.452):(0.016356) every ::0::0 with yerrorbars pointtype 7 title 'paper, hertz nu 0.45', \
     5.452 with lines dashtype 2 notitle
