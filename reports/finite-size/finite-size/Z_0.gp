set terminal pngcairo size 800,560
set output 'Z_0.png'
set xlabel 'D / 2R (die diameter in particle diameters)'
set ylabel 'Z_0'
set key outside bottom center
set xrange [0:46]
set offsets 0, 0, graph 0.05, graph 0.05
plot 'Z_0.dat' index 0 using 1:2:3:4 with yerrorlines title 'hertz nu 0.35', \
     '+' using (40):(6.552):(0.019656) every ::0::0 with yerrorbars pointtype 7 title 'paper, hertz nu 0.35', \
     6.552 with lines dashtype 2 notitle, \
     'Z_0.dat' index 1 using 1:2:3:4 with yerrorlines title 'hertz nu 0.45', \
     '+' using (40):(6.347):(0.038082) every ::0::0 with yerrorbars pointtype 7 title 'paper, hertz nu 0.45', \
     6.347 with lines dashtype 2 notitle
