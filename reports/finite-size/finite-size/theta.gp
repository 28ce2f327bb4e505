set terminal pngcairo size 800,560
set output 'theta.png'
set xlabel 'D / 2R (die diameter in particle diameters)'
set ylabel 'theta'
set key outside bottom center
set xrange [0:46]
set offsets 0, 0, graph 0.05, graph 0.05
plot 'theta.dat' index 0 using 1:2:3:4 with yerrorlines title 'hertz nu 0.35', \
     '+' using (40):(0.5009):(0.0030054) every ::0::0 with yerrorbars pointtype 7 title 'paper, hertz nu 0.35', \
     0.5009 with lines dashtype 2 notitle, \
     'theta.dat' index 1 using 1:2:3:4 with yerrorlines title 'hertz nu 0.45', \
     '+' using (40):(0.4863):(0.004863) every ::0::0 with yerrorbars pointtype 7 title 'paper, hertz nu 0.45', \
     0.4863 with lines dashtype 2 notitle
